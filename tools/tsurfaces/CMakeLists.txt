#==========================================================================
# The `tsurfaces` command-line tool (docs/command-line.md): build/tools/tsurfaces/tsurfaces
#==========================================================================
# Without GDCM: a run that reads or writes DICOM loads it from the DICOM module (tools/dicom), every other run starts
# and ends 30 ms sooner. ITK's generated factory registration would name GDCM's IO, so the tool registers its file
# formats itself (TSurfacesFileFormats.h).
get_directory_property(_ts_definitions COMPILE_DEFINITIONS)
list(REMOVE_ITEM _ts_definitions ITK_IO_FACTORY_REGISTER_MANAGER)
set_directory_properties(PROPERTIES COMPILE_DEFINITIONS "${_ts_definitions}")
set(_ts_tool_itk_libraries ${ITK_LIBRARIES})
list(REMOVE_ITEM _ts_tool_itk_libraries ITKIOGDCM)
add_executable(tsurfaces tsurfaces.cxx)
target_link_libraries(tsurfaces PRIVATE TSurfaces::TSurfaces ${_ts_tool_itk_libraries} TSurfacesDicomModuleAccess)
add_dependencies(tsurfaces tsurfaces-dicom)
target_include_directories(tsurfaces PRIVATE ${PROJECT_SOURCE_DIR}/tools/common)
target_compile_definitions(tsurfaces PRIVATE TSURFACES_VERSION="${PROJECT_VERSION}")
# zlib and libjpeg for the checks of TSurfacesInputValidation.h (a PNG's CRCs and compressed data, a JPEG's
# decoding): the same system libraries ITK's PNG and JPEG readers use.
find_package(ZLIB REQUIRED)
find_package(JPEG REQUIRED)
target_link_libraries(tsurfaces PRIVATE ZLIB::ZLIB JPEG::JPEG)
# VTK: the tool's VTK module (vtk/TSurfacesVtkModule.cxx), a shared module beside the tool that the tool loads only
# when a run writes .vtp, .stl or .ply or renders (--render), so that other runs start without VTK's libraries.
# Without VTK the tool writes its own .vtp (ASCII) and .stl and refuses .ply and --render.
if(TSurfaces_USE_VTK)
  find_package(VTK REQUIRED COMPONENTS ${TSurfaces_TOOL_VTK_COMPONENTS})
  add_library(tsurfaces-vtk MODULE vtk/TSurfacesVtkModule.cxx)
  target_include_directories(tsurfaces-vtk PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(tsurfaces-vtk PRIVATE ${VTK_LIBRARIES})
  set_target_properties(tsurfaces-vtk PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # The OpenGL render window and the interaction style register themselves through VTK's module initialisation.
  vtk_module_autoinit(TARGETS tsurfaces-vtk MODULES ${VTK_LIBRARIES})
  set(TSurfaces_VTK_MODULE_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/tsurfaces")
  target_compile_definitions(tsurfaces PRIVATE TSurfaces_HAS_VTK=1
    TSURFACES_VTK_MODULE_FILE="$<TARGET_FILE_NAME:tsurfaces-vtk>"
    TSURFACES_VTK_MODULE_INSTALL_DIR="${TSurfaces_VTK_MODULE_INSTALL_DIR}")
  target_link_libraries(tsurfaces PRIVATE ${CMAKE_DL_LIBS})
  add_dependencies(tsurfaces tsurfaces-vtk)
  install(TARGETS tsurfaces-vtk LIBRARY DESTINATION ${TSurfaces_VTK_MODULE_INSTALL_DIR})
  message(STATUS "TSurfaces: the tool's VTK module uses VTK ${VTK_VERSION} (mesh writers, --render)")
endif()
install(TARGETS tsurfaces RUNTIME DESTINATION bin)
