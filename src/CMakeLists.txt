#==========================================================================
# The compiled part of the TSurfaces library: what must exist once in a
# process (the worker team) or is no template (the system probe, the
# enumerations' operator<<).
#
# Both modes build the same sources with the same export header,
# TSurfacesExport.h, whose macro TSurfaces_EXPORT marks the classes the
# library's users call (ITK's name for it, from an ENABLE_SHARED module):
#   - ITK remote module: ITK's module system adds this directory (itk_module_impl)
#     and itk_module_add_library builds the library the way ITK builds its own;
#     itk_module_impl generates TSurfacesExport.h (itk-module.cmake has
#     ENABLE_SHARED).
#   - Standalone project (Mode 2 of the top-level CMakeLists.txt): a plain
#     library, STATIC or SHARED after BUILD_SHARED_LIBS, with the export header
#     generated here by CMake's GenerateExportHeader.
#==========================================================================
set(TSurfaces_SRCS
  itkTSurfacesEnums.cxx
  itkTSurfacesSystemInformation.cxx
  itkTSurfacesWorkerTeam.cxx
  )

if(COMMAND itk_module_add_library)
  itk_module_add_library(TSurfaces ${TSurfaces_SRCS})
  # The superquadric cells' headers use Eigen 3.4 (libeigen3-dev), not ITK's internal copy.
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
  target_link_libraries(TSurfaces PUBLIC Eigen3::Eigen)
  return()
endif()

add_library(TSurfaces ${TSurfaces_SRCS})
add_library(TSurfaces::TSurfaces ALIAS TSurfaces)
target_compile_features(TSurfaces PUBLIC cxx_std_17)
target_include_directories(TSurfaces PUBLIC
  $<BUILD_INTERFACE:${TSurfaces_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${TSurfaces_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/TSurfaces>
  )
# The library's ITK modules only (TSurfaces_ITK_COMPONENTS, with what they need), the threads of the worker
# team and Eigen (the superquadric cells); all public, since the headers use them.
target_link_libraries(TSurfaces PUBLIC ${TSurfaces_ITK_LIBRARY_LIBRARIES} Threads::Threads Eigen3::Eigen)

# Position-independent either way: a static TSurfaces may end up inside a user's shared library.
set_target_properties(TSurfaces PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  )

# The export header, as ITK generates it for an ENABLE_SHARED module, except the static switch: ITK keys it on
# ITK_STATIC (all of ITK static), which would be wrong here for a static TSurfaces on a shared ITK.
include(GenerateExportHeader)
generate_export_header(TSurfaces
  EXPORT_FILE_NAME ${TSurfaces_BINARY_DIR}/include/TSurfacesExport.h
  EXPORT_MACRO_NAME TSurfaces_EXPORT
  NO_EXPORT_MACRO_NAME TSurfaces_HIDDEN
  STATIC_DEFINE TSurfaces_STATIC
  )
get_target_property(_ts_library_type TSurfaces TYPE)
if(_ts_library_type STREQUAL "STATIC_LIBRARY")
  target_compile_definitions(TSurfaces PUBLIC TSurfaces_STATIC)
else()
  # As ITK does for its shared modules: only what TSurfaces_EXPORT marks is visible.
  set_target_properties(TSurfaces PROPERTIES
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    )
endif()
