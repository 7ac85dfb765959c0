#==========================================================================
# TSurfaces examples: one executable per file in TSurfaces_EXAMPLES, named after
# the file (build/examples/<name>). Append new files to the list.
#==========================================================================

set(TSurfaces_EXAMPLES
  TSurfacesEvolveExample.cxx
  )

# VTK is only ever used here (and in future tools), never by the library target.
set(TSurfaces_VTK_COMPONENTS
  CommonCore
  CommonDataModel
  IOLegacy
  IOXML
  FiltersCore
  CACHE STRING "VTK components the examples use when TSurfaces_USE_VTK is ON")
mark_as_advanced(TSurfaces_VTK_COMPONENTS)

if(TSurfaces_USE_VTK)
  find_package(VTK REQUIRED COMPONENTS ${TSurfaces_VTK_COMPONENTS})
  message(STATUS "TSurfaces: examples use VTK ${VTK_VERSION}")
endif()

foreach(_ts_source IN LISTS TSurfaces_EXAMPLES)
  get_filename_component(_ts_name "${_ts_source}" NAME_WE)
  add_executable(${_ts_name} ${_ts_source})
  target_link_libraries(${_ts_name} PRIVATE TSurfaces::TSurfaces ${ITK_LIBRARIES})
  if(TSurfaces_USE_VTK)
    target_link_libraries(${_ts_name} PRIVATE ${VTK_LIBRARIES})
    target_compile_definitions(${_ts_name} PRIVATE TSurfaces_HAS_VTK=1)
    vtk_module_autoinit(TARGETS ${_ts_name} MODULES ${VTK_LIBRARIES})
  endif()
endforeach()
