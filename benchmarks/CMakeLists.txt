#==========================================================================
# TSurfaces benchmarks. Only added when find_package(benchmark) succeeded in the
# top-level CMakeLists.txt. One of them is also a test (below).
#
# - TSurfacesEngineBenchmark: Google Benchmark micro-benchmark of the ACD engine.
# - TSurfacesPeers, TSurfacesPhantoms: plain programs used by compare_peers.py, the
#   side-by-side comparison of the tsurfaces tool with ITK's level sets and
#   scikit-image's morphological snakes (run it with Debian's /usr/bin/python3).
#==========================================================================

set(TSurfaces_BENCHMARKS
  TSurfacesEngineBenchmark.cxx
  TSurfacesPeers.cxx
  TSurfacesPhantoms.cxx
  TSurfacesThinStructures.cxx
  )

# The programs that are Google Benchmark micro-benchmarks; the others are plain mains.
set(TSurfaces_GOOGLE_BENCHMARKS
  TSurfacesEngineBenchmark
  )

foreach(_ts_source IN LISTS TSurfaces_BENCHMARKS)
  get_filename_component(_ts_name "${_ts_source}" NAME_WE)
  add_executable(${_ts_name} ${_ts_source})
  # The phantoms (TSurfacesPhantoms) and the engine come from the test support.
  target_link_libraries(${_ts_name} PRIVATE TSurfacesTestSupport ${ITK_LIBRARIES})
  target_include_directories(${_ts_name} PRIVATE ${PROJECT_SOURCE_DIR}/tools/common)
  if(_ts_name IN_LIST TSurfaces_GOOGLE_BENCHMARKS)
    target_link_libraries(${_ts_name} PRIVATE benchmark::benchmark)
  endif()
endforeach()

# The engine's invariants over 10^5 random 2D and 3D deformation steps (issue 20): a program to run by hand, not a
# test (about half an hour; docs/engine.md has its figures). It reuses the tests' invariant checks, which need
# GoogleTest's assertion type.
find_package(GTest QUIET)
if(TARGET GTest::gtest)
  add_executable(TSurfacesLongRunInvariants TSurfacesLongRunInvariants.cxx)
  target_link_libraries(TSurfacesLongRunInvariants PRIVATE TSurfacesTestSupport ${ITK_LIBRARIES} GTest::gtest)
endif()

# The property the defaults are chosen by (issue 13): on the 40 cases of the randomised thin-structure family
# (curved tubes, spirals, combs, trees, 3-8 voxels wide, 2D and 3D, seeded at an end), the default run's Dice
# is within 0.01 of the conservative reference configuration's on every case. Needs Debian's Python with
# numpy and nibabel (setup.sh installs them).
find_program(TSurfaces_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(TSurfaces_BUILD_TESTING AND TARGET tsurfaces AND TSurfaces_SYSTEM_PYTHON)
  execute_process(COMMAND ${TSurfaces_SYSTEM_PYTHON} -c "import numpy, nibabel"
    RESULT_VARIABLE _ts_python_modules OUTPUT_QUIET ERROR_QUIET)
  if(_ts_python_modules EQUAL 0)
    add_test(NAME TSurfacesThinStructureFamilyDefaultsKeepTheReference
      COMMAND ${TSurfaces_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/thin_structures.py
        --build ${PROJECT_BINARY_DIR} --workdir ${CMAKE_CURRENT_BINARY_DIR}/thin_structures_test --check 0.01)
    set_tests_properties(TSurfacesThinStructureFamilyDefaultsKeepTheReference PROPERTIES LABELS family)
  else()
    message(STATUS "TSurfaces: /usr/bin/python3 lacks numpy or nibabel; the thin-structure family test is not added")
  endif()
endif()

# The approximation of point clouds (issue 17) on clouds no one tuned it to: ten cases of the randomised 2D family
# of benchmarks/point_clouds.py (1-3 smooth blobs with holes and slots, 8-30 units apart), every clean cloud with
# the truth's objects and holes and both 95th-percentile distances within one unit. Needs numpy, scipy and
# scikit-image (setup.sh installs them).
if(TSurfaces_BUILD_TESTING AND TARGET tsurfaces AND TSurfaces_SYSTEM_PYTHON)
  execute_process(COMMAND ${TSurfaces_SYSTEM_PYTHON} -c "import numpy, scipy, skimage"
    RESULT_VARIABLE _ts_point_cloud_modules OUTPUT_QUIET ERROR_QUIET)
  if(_ts_point_cloud_modules EQUAL 0)
    add_test(NAME TSurfacesPointCloudFamilyKeepsTopologyAndBound
      COMMAND ${TSurfaces_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/point_clouds.py
        --build ${PROJECT_BINARY_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/point_clouds_test --count 10 --first 101 --check)
    set_tests_properties(TSurfacesPointCloudFamilyKeepsTopologyAndBound PROPERTIES LABELS family)
  else()
    message(STATUS "TSurfaces: /usr/bin/python3 lacks numpy, scipy or scikit-image; the point-cloud family test is not added")
  endif()
endif()

# The corpus callosum of ITK's BrainMidSagittalSlice.png (issue 15): from the seeds of ITK's shape-guided geodesic
# active contour example, the cell-seeded, spring-tied run is one region without holes, within Dice 0.9 of that
# level set and no leak, where the plain run leaks into the fornix. Needs ITK's example data (setup.sh installs
# insighttoolkit5-examples) and numpy, scipy and Pillow.
set(_ts_example_data /usr/share/doc/insighttoolkit5-examples/examples/Data)
if(TSurfaces_BUILD_TESTING AND TARGET tsurfaces AND TSurfaces_SYSTEM_PYTHON AND EXISTS
   ${_ts_example_data}/CorpusCallosumMeanShape.mha)
  execute_process(COMMAND ${TSurfaces_SYSTEM_PYTHON} -c "import numpy, scipy, PIL"
    RESULT_VARIABLE _ts_callosum_modules OUTPUT_QUIET ERROR_QUIET)
  if(_ts_callosum_modules EQUAL 0)
    add_test(NAME TSurfacesCorpusCallosumCellsAgreeWithTheShapePriorLevelSet
      COMMAND ${TSurfaces_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/corpus_callosum.py
        --build ${PROJECT_BINARY_DIR} --data ${_ts_example_data} --work ${CMAKE_CURRENT_BINARY_DIR}/corpus_callosum_test
        --check)
    set_tests_properties(TSurfacesCorpusCallosumCellsAgreeWithTheShapePriorLevelSet PROPERTIES LABELS cells)
  else()
    message(STATUS "TSurfaces: /usr/bin/python3 lacks numpy, scipy or Pillow; the corpus callosum test is not added")
  endif()
endif()

# In the spirit of thesis 7.3.3 (issue 15): three cells grown from one seed at the apex of a left-ventricle phantom
# keep the T-surface in the chamber and the aorta (Dice >= 0.9), out of the atrium behind a narrow opening, which
# the plain T-surface fills; with --topology preserve one surface of genus 0. Needs numpy, scipy and nibabel.
if(TSurfaces_BUILD_TESTING AND TARGET tsurfaces AND TSurfaces_SYSTEM_PYTHON)
  execute_process(COMMAND ${TSurfaces_SYSTEM_PYTHON} -c "import numpy, scipy, nibabel"
    RESULT_VARIABLE _ts_ventricle_modules OUTPUT_QUIET ERROR_QUIET)
  if(_ts_ventricle_modules EQUAL 0)
    add_test(NAME TSurfacesVentricleCellsKeepTheModelOutOfTheAtrium
      COMMAND ${TSurfaces_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/ventricle_cells.py
        --build ${PROJECT_BINARY_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/ventricle_cells_test --check)
    set_tests_properties(TSurfacesVentricleCellsKeepTheModelOutOfTheAtrium PROPERTIES LABELS cells)
  else()
    message(STATUS "TSurfaces: /usr/bin/python3 lacks numpy, scipy or nibabel; the ventricle cells test is not added")
  endif()
endif()
