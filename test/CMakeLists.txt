#==========================================================================
# TSurfaces tests.
#
# Two drivers, both modes (standalone CMake project / ITK remote module):
#   TSurfacesGTestDriver  GoogleTest files listed in TSurfaces_GTESTS
#   TSurfacesTestDriver   ITK-style tests listed in TSurfaces_ITK_TESTS; each file
#                         defines `int <fileBaseName>(int argc, char * argv[])`,
#                         and runs through tsurfaces_add_regression_test() so it can
#                         use the driver's --compare BASELINE OUTPUT checks.
#
# To add tests, append to the two lists below and, for an ITK-style test, add a
# tsurfaces_add_regression_test() call at the end of this file.
#==========================================================================

# GoogleTest files (one executable; tests are discovered at ctest time).
set(TSurfaces_GTESTS
  itkTSurfacesSmokeGTest.cxx
  itkSimplicialGridGTest.cxx
  itkTopologyAdaptiveModel2DGTest.cxx
  itkTopologyAdaptiveModel3DGTest.cxx
  itkPhantomImageSourceGTest.cxx
  itkTSurfaceFiltersGTest.cxx
  itkTSurfaceConstraintsGTest.cxx
  itkTSurfacesWorkerTeamGTest.cxx
  itkTSurfacesSystemInformationGTest.cxx
  itkTSurfaceParametersGTest.cxx
  itkTSurfaceAdaptiveStatisticsGTest.cxx
  itkTSurfaceClassicalModelGTest.cxx
  itkTSurfaceOnDemandForcesGTest.cxx
  TSurfacesNumberTextGTest.cxx
  TSurfacesSeedFilesGTest.cxx
  TSurfacesIsolatedReadingGTest.cxx
  TSurfacesPendingFilesGTest.cxx
  TSurfacesDicomSeriesGTest.cxx
  itkSuperquadricCellGTest.cxx
  itkSuperquadricCellFitterGTest.cxx
  itkTSurfaceSuperquadricCellFittingImageFilterGTest.cxx
  itkBSplineCurveDecompositionGTest.cxx
  itkBSplineSurfaceApproximationGTest.cxx
  itkBezierConnectingSurfaceGTest.cxx
  )

# ITK-style test files (one executable; each file's base name is its function name).
set(TSurfaces_ITK_TESTS
  itkTSurfacesSmokeTest.cxx
  )

# Where test data lives.
set(TSurfaces_TEST_BASELINE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/Baseline")
set(TSurfaces_TEST_INPUT_DIR "${CMAKE_CURRENT_SOURCE_DIR}/Input")
set(TSurfaces_DATA_ROOT "/usr/share/doc/insighttoolkit5-examples/examples/Data"
  CACHE PATH "ITK example data (Debian package insighttoolkit5-examples)")

if(COMMAND itk_module_test)
  #------------------------------------------------------------------------
  # ITK remote module (in an ITK source tree, or through ITKModuleExternal).
  #------------------------------------------------------------------------
  itk_module_test()
  add_subdirectory(support)

  if(ITK_TEST_OUTPUT_DIR)
    set(TSurfaces_TEST_OUTPUT_DIR "${ITK_TEST_OUTPUT_DIR}")
  else()
    set(TSurfaces_TEST_OUTPUT_DIR "${CMAKE_CURRENT_BINARY_DIR}/Testing/Temporary")
  endif()

  # Creates the executable TSurfacesTestDriver.
  CreateTestDriver(TSurfaces "${TSurfaces-Test_LIBRARIES};TSurfacesTestSupport" "${TSurfaces_ITK_TESTS}")
  # Creates the executable TSurfacesGTestDriver and registers its tests.
  creategoogletestdriver(TSurfaces "${TSurfaces-Test_LIBRARIES};TSurfacesTestSupport" "${TSurfaces_GTESTS}")
  # The tool's number text (tools/common) is tested here too.
  target_include_directories(TSurfacesGTestDriver PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../tools/common)

  # tsurfaces_add_regression_test(NAME <name> COMMAND [TSurfacesTestDriver] <driver args...>)
  function(tsurfaces_add_regression_test)
    cmake_parse_arguments(_ts "" "NAME" "COMMAND" ${ARGN})
    if(NOT _ts_NAME OR NOT _ts_COMMAND)
      message(FATAL_ERROR "tsurfaces_add_regression_test: NAME and COMMAND are required")
    endif()
    list(GET _ts_COMMAND 0 _ts_first)
    if(_ts_first STREQUAL "TSurfacesTestDriver")
      list(REMOVE_AT _ts_COMMAND 0)
    endif()
    itk_add_test(NAME ${_ts_NAME} COMMAND TSurfacesTestDriver ${_ts_COMMAND})
  endfunction()

else()
  #------------------------------------------------------------------------
  # Standalone project against an installed ITK.
  #------------------------------------------------------------------------
  set(TSurfaces_TEST_OUTPUT_DIR "${CMAKE_CURRENT_BINARY_DIR}/Testing/Temporary")

  find_package(GTest REQUIRED)
  include(GoogleTest)

  add_executable(TSurfacesGTestDriver ${TSurfaces_GTESTS})
  target_link_libraries(TSurfacesGTestDriver PRIVATE TSurfacesTestSupport ${ITK_LIBRARIES} GTest::gtest_main)
  # The tool's number text (tools/common) is tested here too.
  target_include_directories(TSurfacesGTestDriver PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../tools/common)
  # PRE_TEST: the test list is read when ctest runs, so building never runs the binary.
  gtest_discover_tests(TSurfacesGTestDriver
    DISCOVERY_MODE PRE_TEST
    DISCOVERY_TIMEOUT 60
    WORKING_DIRECTORY "${TSurfaces_TEST_OUTPUT_DIR}"
    PROPERTIES LABELS gtest
    )

  # ITK-style driver built with CMake's create_test_sourcelist and ITK's test kernel:
  # the two .inc fragments wrap each test in ITK's try/catch, output redirection and
  # --compare regression checking, exactly as ITK's CreateTestDriver does.
  set(CMAKE_TESTDRIVER_BEFORE_TESTMAIN "#include \"itkTestDriverBeforeTest.inc\"")
  set(CMAKE_TESTDRIVER_AFTER_TESTMAIN "#include \"itkTestDriverAfterTest.inc\"")
  create_test_sourcelist(_TSurfaces_driver_sources TSurfacesTestDriver.cxx
    ${TSurfaces_ITK_TESTS}
    EXTRA_INCLUDE itkTestDriverIncludeRequiredIOFactories.h
    FUNCTION ProcessArgumentsAndRegisterRequiredFactories
    )
  add_executable(TSurfacesTestDriver ${_TSurfaces_driver_sources})
  target_link_libraries(TSurfacesTestDriver PRIVATE TSurfacesTestSupport ${ITK_LIBRARIES})

  # tsurfaces_add_regression_test(NAME <name> COMMAND [TSurfacesTestDriver] <driver args...>
  #                               [LABELS <labels...>] [TIMEOUT <seconds>])
  # <driver args> are what ITK's itk_add_test takes after the driver, for example
  #   --compare <baseline> <output> --compareIntensityTolerance 1 <testFunction> <args...>
  function(tsurfaces_add_regression_test)
    cmake_parse_arguments(_ts "" "NAME;TIMEOUT" "COMMAND;LABELS" ${ARGN})
    if(NOT _ts_NAME OR NOT _ts_COMMAND)
      message(FATAL_ERROR "tsurfaces_add_regression_test: NAME and COMMAND are required")
    endif()
    list(GET _ts_COMMAND 0 _ts_first)
    if(_ts_first STREQUAL "TSurfacesTestDriver")
      list(REMOVE_AT _ts_COMMAND 0)
    endif()
    add_test(NAME ${_ts_NAME}
      COMMAND TSurfacesTestDriver ${_ts_COMMAND}
      WORKING_DIRECTORY "${TSurfaces_TEST_OUTPUT_DIR}"
      )
    set(_ts_labels regression ${_ts_LABELS})
    set_tests_properties(${_ts_NAME} PROPERTIES LABELS "${_ts_labels}")
    if(_ts_TIMEOUT)
      set_tests_properties(${_ts_NAME} PROPERTIES TIMEOUT ${_ts_TIMEOUT})
    endif()
  endfunction()

  #------------------------------------------------------------------------
  # BEGIN Python wrapping checks (standalone build: no ITK with wrapping here).
  #   TSurfacesWrappingInstantiationTest  compiles, in C++, the template
  #       instantiations wrapping/*.wrap declare, generated from them at
  #       configure time (re-generated when a .wrap file changes);
  #   TSurfacesWrappingCoverageTest  fails when a public filter header has no
  #       .wrap file.
  # See test/wrapping/TSurfacesWrappingTests.cmake.
  #------------------------------------------------------------------------
  include("${CMAKE_CURRENT_SOURCE_DIR}/wrapping/TSurfacesWrappingTests.cmake")
  tsurfaces_add_wrapping_tests()
  # END Python wrapping checks
endif()

file(MAKE_DIRECTORY "${TSurfaces_TEST_OUTPUT_DIR}")

# The tool's readers, which the tests share, load GDCM from the DICOM module (tools/dicom).
if(NOT TARGET tsurfaces-dicom)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../tools/dicom ${CMAKE_CURRENT_BINARY_DIR}/dicom)
endif()
target_link_libraries(TSurfacesGTestDriver PRIVATE TSurfacesDicomModuleAccess)
add_dependencies(TSurfacesGTestDriver tsurfaces-dicom)

# Paths the test code can use (string literals).
foreach(_ts_driver TSurfacesGTestDriver TSurfacesTestDriver)
  target_compile_definitions(${_ts_driver} PRIVATE
    "TSurfaces_TEST_OUTPUT_DIR=\"${TSurfaces_TEST_OUTPUT_DIR}\""
    "TSurfaces_TEST_INPUT_DIR=\"${TSurfaces_TEST_INPUT_DIR}\""
    "TSurfaces_TEST_BASELINE_DIR=\"${TSurfaces_TEST_BASELINE_DIR}\""
    "TSurfaces_DATA_ROOT=\"${TSurfaces_DATA_ROOT}\""
    )
endforeach()

#--------------------------------------------------------------------------
# Regression tests (ITK-style driver). Shorthands for the paths:
set(_ts_base "${TSurfaces_TEST_BASELINE_DIR}")
set(_ts_out "${TSurfaces_TEST_OUTPUT_DIR}")
#--------------------------------------------------------------------------

tsurfaces_add_regression_test(NAME itkTSurfacesSmokeTest
  COMMAND TSurfacesTestDriver
    --compare "${_ts_base}/itkTSurfacesSmokeTest.png" "${_ts_out}/itkTSurfacesSmokeTest.png"
    itkTSurfacesSmokeTest "${_ts_out}/itkTSurfacesSmokeTest.png"
  )

#--------------------------------------------------------------------------
# The command-line tool: contract tests and regression tests on ITK's example data.
if(TARGET tsurfaces)
  include(${CMAKE_CURRENT_SOURCE_DIR}/cli/TSurfacesCommandLineTests.cmake)
  # The DICOM series test runs the tool on a series it writes and on the volume it wrote it from.
  target_compile_definitions(TSurfacesGTestDriver PRIVATE "TSurfaces_TOOL_PATH=\"$<TARGET_FILE:tsurfaces>\"")
  add_dependencies(TSurfacesGTestDriver tsurfaces)
endif()

#--------------------------------------------------------------------------
# The layers of docs/architecture.md: each file includes only its own layer and the layers above it.
add_test(NAME TSurfacesLayerIncludesTest
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/.. -P ${CMAKE_CURRENT_SOURCE_DIR}/CheckLayerIncludes.cmake)
set_tests_properties(TSurfacesLayerIncludesTest PROPERTIES LABELS layers)
