# Checks that the module's files obey the layers of docs/architecture.md: a file may include only files of its
# own layer or of the layers above it, and nothing installed includes the test support.
#
#   cmake -DSOURCE_DIR=<repository> -P CheckLayerIncludes.cmake
#
# Layers by file name (include/ and src/): 1 support itkTSurfaces* and TSurfacesExport.h, 2 geometry
# itkSimplicialGrid*, 3 engine itkTopologyAdaptiveModel*, 4 adapters itkTSurfaceModel*, 5 cells
# itkSuperquadric* (the superquadric cells and their fitting), 6 approximation itkPointCloud*, itkBSpline* and itkBezier* (the
# B-snakes and B-spline surfaces of point clouds, Liao and Medioni), 7 filters (the other itkTSurface* files: the
# filters and their parameters); test/support/ is layer 8 and may include any of them.
cmake_minimum_required(VERSION 3.16)

if(NOT SOURCE_DIR)
  message(FATAL_ERROR "CheckLayerIncludes.cmake: pass -DSOURCE_DIR=<repository>")
endif()

# The layer of a file name (without directory), or 0 when it is none of ours.
function(tsurfaces_layer_of name out)
  if(name MATCHES "^itkTSurfaces" OR name STREQUAL "TSurfacesExport.h")
    set(${out} 1 PARENT_SCOPE)
  elseif(name MATCHES "^itkSimplicialGrid")
    set(${out} 2 PARENT_SCOPE)
  elseif(name MATCHES "^itkTopologyAdaptiveModel")
    set(${out} 3 PARENT_SCOPE)
  elseif(name MATCHES "^itkTSurfaceModel")
    set(${out} 4 PARENT_SCOPE)
  elseif(name MATCHES "^itkSuperquadric")
    set(${out} 5 PARENT_SCOPE)
  elseif(name MATCHES "^itkPointCloud" OR name MATCHES "^itkBSpline" OR name MATCHES "^itkBezier")
    set(${out} 6 PARENT_SCOPE)
  elseif(name MATCHES "^itkTSurface")
    set(${out} 7 PARENT_SCOPE)
  else()
    set(${out} 0 PARENT_SCOPE)
  endif()
endfunction()

set(layer_names "" support geometry engine adapters cells approximation filters "test support")

file(GLOB test_support_files RELATIVE "${SOURCE_DIR}/test/support" "${SOURCE_DIR}/test/support/*.h"
  "${SOURCE_DIR}/test/support/*.hxx")
file(GLOB library_files "${SOURCE_DIR}/include/*.h" "${SOURCE_DIR}/include/*.hxx" "${SOURCE_DIR}/src/*.cxx")

set(problems "")
set(checked 0)
foreach(path IN LISTS library_files)
  get_filename_component(name "${path}" NAME)
  tsurfaces_layer_of("${name}" layer)
  if(layer EQUAL 0)
    string(APPEND problems "\n  ${name}: its name puts it in no layer")
    continue()
  endif()
  math(EXPR checked "${checked} + 1")
  file(STRINGS "${path}" includes REGEX "^#[ \t]*include[ \t]+\"")
  foreach(line IN LISTS includes)
    string(REGEX REPLACE "^#[ \t]*include[ \t]+\"([^\"]+)\".*" "\\1" included "${line}")
    get_filename_component(included_name "${included}" NAME)
    if(included_name IN_LIST test_support_files)
      string(APPEND problems "\n  ${name} includes ${included_name}, which is test support")
      continue()
    endif()
    tsurfaces_layer_of("${included_name}" included_layer)
    if(included_layer GREATER layer)
      list(GET layer_names ${layer} from)
      list(GET layer_names ${included_layer} to)
      string(APPEND problems "\n  ${name} (${from}) includes ${included_name} (${to}), a layer below it")
    endif()
  endforeach()
endforeach()

if(checked EQUAL 0)
  message(FATAL_ERROR "CheckLayerIncludes.cmake: no file found under ${SOURCE_DIR}/include")
endif()
if(problems)
  message(FATAL_ERROR "the includes break the layers of docs/architecture.md:${problems}")
endif()
message(STATUS "${checked} files obey the layers of docs/architecture.md")
