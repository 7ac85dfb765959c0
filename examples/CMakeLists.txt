#==========================================================================
# TSurfaces examples: one executable per file in TSurfaces_EXAMPLES, named after
# the file (build/examples/<name>). Append new files to the list.
#==========================================================================

set(TSurfaces_EXAMPLES
  TSurfacesEvolveExample.cxx
  TSurfacesPipelineExample.cxx
  )

foreach(_ts_source IN LISTS TSurfaces_EXAMPLES)
  get_filename_component(_ts_name "${_ts_source}" NAME_WE)
  add_executable(${_ts_name} ${_ts_source})
  target_link_libraries(${_ts_name} PRIVATE TSurfaces::TSurfaces ${ITK_LIBRARIES})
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

# The evolution movie: TSurfacesEvolveExample's 2D frames made into an animated GIF by examples/make_movie.py
# (Pillow); the GIF must hold every frame, and the first and last frames must differ (the contours moved).
find_program(TSurfaces_EXAMPLE_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(TSurfaces_BUILD_TESTING AND TSurfaces_EXAMPLE_PYTHON)
  set(_ts_movie "${CMAKE_CURRENT_BINARY_DIR}/EvolveExampleOutput")
  add_test(NAME TSurfacesEvolveExample.MovieOfTheEvolution
    COMMAND ${CMAKE_COMMAND} -DEXAMPLE=$<TARGET_FILE:TSurfacesEvolveExample> -DPYTHON=${TSurfaces_EXAMPLE_PYTHON}
      -DMAKE_MOVIE=${CMAKE_CURRENT_SOURCE_DIR}/make_movie.py -DOUTPUT=${_ts_movie}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/CheckEvolutionMovie.cmake)
  set_tests_properties(TSurfacesEvolveExample.MovieOfTheEvolution PROPERTIES LABELS "example" TIMEOUT 300)
endif()
