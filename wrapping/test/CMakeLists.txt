# The Python tests of the wrapping. ITK adds this directory itself (itk_end_wrap_module) when the module is
# built with ITK_WRAP_PYTHON and BUILD_TESTING on: inside an ITK build (Modules/Remote/TSurfaces), as an
# external module against a wrapped ITK build tree, or for a wheel. itk_python_add_test runs the script with
# the wrapped ITK's Python path, through ITK's test driver.
#
# itkTSurfacesPipelineTest.py needs no data: it builds its phantoms with numpy (ITKBridgeNumPy, which ITK's
# Python wrapping turns on by default) and checks the filters' mesh and label image in 2D and 3D.
itk_python_add_test(NAME itkTSurfacesPipelinePythonTest
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/itkTSurfacesPipelineTest.py
  )
