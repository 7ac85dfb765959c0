#==========================================================================
# The DICOM module (tools/common/TSurfacesDicomModuleInterface.h): GDCM's image IO and series helper in a shared
# module beside the tool, which the tool, the tests and the fuzz targets load only when a run reads or writes DICOM.
# GDCM linked into a program costs it about 30 ms at start and exit (its data dictionaries).
#==========================================================================
# ITK's generated factory registration is not wanted here: the module registers GDCM's IO alone, when asked.
get_directory_property(_ts_definitions COMPILE_DEFINITIONS)
list(REMOVE_ITEM _ts_definitions ITK_IO_FACTORY_REGISTER_MANAGER)
set_directory_properties(PROPERTIES COMPILE_DEFINITIONS "${_ts_definitions}")

add_library(tsurfaces-dicom MODULE TSurfacesDicomModule.cxx)
target_include_directories(tsurfaces-dicom PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_link_libraries(tsurfaces-dicom PRIVATE ITKIOGDCM ITKIOImageBase ITKCommon)
# Beside the tool in the build tree, where the tool looks first.
set_target_properties(tsurfaces-dicom PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools/tsurfaces)
set(TSurfaces_DICOM_MODULE_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/tsurfaces")
install(TARGETS tsurfaces-dicom LIBRARY DESTINATION ${TSurfaces_DICOM_MODULE_INSTALL_DIR})

# What a program that reads images as the tool does (tools/common/TSurfacesIsolatedReading.h) links to find the
# module: its file name, the install's folder and its place in this build tree. Such a program also adds
# add_dependencies(<program> tsurfaces-dicom), so that the module is built with it.
add_library(TSurfacesDicomModuleAccess INTERFACE)
target_compile_definitions(TSurfacesDicomModuleAccess INTERFACE
  TSURFACES_DICOM_MODULE_FILE="$<TARGET_FILE_NAME:tsurfaces-dicom>"
  TSURFACES_DICOM_MODULE_INSTALL_DIR="${TSurfaces_DICOM_MODULE_INSTALL_DIR}"
  TSURFACES_DICOM_MODULE_BUILD_PATH="$<TARGET_FILE:tsurfaces-dicom>")
target_link_libraries(TSurfacesDicomModuleAccess INTERFACE ${CMAKE_DL_LIBS})
