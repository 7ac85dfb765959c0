# ITK module description of TSurfaces (read by ITK's module system and by
# itk_module_impl()/itk_module_test() when built as a remote module).
#
# The lists are what the #includes use (see TSurfaces_ITK_COMPONENTS and
# TSurfaces_ITK_PROGRAM_COMPONENTS in CMakeLists.txt for which header needs which):
#   DEPENDS       the library's headers (include/) and sources (src/)
#   TEST_DEPENDS  what test/ and test/support/ add: GoogleTest and ITK's test
#                 driver, the phantoms' smoothing, the filters the tests check
#                 masks with, the smoke test's image writer
# ENABLE_SHARED: src/ builds a library (itk_module_add_library), shared when ITK
# is, with the export header TSurfacesExport.h (macro TSurfaces_EXPORT).

set(DOCUMENTATION "Topology-adaptive deformable models (T-snakes in 2D, T-surfaces in 3D) \
on an affine cell decomposition of the image, as ITK filters.")

itk_module(TSurfaces
  ENABLE_SHARED
  DEPENDS
    ITKCommon
    ITKMesh
  TEST_DEPENDS
    ITKTestKernel
    ITKGoogleTest
    ITKIOImageBase
    ITKSmoothing
    ITKConnectedComponents
    ITKMathematicalMorphology
    ITKBinaryMathematicalMorphology
  EXCLUDE_FROM_DEFAULT
  DESCRIPTION
    "${DOCUMENTATION}"
  )
