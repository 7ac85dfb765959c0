#==========================================================================
# TSurfaces benchmarks (Google Benchmark). Only added when find_package(benchmark)
# succeeded in the top-level CMakeLists.txt. Not registered with ctest.
#==========================================================================

set(TSurfaces_BENCHMARKS
  TSurfacesEngineBenchmark.cxx
  )

foreach(_ts_source IN LISTS TSurfaces_BENCHMARKS)
  get_filename_component(_ts_name "${_ts_source}" NAME_WE)
  add_executable(${_ts_name} ${_ts_source})
  target_link_libraries(${_ts_name} PRIVATE TSurfaces::TSurfaces benchmark::benchmark)
endforeach()
