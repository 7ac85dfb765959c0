# ITK module description of TSurfaces (read by ITK's module system and by
# itk_module_impl()/itk_module_test() when built as a remote module).

set(DOCUMENTATION "Topology-adaptive deformable models (T-snakes in 2D, T-surfaces in 3D) \
on an affine cell decomposition of the image, as ITK filters.")

itk_module(TSurfaces
  DEPENDS
    ITKCommon
    ITKMesh
    ITKIOMeshBase
    ITKImageGradient
    ITKSmoothing
    ITKImageStatistics
    ITKImageFunction
    ITKThresholding
  TEST_DEPENDS
    ITKTestKernel
    ITKGoogleTest
    ITKIOImageBase
    ITKIOMeshVTK
    ITKLevelSets
  EXCLUDE_FROM_DEFAULT
  DESCRIPTION
    "${DOCUMENTATION}"
  )
