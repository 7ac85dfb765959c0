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

# tsurfaces_add_python_check(NAME name MODULES "numpy, scipy" LABEL label WHAT "what it is" ARGS script args...):
# a ctest that runs a script of this folder with Debian's /usr/bin/python3 (setup.sh installs the modules), added
# only when that Python imports the modules; otherwise a status line says which test is missing and why.
find_program(TSurfaces_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
function(tsurfaces_add_python_check)
  cmake_parse_arguments(_check "" "NAME;MODULES;LABEL;WHAT" "ARGS" ${ARGN})
  if(NOT (TSurfaces_BUILD_TESTING AND TARGET tsurfaces AND TSurfaces_SYSTEM_PYTHON))
    return()
  endif()
  execute_process(COMMAND ${TSurfaces_SYSTEM_PYTHON} -c "import ${_check_MODULES}"
    RESULT_VARIABLE _modules OUTPUT_QUIET ERROR_QUIET)
  if(NOT _modules EQUAL 0)
    message(STATUS "TSurfaces: /usr/bin/python3 lacks one of ${_check_MODULES}; ${_check_WHAT} is not added")
    return()
  endif()
  list(GET _check_ARGS 0 _script)
  list(REMOVE_AT _check_ARGS 0)
  add_test(NAME ${_check_NAME}
    COMMAND ${TSurfaces_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${_script} --build ${PROJECT_BINARY_DIR} ${_check_ARGS})
  set_tests_properties(${_check_NAME} PROPERTIES LABELS ${_check_LABEL})
endfunction()

# The property the defaults are chosen by (issue 13): on the 40 cases of the randomised thin-structure family
# (curved tubes, spirals, combs, trees, 3-8 voxels wide, 2D and 3D, seeded at an end), the default run's Dice
# is within 0.01 of the conservative reference configuration's on every case.
tsurfaces_add_python_check(NAME TSurfacesThinStructureFamilyDefaultsKeepTheReference MODULES "numpy, nibabel"
  LABEL family WHAT "the thin-structure family test"
  ARGS thin_structures.py --workdir ${CMAKE_CURRENT_BINARY_DIR}/thin_structures_test --check 0.01)

# The approximation of point clouds (issue 17) on clouds no one tuned it to: ten cases of the randomised 2D family
# of benchmarks/point_clouds.py (1-3 smooth blobs with holes and slots, 8-30 units apart), every clean cloud with
# the truth's objects and holes and both 95th-percentile distances within one unit.
tsurfaces_add_python_check(NAME TSurfacesPointCloudFamilyKeepsTopologyAndBound MODULES "numpy, scipy, skimage"
  LABEL family WHAT "the point-cloud family test"
  ARGS point_clouds.py --work ${CMAKE_CURRENT_BINARY_DIR}/point_clouds_test --count 10 --first 101 --check)

# The same in 3D on four held-out cases of benchmarks/point_clouds_3d.py (one or two balls, tori and balls with a
# tunnel), each as a clean cloud one unit apart and as the marching cubes' own dense, uneven vertices: the truth's
# objects and genus and both 95th-percentile distances within one unit.
tsurfaces_add_python_check(NAME TSurfacesPointCloudFamily3DKeepsTopologyAndBound MODULES "numpy, scipy, skimage"
  LABEL family WHAT "the 3D point-cloud family test"
  ARGS point_clouds_3d.py --work ${CMAKE_CURRENT_BINARY_DIR}/point_clouds_3d_test --count 4 --first 101
       --clouds clean,dense --check)

# The corpus callosum of ITK's BrainMidSagittalSlice.png (issue 15): from the seeds of ITK's shape-guided geodesic
# active contour example, the cell-seeded, spring-tied run is one region without holes, within Dice 0.9 of that
# level set and no leak, where the plain run leaks into the fornix. Needs ITK's example data (setup.sh installs
# insighttoolkit5-examples).
set(_ts_example_data /usr/share/doc/insighttoolkit5-examples/examples/Data)
if(EXISTS ${_ts_example_data}/CorpusCallosumMeanShape.mha)
  tsurfaces_add_python_check(NAME TSurfacesCorpusCallosumCellsAgreeWithTheShapePriorLevelSet
    MODULES "numpy, scipy, PIL" LABEL cells WHAT "the corpus callosum test"
    ARGS corpus_callosum.py --data ${_ts_example_data} --work ${CMAKE_CURRENT_BINARY_DIR}/corpus_callosum_test --check)
endif()

# In the spirit of thesis 7.3.3 (issue 15): three cells grown from one seed at the apex of a left-ventricle phantom
# keep the T-surface in the chamber and the aorta (Dice >= 0.9), out of the atrium behind a narrow opening, which
# the plain T-surface fills; with --topology preserve one surface of genus 0.
tsurfaces_add_python_check(NAME TSurfacesVentricleCellsKeepTheModelOutOfTheAtrium MODULES "numpy, scipy, nibabel"
  LABEL cells WHAT "the ventricle cells test"
  ARGS ventricle_cells.py --work ${CMAKE_CURRENT_BINARY_DIR}/ventricle_cells_test --check)

# Forces in tiles (issue 14): on every phantom, --forces tiles agrees with --forces images (Dice >= 0.999 with the
# default window, >= 0.995 and the truth's Dice kept with a 16-voxel window), and the default run whose window holds
# most of the image is the whole-image run to the byte (test/cli/check_force_tiles.py).
if(TSurfaces_BUILD_TESTING AND TARGET tsurfaces AND TSurfaces_SYSTEM_PYTHON)
  execute_process(COMMAND ${TSurfaces_SYSTEM_PYTHON} -c "import numpy, nibabel"
    RESULT_VARIABLE _ts_tiles_modules OUTPUT_QUIET ERROR_QUIET)
  if(_ts_tiles_modules EQUAL 0)
    add_test(NAME TSurfacesForceTilesAgreeWithWholeImages
      COMMAND ${TSurfaces_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/test/cli/check_force_tiles.py
        --tool $<TARGET_FILE:tsurfaces> --phantoms $<TARGET_FILE:TSurfacesPhantoms>
        --workdir ${CMAKE_CURRENT_BINARY_DIR}/force_tiles_test)
    set_tests_properties(TSurfacesForceTilesAgreeWithWholeImages PROPERTIES LABELS "cli" TIMEOUT 600)
    # A file of bytes stays bytes in memory with tiles and is cast for whole images: the same mesh and label image
    # as the same values stored as floats, to the byte (test/cli/check_byte_input.py).
    add_test(NAME TSurfacesByteImagesSegmentAsTheirFloats
      COMMAND ${TSurfaces_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/test/cli/check_byte_input.py
        --tool $<TARGET_FILE:tsurfaces> --phantoms $<TARGET_FILE:TSurfacesPhantoms>
        --workdir ${CMAKE_CURRENT_BINARY_DIR}/byte_input_test)
    set_tests_properties(TSurfacesByteImagesSegmentAsTheirFloats PROPERTIES LABELS "cli" TIMEOUT 300)
  endif()
endif()
