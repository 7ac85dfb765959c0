#==========================================================================
# TSurfacesTestSupport: the headers the tests and the benchmarks share, in
# this directory (its include directory, so a header placed here needs no
# further set-up):
#   itkPhantomShape.h/.hxx, itkPhantomShapeCatalogue.h,
#   itkPhantomImageSource.h/.hxx          the benchmark and test designs
#   itkTopologyAdaptiveModelTestUtilities.h  GoogleTest helpers (needs gtest)
# An INTERFACE target, neither installed, exported nor wrapped: users of the
# library never see these.
#==========================================================================
add_library(TSurfacesTestSupport INTERFACE)
target_include_directories(TSurfacesTestSupport INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

if(COMMAND itk_module_test)
  # ITK remote module: the library and the tests' ITK modules (TEST_DEPENDS of itk-module.cmake).
  target_link_libraries(TSurfacesTestSupport INTERFACE ${TSurfaces-Test_LIBRARIES})
else()
  # The library and the ITK module the phantoms add to it: ITKSmoothing (itkDiscreteGaussianImageFilter).
  itk_module_config(TSurfacesTestSupport_ITK ITKSmoothing)
  target_link_libraries(TSurfacesTestSupport INTERFACE TSurfaces::TSurfaces ${TSurfacesTestSupport_ITK_LIBRARIES})
endif()
