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

# ITK modules TSurfaces and its tests, examples and tools use. Kept in one list so
# the exported package (cmake/TSurfacesConfig.cmake.in) asks for exactly the same.
# Naming the components matters with Debian's ITK 5.2: without COMPONENTS every
# module is pulled in and linking fails for want of FFTW.
set(TSurfaces_ITK_COMPONENTS
  ITKCommon
  ITKMesh
  ITKQuadEdgeMesh
  ITKIOImageBase
  ITKIOMeshBase
  ITKIOMeshVTK
  ITKIOMeshOBJ
  ITKIOMeshOFF
  ITKIOMeshGifti
  ITKIONIFTI
  ITKIOPNG
  ITKIONRRD
  ITKIOMeta
  ITKIOGDCM
  ITKIOJPEG
  ITKIOTIFF
  ITKIOBMP
  ITKImageGradient
  ITKSmoothing
  ITKImageStatistics
  ITKImageIntensity
  ITKThresholding
  ITKImageFilterBase
  ITKImageFunction
  ITKLevelSets
  ITKTestKernel
  ITKImageCompare
  ITKStatistics
  ITKImageGrid
  ITKDistanceMap
  ITKMathematicalMorphology
  ITKBinaryMathematicalMorphology
  ITKLabelMap
  ITKConnectedComponents
  ITKRegionGrowing
  ITKDeformableMesh
  )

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
  itk_module_impl()
  return()
endif()

#--------------------------------------------------------------------------
# Mode 1b (opt-in, not the default): external module against an ITK *build*
# tree that ships ITKModuleExternal.cmake. Debian's installed ITK does not
# ship it (and ITK refuses install trees there), hence OFF.
#--------------------------------------------------------------------------
option(TSurfaces_BUILD_AS_ITK_EXTERNAL_MODULE
  "Build through ITK's ITKModuleExternal.cmake (needs an ITK build tree)" OFF)
mark_as_advanced(TSurfaces_BUILD_AS_ITK_EXTERNAL_MODULE)
if(TSurfaces_BUILD_AS_ITK_EXTERNAL_MODULE)
  find_package(ITK REQUIRED)
  list(APPEND CMAKE_MODULE_PATH ${ITK_CMAKE_DIR})
  # Calls itk_module_impl() and adds test/ (and wrapping/ when wrapping is on).
  include(ITKModuleExternal)
  return()
endif()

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
option(TSurfaces_USE_VTK "Use VTK in examples and tools (never in the library target)" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(ITK 5.2 REQUIRED COMPONENTS ${TSurfaces_ITK_COMPONENTS})
include(${ITK_USE_FILE})
message(STATUS "TSurfaces: using ITK ${ITK_VERSION} from ${ITK_DIR}")

# Eigen is optional; ITK's own copy is internal, so use the system one.
find_package(Eigen3 3.3 NO_MODULE)
if(TARGET Eigen3::Eigen)
  set(TSurfaces_HAS_EIGEN 1)
  message(STATUS "TSurfaces: using Eigen ${Eigen3_VERSION}")
else()
  set(TSurfaces_HAS_EIGEN 0)
  message(STATUS "TSurfaces: Eigen3 not found; building without it")
endif()

# Header-only library target.
add_library(TSurfaces INTERFACE)
add_library(TSurfaces::TSurfaces ALIAS TSurfaces)
target_include_directories(TSurfaces INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/TSurfaces>
  )
target_link_libraries(TSurfaces INTERFACE ${ITK_LIBRARIES})
target_compile_features(TSurfaces INTERFACE cxx_std_17)
if(TSurfaces_HAS_EIGEN)
  target_link_libraries(TSurfaces INTERFACE Eigen3::Eigen)
  target_compile_definitions(TSurfaces INTERFACE TSurfaces_HAS_EIGEN=1)
endif()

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
install(TARGETS TSurfaces EXPORT TSurfacesTargets)
install(EXPORT TSurfacesTargets
  NAMESPACE TSurfaces::
  FILE TSurfacesTargets.cmake
  DESTINATION ${TSurfaces_INSTALL_CMAKE_DIR}
  COMPONENT Development
  )

# Values substituted into TSurfacesConfig.cmake.
set(TSurfaces_CONFIG_ITK_VERSION "${ITK_VERSION_MAJOR}.${ITK_VERSION_MINOR}")

configure_package_config_file(
  ${CMAKE_CURRENT_SOURCE_DIR}/cmake/TSurfacesConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/install/TSurfacesConfig.cmake
  INSTALL_DESTINATION ${TSurfaces_INSTALL_CMAKE_DIR}
  )
write_basic_package_version_file(
  ${CMAKE_CURRENT_BINARY_DIR}/TSurfacesConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMinorVersion
  ARCH_INDEPENDENT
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
# baseline build's to the bit. The header-only library target carries no such flag to its users.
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

# The command-line tool comes first: tests run it.
if(TSurfaces_BUILD_TOOLS)
  add_subdirectory(tools/tsurfaces)
endif()

if(TSurfaces_BUILD_TESTING)
  add_subdirectory(test)
endif()

if(TSurfaces_BUILD_EXAMPLES)
  add_subdirectory(examples)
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
