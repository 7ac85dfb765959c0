#==========================================================================
# TSurfacesWrappingTests.cmake -- included by test/CMakeLists.txt (standalone
# build only; inside ITK the wrapping is built for real).
#
# tsurfaces_add_wrapping_tests() adds
#   TSurfacesWrappingInstantiationTest  an executable, and a test of the same
#       name, compiling in C++ the template instantiations wrapping/*.wrap
#       declare (generated at configure time by GenerateWrapInstantiations.cmake,
#       re-generated whenever a .wrap file changes) and creating one object of
#       each wrapped itk::Object class;
#   TSurfacesWrappingCoverageTest  a test failing when a public filter header of
#       include/ has no .wrap file, or a .wrap file wraps no header of include/
#       (CheckWrapCoverage.cmake; checked at configure time too, with a warning).
#
# Cache variables (advanced) for trying other wrapping configurations:
#   TSurfaces_WRAPPING_TEST_IMAGE_DIMS  stands for ITK_WRAP_IMAGE_DIMS (2;3)
#   TSurfaces_WRAPPING_TEST_REAL_TYPES  stands for WRAP_ITK_REAL (F)
#   TSurfaces_WRAPPING_TEST_INTEGER_TYPES  stands for WRAP_ITK_INT (UC;US;SS, the
#       integer types of ITK's Python wheels)
#==========================================================================

set(_tsurfaces_wrapping_test_dir "${CMAKE_CURRENT_LIST_DIR}")

function(tsurfaces_add_wrapping_tests)
  if(COMMAND itk_wrap_module)
    # ITK's wrapping is loaded: its real macros build the wrapping; nothing to emulate.
    return()
  endif()

  set(TSurfaces_WRAPPING_TEST_IMAGE_DIMS "2;3" CACHE STRING
    "Image dimensions the wrapping instantiation test emulates (ITK_WRAP_IMAGE_DIMS)")
  set(TSurfaces_WRAPPING_TEST_REAL_TYPES "F" CACHE STRING
    "Real pixel types the wrapping instantiation test emulates (WRAP_ITK_REAL: F, D)")
  set(TSurfaces_WRAPPING_TEST_INTEGER_TYPES "UC;US;SS" CACHE STRING
    "Integer pixel types the wrapping instantiation test emulates (WRAP_ITK_INT: UC, US, SS, ...)")
  mark_as_advanced(TSurfaces_WRAPPING_TEST_IMAGE_DIMS TSurfaces_WRAPPING_TEST_REAL_TYPES
    TSurfaces_WRAPPING_TEST_INTEGER_TYPES)

  set(source_dir "${TSurfaces_SOURCE_DIR}")
  set(wrap_dir "${source_dir}/wrapping")
  set(include_dir "${source_dir}/include")
  set(generator "${_tsurfaces_wrapping_test_dir}/GenerateWrapInstantiations.cmake")
  set(coverage "${_tsurfaces_wrapping_test_dir}/CheckWrapCoverage.cmake")
  set(generated_dir "${CMAKE_CURRENT_BINARY_DIR}/wrapping")
  set(generated "${generated_dir}/TSurfacesWrapInstantiations.inc")

  # Re-run CMake (and so the generator) when a .wrap file is added, removed or changed,
  # or when a public header appears (for the coverage check).
  file(GLOB wrap_files CONFIGURE_DEPENDS "${wrap_dir}/*.wrap")
  file(GLOB public_headers CONFIGURE_DEPENDS
    "${include_dir}/itkTSurface*ImageFilter.h"
    "${include_dir}/itkTSurfaceImageToMeshFilter.h"
    )
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${wrap_files} "${generator}" "${coverage}")

  #------------------------------------------------------------------------
  # The instantiations the .wrap files declare.
  #------------------------------------------------------------------------
  string(REPLACE ";" "," dims "${TSurfaces_WRAPPING_TEST_IMAGE_DIMS}")
  string(REPLACE ";" "," reals "${TSurfaces_WRAPPING_TEST_REAL_TYPES}")
  string(REPLACE ";" "," ints "${TSurfaces_WRAPPING_TEST_INTEGER_TYPES}")
  set(guards "")
  if(DEFINED TSurfaces_WRAP_TopologyAdaptiveModel)
    list(APPEND guards "-DTSurfaces_WRAP_TopologyAdaptiveModel=${TSurfaces_WRAP_TopologyAdaptiveModel}")
  endif()
  execute_process(
    COMMAND "${CMAKE_COMMAND}"
      "-DTSW_WRAP_DIR=${wrap_dir}"
      "-DTSW_OUTPUT=${generated}"
      "-DTSW_IMAGE_DIMS=${dims}"
      "-DTSW_REAL_TYPES=${reals}"
      "-DTSW_INT_TYPES=${ints}"
      ${guards}
      -P "${generator}"
    RESULT_VARIABLE result
    OUTPUT_VARIABLE output
    ERROR_VARIABLE output
    )
  string(STRIP "${output}" output)
  if(result EQUAL 0)
    message(STATUS "TSurfaces: wrapping instantiation test, from ${wrap_dir}/*.wrap:\n${output}")
  else()
    # Keep configuring (the rest of the project is fine); the test target carries the error.
    message(WARNING "TSurfaces: reading the .wrap files failed; TSurfacesWrappingInstantiationTest "
                    "will not compile:\n${output}")
    if(EXISTS "${generated}.error")
      file(READ "${generated}.error" reason)
    else()
      set(reason "${output}")
    endif()
    string(REGEX REPLACE "[\r\n]+" " " reason "${reason}")
    string(REPLACE "\\" "/" reason "${reason}")
    string(REPLACE "\"" "'" reason "${reason}")
    file(MAKE_DIRECTORY "${generated_dir}")
    # Only the #error line matters; the definitions written after it give the test source every name it uses,
    # so the compiler reports that one line and no errors about missing names.
    file(WRITE "${generated}"
      "#error \"wrapping/*.wrap: ${reason} (GenerateWrapInstantiations.cmake)\"\n"
      "namespace tsurfaces_wrapping\n{\n"
      "constexpr unsigned int NumberOfWrapFiles = 0;\n"
      "constexpr unsigned int NumberOfWrappedTypes = 0;\n"
      "constexpr unsigned int NumberOfWrappedObjects = 0;\n"
      "inline unsigned int\nCheckWrappedObjects()\n{\n  return 1;\n}\n"
      "} // namespace tsurfaces_wrapping\n")
  endif()

  add_executable(TSurfacesWrappingInstantiationTest
    "${_tsurfaces_wrapping_test_dir}/TSurfacesWrappingInstantiationTest.cxx"
    "${generated}"
    )
  set_source_files_properties("${generated}" PROPERTIES HEADER_FILE_ONLY ON GENERATED ON)
  target_include_directories(TSurfacesWrappingInstantiationTest PRIVATE "${generated_dir}")
  target_link_libraries(TSurfacesWrappingInstantiationTest PRIVATE TSurfaces::TSurfaces)
  # The test only has to compile and create objects: no optimisation keeps the one large
  # translation unit (every wrapped class, 2D and 3D) quick to build.
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(TSurfacesWrappingInstantiationTest PRIVATE -O0)
  endif()
  add_test(NAME TSurfacesWrappingInstantiationTest COMMAND TSurfacesWrappingInstantiationTest)
  set_tests_properties(TSurfacesWrappingInstantiationTest PROPERTIES LABELS wrapping)

  #------------------------------------------------------------------------
  # Every public filter header has a .wrap file.
  #------------------------------------------------------------------------
  set(coverage_arguments "-DTSW_INCLUDE_DIR=${include_dir}" "-DTSW_WRAP_DIR=${wrap_dir}" -P "${coverage}")
  execute_process(
    COMMAND "${CMAKE_COMMAND}" ${coverage_arguments}
    RESULT_VARIABLE result
    OUTPUT_QUIET
    ERROR_VARIABLE output
    )
  if(NOT result EQUAL 0)
    string(STRIP "${output}" output)
    message(WARNING "TSurfaces: TSurfacesWrappingCoverageTest will fail:\n${output}")
  endif()
  add_test(NAME TSurfacesWrappingCoverageTest COMMAND "${CMAKE_COMMAND}" ${coverage_arguments})
  set_tests_properties(TSurfacesWrappingCoverageTest PROPERTIES LABELS wrapping)
endfunction()
