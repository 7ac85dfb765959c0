#==========================================================================
# TSurfaces examples: one executable per file in TSurfaces_EXAMPLES, named after
# the file (build/examples/<name>). Append new files to the list.
#==========================================================================

set(TSurfaces_EXAMPLES
  TSurfacesEvolveExample.cxx
  TSurfacesPipelineExample.cxx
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

# TSurfacesPipelineExample on ITK's example data: its label image must be the tool's, so it is compared with
# the baseline of the tool's regression test tsurfaces.BrainProtonDensityWhiteMatter, at the same tolerance.
find_program(TSurfaces_ITK_TEST_DRIVER itkTestDriver)
if(TSurfaces_BUILD_TESTING AND TSurfaces_ITK_TEST_DRIVER AND EXISTS "${TSurfaces_DATA_ROOT}/BrainProtonDensitySlice.png")
  set(_ts_out "${CMAKE_CURRENT_BINARY_DIR}/PipelineExampleOutput")
  file(MAKE_DIRECTORY "${_ts_out}")
  add_test(NAME TSurfacesPipelineExample.BrainProtonDensityWhiteMatter
    COMMAND ${TSurfaces_ITK_TEST_DRIVER}
      --compare "${_ts_out}/WhiteMatter.png" "${PROJECT_SOURCE_DIR}/test/Baseline/BrainProtonDensityWhiteMatter.png"
      --compareIntensityTolerance 0 --compareNumberOfPixelsTolerance 60
      $<TARGET_FILE:TSurfacesPipelineExample> "${TSurfaces_DATA_ROOT}/BrainProtonDensitySlice.png"
      "${_ts_out}/WhiteMatter.vtk" "${_ts_out}/WhiteMatter.png" 60,116 165 5 3)
  set_tests_properties(TSurfacesPipelineExample.BrainProtonDensityWhiteMatter PROPERTIES LABELS "example;regression")
endif()
