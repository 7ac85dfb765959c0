# Runs a `tsurfaces` command that writes a .vtk mesh and checks that given points are vertices of it.
#   -DCOMMAND="prog|arg|arg..."   the command, arguments separated by |; it must exit 0
#   -DMESH=<file.vtk>             the mesh it writes (ASCII VTK, one point "x y z" a line)
#   -DVERTICES="x y z|x y z..."   points, as the mesh writes them, that must each be a line of the mesh
cmake_minimum_required(VERSION 3.16)

string(REPLACE "|" ";" command "${COMMAND}")
string(REPLACE "|" ";" vertices "${VERTICES}")
file(REMOVE "${MESH}")
execute_process(COMMAND ${command} RESULT_VARIABLE code ERROR_VARIABLE err TIMEOUT 300)
if(NOT "${code}" STREQUAL "0")
  message(FATAL_ERROR "exit code ${code}, expected 0\nstderr: ${err}")
endif()
file(STRINGS "${MESH}" lines)
foreach(vertex IN LISTS vertices)
  if(NOT "${vertex}" IN_LIST lines)
    message(FATAL_ERROR "${MESH} has no vertex '${vertex}'")
  endif()
endforeach()
