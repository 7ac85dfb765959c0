# ITK's remote-module CI for TSurfaces: ITKRemoteModuleBuildTestPackageAction's reusable workflows, as ITK's
# remote modules use them (ITKModuleTemplate).
#
#   cxx-build-workflow      builds ITK (itk-cmake-options: the modules the library and its C++ tests need), then
#                           this module as an external module with BUILD_TESTING on (ITK's dashboard script), and
#                           runs its C++ tests, on Linux, Windows and macOS.
#   python-build-workflow   builds the itk-tsurfaces wheels (pyproject.toml) against ITK's Python builds of the
#                           same ITK release, for the Python versions and platforms of the action's defaults.
#
# The repository's own CI is .ci/run (setup.sh test) against Debian's ITK; this file is for a GitHub home in
# ITK's conventions. It has not been run from this repository (see docs/python.md for what was verified here).
name: Build, test, package

on: [push, pull_request]

jobs:
  cxx-build-workflow:
    uses: InsightSoftwareConsortium/ITKRemoteModuleBuildTestPackageAction/.github/workflows/build-test-cxx.yml@v5.4.4
    with:
      # itk-module.cmake: DEPENDS ITKCommon, ITKMesh; TEST_DEPENDS ITKTestKernel, ITKGoogleTest, ITKIOImageBase,
      # ITKSmoothing, ITKConnectedComponents, ITKMathematicalMorphology, ITKBinaryMathematicalMorphology. Eigen 3.4:
      # ITK's internal copy (CMakeLists.txt, tsurfaces_prepare_itk_module).
      itk-cmake-options: >-
        -DITK_BUILD_DEFAULT_MODULES:BOOL=OFF
        -DITKGroup_Core:BOOL=ON
        -DModule_ITKGoogleTest:BOOL=ON
        -DModule_ITKIOImageBase:BOOL=ON
        -DModule_ITKSmoothing:BOOL=ON
        -DModule_ITKConnectedComponents:BOOL=ON
        -DModule_ITKMathematicalMorphology:BOOL=ON
        -DModule_ITKBinaryMathematicalMorphology:BOOL=ON
        -DCMAKE_CXX_STANDARD:STRING=17

  python-build-workflow:
    uses: InsightSoftwareConsortium/ITKRemoteModuleBuildTestPackageAction/.github/workflows/build-test-package-python.yml@v5.4.4
    with:
      test-notebooks: false
    secrets:
      pypi_password: ${{ secrets.pypi_password }}
