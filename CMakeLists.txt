#==========================================================================
#
#   TSurfaces: topology-adaptive deformable models (T-snakes / T-surfaces)
#   as an ITK remote module.
#
#   Licensed under the Apache License, Version 2.0 (see LICENSE).
#
#==========================================================================
cmake_minimum_required(VERSION 3.16)

# C is enabled on purpose: ITK's configuration runs an HDF5 check that needs it.
project(TSurfaces VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# The ITK modules, read off the #includes. Naming the components matters with Debian's ITK 5.2: without
# COMPONENTS every module is pulled in and linking fails for want of FFTW.
#
# TSurfaces_ITK_COMPONENTS: what the library's headers (include/) and sources (src/) include, and so what
# its users need; the exported package (cmake/TSurfacesConfig.cmake.in) finds exactly these, and
# itk-module.cmake's DEPENDS lists the same.
#   ITKCommon  itkImage, itkImageToImageFilter, the region iterators, itkObject, itkMultiThreaderBase,
#              itkPoint/Vector/CovariantVector/Matrix, itkLineCell, itkTriangleCell, itkMacro, itkConfigure
#   ITKMesh    itkMesh, itkImageToMeshFilter
set(TSurfaces_ITK_COMPONENTS
  ITKCommon
  ITKMesh
  )
# TSurfaces_ITK_PROGRAM_COMPONENTS: what the project's own programs add (the test support of test/support/,
# the tests, the tool, the examples and the benchmarks); itk-module.cmake's TEST_DEPENDS lists the tests'
# share. Never exported.
set(TSurfaces_ITK_PROGRAM_COMPONENTS
  ITKSmoothing                    # test support: itkDiscreteGaussianImageFilter (PhantomImageSource)
  ITKConnectedComponents          # tests, TSurfacesPhantoms: itkConnectedComponentImageFilter
  ITKMathematicalMorphology       # tests: itkBinaryBallStructuringElement
  ITKBinaryMathematicalMorphology # tests: itkBinaryErodeImageFilter
  ITKTestKernel                   # the ITK-style test driver (itkTestDriver*.inc, --compare)
  ITKThresholding                 # TSurfacesPeers: itkBinaryThresholdImageFilter
  ITKImageIntensity               # TSurfacesPeers: itkSigmoidImageFilter
  ITKImageGradient                # TSurfacesPeers: itkGradientMagnitudeRecursiveGaussianImageFilter
  ITKAnisotropicSmoothing         # TSurfacesPeers: itkCurvatureAnisotropicDiffusionImageFilter
  ITKLevelSets                    # TSurfacesPeers: the threshold, geodesic and shape-prior level-set filters
  ITKLevelSetsv4                  # TSurfacesPeers: Shi's sparse level set (itkShiSparseLevelSetImage)
  ITKLabelMap                     # TSurfacesPeers: itkLabelMapToLabelImageFilter (Shi's inside)
  ITKRegionGrowing                # TSurfacesPeers: itkConnectedThresholdImageFilter (the flood fill)
  ITKIOImageBase                  # itkImageFileReader/Writer, itkImageIOFactory
  ITKIOMeshBase                   # itkMeshFileWriter (the tool's .obj/.off/.gii, the example's .vtk)
  # The file formats the programs read and write: the IO factories UseITK registers for them.
  ITKIOPNG
  ITKIOMeta
  ITKIONIFTI
  ITKIONRRD
  ITKIOGDCM
  ITKIOJPEG
  ITKIOTIFF
  ITKIOBMP
  ITKIOMeshVTK
  ITKIOMeshOBJ
  ITKIOMeshOFF
  ITKIOMeshGifti
  )

#--------------------------------------------------------------------------
# The superquadric cells' headers include Eigen 3.4 (not ITK's internal copy through ITK_EIGEN()). Inside ITK's
# module system Eigen's include directory becomes a system include directory of the module, so that ITK passes
# it to everything that includes the module's headers, the wrapping's CastXML among them. Where no Eigen 3.4 is
# installed (the manylinux containers that build ITK's wheels), ITK's own copy serves, through the
# Eigen3Config.cmake ITK writes for external modules (ITKInternalEigen3_DIR, set when ITK uses its internal Eigen).
# And the module's library is named, as ITK modules name theirs before itk_module_impl(): the module's test
# module and the wrapping's Python module link ${TSurfaces_LIBRARIES}.
#--------------------------------------------------------------------------
macro(tsurfaces_prepare_itk_module)
  find_package(Eigen3 3.4 QUIET NO_MODULE)
  if(NOT Eigen3_FOUND AND DEFINED ITKInternalEigen3_DIR)
    set(Eigen3_DIR "${ITKInternalEigen3_DIR}")
    find_package(Eigen3 3.4 NO_MODULE)
  endif()
  if(NOT Eigen3_FOUND)
    message(FATAL_ERROR "TSurfaces needs Eigen 3.4 (Debian: libeigen3-dev), or an ITK whose internal Eigen is 3.4")
  endif()
  get_target_property(TSurfaces_SYSTEM_INCLUDE_DIRS Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  set(TSurfaces_LIBRARIES TSurfaces)
endmacro()

#--------------------------------------------------------------------------
# Mode 1: remote module inside an ITK build (Modules/Remote/TSurfaces).
#
# ITK's module system reads itk-module.cmake, adds test/ itself as the
# TSurfaces-Test module (when BUILD_TESTING is on) and adds wrapping/ itself
# from ITK's Wrapping/Modules (when ITK_WRAP_PYTHON is on). Adding either of
# them here as well would register them twice, so this branch only calls
# itk_module_impl().
#--------------------------------------------------------------------------
if(ITK_SOURCE_DIR OR COMMAND itk_module_impl)
  tsurfaces_prepare_itk_module()
  itk_module_impl()
  return()
endif()

#--------------------------------------------------------------------------
# Mode 1b: external module through ITK's ITKModuleExternal.cmake, which needs an ITK *build* tree (ITK refuses
# install trees there) and builds the module the way ITK builds its own: test/ as the TSurfaces-Test module,
# wrapping/ (and wrapping/test/) when that ITK wraps Python. Taken
#   - when scikit-build configures the project for a wheel (SKBUILD; pyproject.toml), against the ITK build
#     tree of ITK's Python builds;
#   - when ITK_DIR (variable or environment) names an ITK build tree whose ITK_CMAKE_DIR holds
#     ITKModuleExternal.cmake (AUTO, the default);
#   - when TSurfaces_BUILD_AS_ITK_EXTERNAL_MODULE is ON.
# Debian's installed ITK is no build tree (its ITKConfig.cmake names no such directory), so the plain build of
# Mode 2 stays what CI and the tests use; OFF forces Mode 2 against a build tree as well.
#--------------------------------------------------------------------------
set(TSurfaces_BUILD_AS_ITK_EXTERNAL_MODULE AUTO CACHE STRING
  "Build through ITK's ITKModuleExternal.cmake: AUTO (for a wheel, or when ITK_DIR is an ITK build tree), ON, OFF")
set_property(CACHE TSurfaces_BUILD_AS_ITK_EXTERNAL_MODULE PROPERTY STRINGS AUTO ON OFF)
mark_as_advanced(TSurfaces_BUILD_AS_ITK_EXTERNAL_MODULE)

# Sets `out` to TRUE when `itk_dir` holds the ITKConfig.cmake of an ITK build tree with ITKModuleExternal.cmake.
function(tsurfaces_is_itk_build_tree itk_dir out)
  set(${out} FALSE PARENT_SCOPE)
  if(NOT itk_dir OR NOT EXISTS "${itk_dir}/ITKConfig.cmake")
    return()
  endif()
  # A build tree's ITKConfig.cmake names ITK's source CMake directory literally; an install tree's is relative to
  # its prefix (a variable).
  file(STRINGS "${itk_dir}/ITKConfig.cmake" cmake_dir_lines REGEX "^set\\(ITK_CMAKE_DIR \"[^$]*\"\\)")
  foreach(line IN LISTS cmake_dir_lines)
    string(REGEX REPLACE "^set\\(ITK_CMAKE_DIR \"([^\"]*)\"\\)$" "\\1" cmake_dir "${line}")
    if(EXISTS "${cmake_dir}/ITKModuleExternal.cmake" AND EXISTS "${cmake_dir}/ITKModuleMacros.cmake")
      set(${out} TRUE PARENT_SCOPE)
      return()
    endif()
  endforeach()
endfunction()

set(_ts_external FALSE)
set(_ts_external_reason "")
if(TSurfaces_BUILD_AS_ITK_EXTERNAL_MODULE STREQUAL "AUTO")
  if(SKBUILD)
    set(_ts_external TRUE)
    set(_ts_external_reason "configured by scikit-build for a wheel")
  else()
    set(_ts_itk_dir "${ITK_DIR}")
    if(NOT _ts_itk_dir AND DEFINED ENV{ITK_DIR})
      set(_ts_itk_dir "$ENV{ITK_DIR}")
    endif()
    tsurfaces_is_itk_build_tree("${_ts_itk_dir}" _ts_external)
    set(_ts_external_reason "ITK_DIR is the ITK build tree ${_ts_itk_dir}")
    unset(_ts_itk_dir)
  endif()
elseif(TSurfaces_BUILD_AS_ITK_EXTERNAL_MODULE)
  set(_ts_external TRUE)
  set(_ts_external_reason "TSurfaces_BUILD_AS_ITK_EXTERNAL_MODULE is ON")
endif()
if(_ts_external)
  message(STATUS "TSurfaces: external ITK module (ITKModuleExternal.cmake): ${_ts_external_reason}")
  find_package(ITK REQUIRED)
  if(TARGET TSurfaces)
    # ITK exports the module's library when it was built inside that ITK (Module_TSurfaces).
    message(FATAL_ERROR "The ITK at ${ITK_DIR} already contains TSurfaces (Module_TSurfaces): use that ITK's "
                        "module, or build against an ITK without it")
  endif()
  list(APPEND CMAKE_MODULE_PATH ${ITK_CMAKE_DIR})
  tsurfaces_prepare_itk_module()
  # Calls itk_module_impl() and adds test/ (and wrapping/ when wrapping is on).
  include(ITKModuleExternal)
  return()
endif()
unset(_ts_external)
unset(_ts_external_reason)

#--------------------------------------------------------------------------
# Mode 2: plain CMake project against an installed ITK (Debian's 5.2 or newer).
#--------------------------------------------------------------------------
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  set_property(CACHE CMAKE_BUILD_TYPE PROPERTY STRINGS Debug Release RelWithDebInfo MinSizeRel)
endif()

option(TSurfaces_BUILD_TESTING "Build the TSurfaces tests" ON)
option(TSurfaces_BUILD_EXAMPLES "Build the TSurfaces examples" ON)
option(TSurfaces_BUILD_TOOLS "Build the tsurfaces command-line tool" ON)
option(TSurfaces_BUILD_BENCHMARKS "Build the TSurfaces benchmarks (needs Google Benchmark)" ON)
# VTK in the tool, never in the library target: ON when VTK 9 with the tool's components is found
# (Debian: libvtk9-dev, which ./setup.sh installs), unless set.
set(TSurfaces_TOOL_VTK_COMPONENTS CommonCore CommonDataModel FiltersCore FiltersSources IOXML IOGeometry IOPLY IOImage
  RenderingCore RenderingOpenGL2 InteractionStyle)
if(NOT DEFINED TSurfaces_USE_VTK)
  find_package(VTK 9 QUIET COMPONENTS ${TSurfaces_TOOL_VTK_COMPONENTS})
  set(_ts_vtk_default OFF)
  if(VTK_FOUND)
    set(_ts_vtk_default ON)
  endif()
endif()
option(TSurfaces_USE_VTK "Use VTK in the tool (never in the library target)" ${_ts_vtk_default})

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(ITK 5.2 REQUIRED COMPONENTS ${TSurfaces_ITK_COMPONENTS} ${TSurfaces_ITK_PROGRAM_COMPONENTS})
include(${ITK_USE_FILE})
message(STATUS "TSurfaces: using ITK ${ITK_VERSION} from ${ITK_DIR}")
# The library links only its own modules (and what they need): TSurfaces_ITK_LIBRARY_LIBRARIES. The programs
# link ITK_LIBRARIES, every module above.
itk_module_config(TSurfaces_ITK_LIBRARY ${TSurfaces_ITK_COMPONENTS})

find_package(Threads REQUIRED)
# Eigen 3.4 does the superquadric cells' linear algebra (include/itkSuperquadric*); header-only, and public,
# since those headers use it. Debian: libeigen3-dev. ITK's own copy of Eigen is internal and is not used.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Debian 12's ITK 5.2 headers know only GCC: with clang, cmake/ItkCompilerDetectionForClang.h takes the place of
# the header that refuses it.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_INCLUDES ${ITK_INCLUDE_DIRS})
  check_cxx_source_compiles("#include \"itkConfigure.h\"\nint main() { return 0; }" TSurfaces_ITK_KNOWS_THIS_COMPILER)
  unset(CMAKE_REQUIRED_INCLUDES)
  if(NOT TSurfaces_ITK_KNOWS_THIS_COMPILER)
    add_compile_options("$<$<COMPILE_LANGUAGE:CXX>:-include${CMAKE_CURRENT_SOURCE_DIR}/cmake/ItkCompilerDetectionForClang.h>")
    message(STATUS "TSurfaces: ITK's compiler detection is GCC's; cmake/ItkCompilerDetectionForClang.h stands in")
  endif()
endif()

# TSurfaces_USE_SANITIZERS: everything this project compiles (the library, the tool, the tests, the examples)
# is built with AddressSanitizer (and its leak checker) and UndefinedBehaviorSanitizer, which report on stderr
# and end the process at the first error (run with ASAN_OPTIONS / UBSAN_OPTIONS as `./setup.sh sanitize` sets
# them). ITK's own libraries are not instrumented; its templates, compiled in our translation units, are.
option(TSurfaces_USE_SANITIZERS "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(TSurfaces_USE_SANITIZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    message(FATAL_ERROR "TSurfaces_USE_SANITIZERS needs GCC or Clang")
  endif()
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  message(STATUS "TSurfaces: building with AddressSanitizer and UndefinedBehaviorSanitizer")
endif()

# The library: the headers of include/ and the compiled sources of src/ (src/CMakeLists.txt). Added before
# the instruction-set options below, which are the programs' only.
add_subdirectory(src)

#--------------------------------------------------------------------------
# Install and export (find_package(TSurfaces) -> TSurfaces::TSurfaces).
#--------------------------------------------------------------------------
set(TSurfaces_INSTALL_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/TSurfaces-${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}"
  CACHE STRING "Where the TSurfaces CMake package files are installed (relative to the prefix)")
mark_as_advanced(TSurfaces_INSTALL_CMAKE_DIR)

# Installed at install time from whatever is in include/, so new headers need no re-configure.
install(DIRECTORY include/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/TSurfaces
  COMPONENT Development
  FILES_MATCHING PATTERN "*.h" PATTERN "*.hxx"
  )
install(FILES ${TSurfaces_BINARY_DIR}/include/TSurfacesExport.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/TSurfaces
  COMPONENT Development
  )
install(TARGETS TSurfaces EXPORT TSurfacesTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT Development
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT RuntimeLibraries
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT RuntimeLibraries
  )
install(EXPORT TSurfacesTargets
  NAMESPACE TSurfaces::
  FILE TSurfacesTargets.cmake
  DESTINATION ${TSurfaces_INSTALL_CMAKE_DIR}
  COMPONENT Development
  )

# Values substituted into TSurfacesConfig.cmake.
set(TSurfaces_CONFIG_ITK_VERSION "${ITK_VERSION_MAJOR}.${ITK_VERSION_MINOR}")
get_target_property(TSurfaces_CONFIG_LIBRARY_TYPE TSurfaces TYPE)

configure_package_config_file(
  ${CMAKE_CURRENT_SOURCE_DIR}/cmake/TSurfacesConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/install/TSurfacesConfig.cmake
  INSTALL_DESTINATION ${TSurfaces_INSTALL_CMAKE_DIR}
  )
write_basic_package_version_file(
  ${CMAKE_CURRENT_BINARY_DIR}/TSurfacesConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMinorVersion
  )
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/install/TSurfacesConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/TSurfacesConfigVersion.cmake
  DESTINATION ${TSurfaces_INSTALL_CMAKE_DIR}
  COMPONENT Development
  )

# Build-tree package: a downstream project can use -DTSurfaces_DIR=<this build dir>.
export(EXPORT TSurfacesTargets
  NAMESPACE TSurfaces::
  FILE ${CMAKE_CURRENT_BINARY_DIR}/TSurfacesTargets.cmake
  )
configure_package_config_file(
  ${CMAKE_CURRENT_SOURCE_DIR}/cmake/TSurfacesConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/TSurfacesConfig.cmake
  INSTALL_DESTINATION ${CMAKE_CURRENT_BINARY_DIR}
  INSTALL_PREFIX ${CMAKE_CURRENT_BINARY_DIR}
  )

#--------------------------------------------------------------------------
# The instruction set of this project's own programs (the tool, the tests, the examples and the benchmarks,
# the peers' level sets among them): x86-64-v3 (AVX2, 2013 on) when the building machine runs it, so that the
# image passes and the node loops use 256-bit vectors. Multiply-adds stay unfused, so the results are the
# baseline build's to the bit. The compiled library (src/, added above, so add_compile_options below does not
# reach it) is built for the compiler's default instruction set, so that the installed library runs on any
# machine of its architecture: its code is the worker team's threading and the system probe, integer work
# whose results no instruction set changes. The templates of include/ are compiled in their users'
# translation units with their users' flags; the library target passes no flag to its users.
#--------------------------------------------------------------------------
option(TSurfaces_USE_HOST_INSTRUCTION_SET
  "Compile the programs for x86-64-v3 when the building machine supports it" ON)
if(TSurfaces_USE_HOST_INSTRUCTION_SET AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND
   CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS "-march=x86-64-v3")
  check_cxx_source_runs([=[
    int main() { __builtin_cpu_init(); return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
                                              __builtin_cpu_supports("bmi2") ? 0 : 1; }]=]
    TSurfaces_HOST_RUNS_X86_64_V3)
  unset(CMAKE_REQUIRED_FLAGS)
  if(TSurfaces_HOST_RUNS_X86_64_V3)
    add_compile_options(-march=x86-64-v3 -ffp-contract=off)
    message(STATUS "TSurfaces: programs compiled for x86-64-v3")
  endif()
endif()

#--------------------------------------------------------------------------
# Tests, examples, benchmarks.
#--------------------------------------------------------------------------
enable_testing()

# The headers the tests and the benchmarks share (test/support/): an INTERFACE target, never installed.
if(TSurfaces_BUILD_TESTING OR TSurfaces_BUILD_BENCHMARKS OR TSurfaces_BUILD_EXAMPLES)
  add_subdirectory(test/support)
endif()

# The DICOM module that the tool, the tests and the fuzz targets load for DICOM files (tools/dicom).
if(TSurfaces_BUILD_TOOLS OR TSurfaces_BUILD_TESTING)
  add_subdirectory(tools/dicom)
endif()

# The command-line tool comes first: tests run it.
if(TSurfaces_BUILD_TOOLS)
  add_subdirectory(tools/tsurfaces)
  add_subdirectory(tools/batch) # tsurfaces-batch: cohorts on Dask (a Python program beside the tool)
endif()

if(TSurfaces_BUILD_TESTING)
  add_subdirectory(test)
endif()

if(TSurfaces_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

# The libFuzzer targets of test/fuzz (the tool's file readers and command-line parsers), with a short run of each
# as a test. libFuzzer is clang's: configure with CMAKE_CXX_COMPILER=clang++ (`./setup.sh sanitize` does).
option(TSurfaces_BUILD_FUZZERS "Build the libFuzzer targets of test/fuzz (needs clang)" OFF)
if(TSurfaces_BUILD_FUZZERS)
  add_subdirectory(test/fuzz)
endif()

if(TSurfaces_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    message(STATUS "TSurfaces: building benchmarks with Google Benchmark ${benchmark_VERSION}")
    add_subdirectory(benchmarks)
  else()
    message(STATUS "TSurfaces: Google Benchmark not found; benchmarks are not built")
  endif()
endif()
