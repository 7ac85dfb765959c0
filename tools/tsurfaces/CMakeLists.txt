#==========================================================================
# The `tsurfaces` command-line tool (docs/command-line.md): build/tools/tsurfaces/tsurfaces
#==========================================================================
add_executable(tsurfaces tsurfaces.cxx)
target_link_libraries(tsurfaces PRIVATE TSurfaces::TSurfaces ${ITK_LIBRARIES})
target_include_directories(tsurfaces PRIVATE ${PROJECT_SOURCE_DIR}/tools/common)
target_compile_definitions(tsurfaces PRIVATE TSURFACES_VERSION="${PROJECT_VERSION}")
# zlib and libjpeg for the checks of TSurfacesInputValidation.h (a PNG's CRCs and compressed data, a JPEG's
# decoding): the same system libraries ITK's PNG and JPEG readers use.
find_package(ZLIB REQUIRED)
find_package(JPEG REQUIRED)
target_link_libraries(tsurfaces PRIVATE ZLIB::ZLIB JPEG::JPEG)
if(TSurfaces_USE_VTK)
  find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOGeometry)
  target_link_libraries(tsurfaces PRIVATE ${VTK_LIBRARIES})
  target_compile_definitions(tsurfaces PRIVATE TSurfaces_HAS_VTK=1)
  vtk_module_autoinit(TARGETS tsurfaces MODULES ${VTK_LIBRARIES})
endif()
install(TARGETS tsurfaces RUNTIME DESTINATION bin)
