#==========================================================================
# libFuzzer targets (issue 20), built with TSurfaces_BUILD_FUZZERS=ON and clang:
#   TSurfacesInputFilesFuzzer   every file reader of the tool (images before and through ITK, seeds, points)
#   TSurfacesCommandLineFuzzer  the parsers of segment, cells and approximate
# Each is built with AddressSanitizer and UndefinedBehaviorSanitizer; a test runs each for a fixed number of
# inputs from a fixed seed (reproducible), starting from the corpora make_corpus.py writes. The input files' target
# forks a reading process for each image, as the tool does (about 75 inputs a second under ASan: 10 000 in about
# 140 s); the command lines' runs 20 000 in about 10 s.
# test/sanitizers/lsan.supp leaves out the leaks of ITK's own readers on damaged files.
#==========================================================================
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TSurfaces_BUILD_FUZZERS needs clang (libFuzzer is clang's): -DCMAKE_CXX_COMPILER=clang++")
endif()
find_package(ZLIB REQUIRED)
find_package(JPEG REQUIRED)
if(NOT TARGET tsurfaces-dicom)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../../tools/dicom ${CMAKE_CURRENT_BINARY_DIR}/dicom)
endif()

set(_fuzz_sanitizers fuzzer)
if(NOT TSurfaces_USE_SANITIZERS)
  list(APPEND _fuzz_sanitizers address undefined)
endif()
string(REPLACE ";" "," _fuzz_sanitizers "${_fuzz_sanitizers}")

find_program(TSurfaces_CORPUS_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
set(_corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus)
if(TSurfaces_CORPUS_PYTHON)
  add_test(NAME fuzz.MakeCorpus
    COMMAND ${TSurfaces_CORPUS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/make_corpus.py
      --input ${PROJECT_SOURCE_DIR}/test/Input --output ${_corpus})
  set_tests_properties(fuzz.MakeCorpus PROPERTIES FIXTURES_SETUP fuzz.corpus LABELS fuzz)
endif()

# name, inputs of the test's run, longest input in bytes
foreach(_fuzzer "InputFiles;input-files;10000;16384" "CommandLine;command-line;20000;1024")
  list(GET _fuzzer 0 _name)
  list(GET _fuzzer 1 _folder)
  list(GET _fuzzer 2 _runs)
  list(GET _fuzzer 3 _length)
  set(_target TSurfaces${_name}Fuzzer)
  add_executable(${_target} ${_target}.cxx)
  target_compile_options(${_target} PRIVATE -fsanitize=${_fuzz_sanitizers} -fno-omit-frame-pointer)
  target_link_options(${_target} PRIVATE -fsanitize=${_fuzz_sanitizers})
  target_include_directories(${_target} PRIVATE ${PROJECT_SOURCE_DIR}/tools/common ${PROJECT_SOURCE_DIR}/tools/tsurfaces)
  target_compile_definitions(${_target} PRIVATE TSURFACES_VERSION="${PROJECT_VERSION}")
  target_link_libraries(${_target} PRIVATE TSurfaces::TSurfaces ${ITK_LIBRARIES} ZLIB::ZLIB JPEG::JPEG
    TSurfacesDicomModuleAccess)
  add_dependencies(${_target} tsurfaces-dicom)
  if(TSurfaces_CORPUS_PYTHON)
    # New inputs go to the first folder; the made corpus is only read.
    add_test(NAME fuzz.${_name}
      COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:suppressions=${PROJECT_SOURCE_DIR}/test/sanitizers/ubsan.supp
        LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/test/sanitizers/lsan.supp:print_suppressions=0
        $<TARGET_FILE:${_target}> -seed=1 -runs=${_runs} -max_len=${_length} -timeout=20 -rss_limit_mb=2048
        -print_final_stats=1 ${CMAKE_CURRENT_BINARY_DIR}/found-${_folder} ${_corpus}/${_folder})
    set_tests_properties(fuzz.${_name} PROPERTIES FIXTURES_REQUIRED fuzz.corpus LABELS fuzz TIMEOUT 900)
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/found-${_folder})
  endif()
endforeach()
