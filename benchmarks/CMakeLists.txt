#==========================================================================
# TSurfaces benchmarks. Only added when find_package(benchmark) succeeded in the
# top-level CMakeLists.txt. Not registered with ctest.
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
