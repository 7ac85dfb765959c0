# Tests of the `tsurfaces` command-line tool: the contract of docs/command-line.md (exit codes, one clear
# error line, no partial output) on good and bad input.
set(_cli_dir "${TSurfaces_TEST_OUTPUT_DIR}/cli")
file(MAKE_DIRECTORY "${_cli_dir}")
set(_cli_in "${CMAKE_CURRENT_SOURCE_DIR}/Input")
set(_cli_outputs "${_cli_dir}/out.vtk|${_cli_dir}/out.nii.gz|${_cli_dir}/out.json|${_cli_dir}/out.png")
set(_cli_write -o ${_cli_dir}/out.vtk --label ${_cli_dir}/out.nii.gz --report ${_cli_dir}/out.json
  --overlay ${_cli_dir}/out.png --quiet)

# tsurfaces_add_cli_test(NAME n EXIT code [ERROR regex] [OUTPUT regex] [ABSENT files] [PRESENT files] ARGS args...)
function(tsurfaces_add_cli_test)
  cmake_parse_arguments(_t "" "NAME;EXIT;ERROR;OUTPUT;ABSENT;PRESENT" "ARGS" ${ARGN})
  string(REPLACE ";" "|" _command "$<TARGET_FILE:tsurfaces>;${_t_ARGS}")
  set(_defines -DCOMMAND=${_command} -DEXPECTED_EXIT=${_t_EXIT} -DOUTPUT_DIR=${_cli_dir})
  if(DEFINED _t_ERROR)
    list(APPEND _defines "-DEXPECTED_ERROR=${_t_ERROR}")
  endif()
  if(DEFINED _t_OUTPUT)
    list(APPEND _defines "-DEXPECTED_OUTPUT=${_t_OUTPUT}")
  endif()
  if(DEFINED _t_ABSENT)
    list(APPEND _defines "-DMUST_NOT_EXIST=${_t_ABSENT}")
  endif()
  if(DEFINED _t_PRESENT)
    list(APPEND _defines "-DMUST_EXIST=${_t_PRESENT}")
  endif()
  add_test(NAME ${_t_NAME} COMMAND ${CMAKE_COMMAND} ${_defines} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/RunCommand.cmake)
  set_tests_properties(${_t_NAME} PROPERTIES LABELS cli RUN_SERIAL TRUE)
endfunction()

tsurfaces_add_cli_test(NAME tsurfaces.SegmentsAndWritesEveryOutput EXIT 0 PRESENT ${_cli_outputs}
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 24,24 --mean 200 --stddev 10)
tsurfaces_add_cli_test(NAME tsurfaces.NoArgumentsIsAUsageError EXIT 2 ERROR "no command given" ARGS)
tsurfaces_add_cli_test(NAME tsurfaces.VersionNamesTheToolAndITK EXIT 0 OUTPUT "^tsurfaces [0-9]+[.][0-9]+[.][0-9]+ [(]ITK [0-9]+[.]"
  ARGS --version)
tsurfaces_add_cli_test(NAME tsurfaces.HelpAfterTheCommandPrintsTheUsage EXIT 0 OUTPUT "^usage: tsurfaces segment INPUT"
  ARGS segment ${_cli_in}/Disk2D.mha --help)
tsurfaces_add_cli_test(NAME tsurfaces.HelpPrintsTheUsage EXIT 0 ARGS --help)
tsurfaces_add_cli_test(NAME tsurfaces.UnknownOptionIsAUsageError EXIT 2 ERROR "unknown option '--bogus'"
  ARGS segment ${_cli_in}/Disk2D.mha -o ${_cli_dir}/out.vtk --seed 24,24 --threshold 100 --bogus)
tsurfaces_add_cli_test(NAME tsurfaces.AbsurdParameterIsAUsageError EXIT 2 ERROR "--edge-weight must lie in"
  ARGS segment ${_cli_in}/Disk2D.mha -o ${_cli_dir}/out.vtk --seed 24,24 --threshold 100 --edge-weight 1e9)
tsurfaces_add_cli_test(NAME tsurfaces.ZeroStepsIsAUsageError EXIT 2 ERROR "--steps expects a whole number"
  ARGS segment ${_cli_in}/Disk2D.mha -o ${_cli_dir}/out.vtk --seed 24,24 --threshold 100 --steps 0)
tsurfaces_add_cli_test(NAME tsurfaces.TooManyLevelsIsAUsageError EXIT 2 ERROR "--levels expects a whole number in .1, 8., got .9."
  ARGS segment ${_cli_in}/Disk2D.mha -o ${_cli_dir}/out.vtk --seed 24,24 --threshold 100 --levels 9)
tsurfaces_add_cli_test(NAME tsurfaces.NotANumberIsAUsageError EXIT 2 ERROR "--mean expects a number"
  ARGS segment ${_cli_in}/Disk2D.mha -o ${_cli_dir}/out.vtk --seed 24,24 --mean nan --stddev 3)
tsurfaces_add_cli_test(NAME tsurfaces.TwoIntensityModelsIsAUsageError EXIT 2 ERROR "exactly one intensity model"
  ARGS segment ${_cli_in}/Disk2D.mha -o ${_cli_dir}/out.vtk --seed 24,24 --threshold 100 --mean 1 --stddev 1)
tsurfaces_add_cli_test(NAME tsurfaces.MissingFileFails EXIT 1 ERROR "cannot open .*NoSuchFile.png" ABSENT ${_cli_outputs}
  ARGS segment ${_cli_in}/NoSuchFile.png ${_cli_write} --seed 24,24 --threshold 100)
tsurfaces_add_cli_test(NAME tsurfaces.UnreadableFileFails EXIT 1 ERROR "NotAnImage.png" ABSENT ${_cli_outputs}
  ARGS segment ${_cli_in}/NotAnImage.png ${_cli_write} --seed 24,24 --threshold 100)
# A MetaImage header field name of 255 to 499 characters overflows MetaIO's name buffer and ITK 5.2 aborts (found by
# TSurfacesInputFilesFuzzer); the tool refuses the file before ITK reads it.
tsurfaces_add_cli_test(NAME tsurfaces.MetaImageWithALongFieldNameIsRefused EXIT 1
  ERROR "LongFieldName.mha is a damaged MetaImage file: its header has a field name of 300 characters"
  ABSENT ${_cli_outputs}
  ARGS segment ${_cli_in}/LongFieldName.mha ${_cli_write} --seed 2,2 --threshold 100)
# The same through a field name without a separator, which makes MetaIO swallow the next line (ElementDataFile)
# and read the pixels as header lines.
tsurfaces_add_cli_test(NAME tsurfaces.MetaImageWhosePixelsBecomeHeaderLinesIsRefused EXIT 1
  ERROR "SwallowedFieldName.mha is a damaged MetaImage file: its header has a field name of 300 characters"
  ABSENT ${_cli_outputs}
  ARGS segment ${_cli_in}/SwallowedFieldName.mha ${_cli_write} --seed 2,2 --threshold 100)
# A TIFF whose damaged image length (4 194 304 024 rows) had libtiff allocate 2.7 GB of strip tables for 6 s before
# ITK could refuse its size (found by TSurfacesInputFilesFuzzer): refused from its directory at once.
tsurfaces_add_cli_test(NAME tsurfaces.TiffWithAnAbsurdLengthIsRefusedAtOnce EXIT 1
  ERROR "HugeLengthTiff.tif has 100663296576 pixels: as floats they exceed this machine's memory"
  ABSENT ${_cli_outputs}
  ARGS segment ${_cli_in}/HugeLengthTiff.tif ${_cli_write} --seed 2,2 --threshold 100)
# A NIfTI header with a NaN in its orientation: ITK 5.2's reader takes an SVD of it and VNL aborts (found by
# TSurfacesInputFilesFuzzer).
tsurfaces_add_cli_test(NAME tsurfaces.NiftiWithANaNOrientationIsRefused EXIT 1
  ERROR "NaNOrientation.nii is a damaged NIfTI file: its header holds a NaN or infinite voxel size or orientation"
  ABSENT ${_cli_outputs}
  ARGS segment ${_cli_in}/NaNOrientation.nii ${_cli_write} --seed 2,2 --threshold 100)
# A file cut short: ITK 5.2's MetaImage and NIfTI readers hand over the pixels there are and leave the rest as the
# memory held (MetaIO says so on stderr, NIfTI says nothing); libjpeg fills the missing rows with grey.
foreach(_cut mha nii jpg)
  tsurfaces_add_cli_test(NAME tsurfaces.CutShort_${_cut}_IsRefused EXIT 1
    ERROR "CutShort.${_cut} is a damaged .*the file is cut short" ABSENT ${_cli_outputs}
    ARGS segment ${_cli_in}/CutShort.${_cut} ${_cli_write} --seed 5,5 --threshold 100)
endforeach()
tsurfaces_add_cli_test(NAME tsurfaces.FourDimensionalImageFails EXIT 1 ERROR "is 4D" ABSENT ${_cli_outputs}
  ARGS segment ${_cli_in}/FourDimensional.mha ${_cli_write} --seed 1,1,1 --threshold 100)
tsurfaces_add_cli_test(NAME tsurfaces.EmptyImageFails EXIT 1 ERROR "is empty" ABSENT ${_cli_outputs}
  ARGS segment ${_cli_in}/Constant.mha ${_cli_write} --seed 8,8 --threshold 100)
tsurfaces_add_cli_test(NAME tsurfaces.NaNPixelsFail EXIT 1 ERROR "NaN" ABSENT ${_cli_outputs}
  ARGS segment ${_cli_in}/NaNPixels.mha ${_cli_write} --seed 8,8 --threshold 100)
tsurfaces_add_cli_test(NAME tsurfaces.SeedOutsideTheImageFails EXIT 1 ERROR "lies outside the image" ABSENT ${_cli_outputs}
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 240,24 --threshold 100)
tsurfaces_add_cli_test(NAME tsurfaces.ACellFarFinerThanTheVoxelsFails EXIT 1
  ERROR "--cell-size 0.01 is finer than a tenth of the image's smallest spacing" ABSENT ${_cli_outputs}
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 24,24 --threshold 100 --cell-size 0.01)
tsurfaces_add_cli_test(NAME tsurfaces.ACellCoarserThanTheImageFailsBeforeTheRun EXIT 1
  ERROR "--cell-size 1000000000 is too coarse for the image: its grid needs 2 cells along every axis, and axis 0 spans"
  ABSENT ${_cli_outputs}
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 24,24 --threshold 100 --cell-size 1e9)
# Before the run: the seed outside the image, found when the image is read, is not what they report.
tsurfaces_add_cli_test(NAME tsurfaces.AMeshExtensionTheToolCannotWriteFailsBeforeTheRun EXIT 1
  ERROR "cannot write a contour mesh as '[.]abc'; use [.]vtk or [.]vtp"
  ABSENT "${_cli_dir}/out.abc|${_cli_dir}/out.nii.gz|${_cli_dir}/out.json"
  ARGS segment ${_cli_in}/Disk2D.mha -o ${_cli_dir}/out.abc --label ${_cli_dir}/out.nii.gz
       --report ${_cli_dir}/out.json --seed 240,24 --threshold 100)
tsurfaces_add_cli_test(NAME tsurfaces.ALabelExtensionITKCannotWriteFailsBeforeTheRun EXIT 1
  ERROR "^tsurfaces: cannot write the label image .*out[.]xyz: ITK writes no image format with its extension"
  ABSENT "${_cli_dir}/out.vtk|${_cli_dir}/out.xyz|${_cli_dir}/out.json"
  ARGS segment ${_cli_in}/Disk2D.mha -o ${_cli_dir}/out.vtk --label ${_cli_dir}/out.xyz
       --report ${_cli_dir}/out.json --seed 240,24 --threshold 100)
tsurfaces_add_cli_test(NAME tsurfaces.ASeedOutsideTheImageIsPrintedInFull EXIT 1
  ERROR "the seed [[]1234567[.]891, 24[]] lies outside the image" ABSENT ${_cli_outputs}
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 1234567.891,24 --threshold 100)
tsurfaces_add_cli_test(NAME tsurfaces.SeedWithAnEmptyCoordinateIsAUsageError EXIT 2 ERROR "--seed has an empty number in '24,,3'"
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 24,,3 --threshold 100)
tsurfaces_add_cli_test(NAME tsurfaces.SeedWithATrailingCommaIsAUsageError EXIT 2 ERROR "--seed has an empty number in '24,24,'"
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 24,24, --threshold 100)
tsurfaces_add_cli_test(NAME tsurfaces.SeedOfTheWrongDimensionIsAUsageError EXIT 2 ERROR "3 coordinates; the image is 2D"
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 24,24,3 --threshold 100)
tsurfaces_add_cli_test(NAME tsurfaces.RetreatingSeedReportsTheModelVanished EXIT 1 ERROR "vanished" ABSENT ${_cli_outputs}
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 24,24 --mean 10 --stddev 2)
tsurfaces_add_cli_test(NAME tsurfaces.UnwritableOutputFails EXIT 1 ERROR "tsurfaces: "
  ARGS segment ${_cli_in}/Disk2D.mha -o /nonexistent-folder/out.vtk --seed 24,24 --threshold 100 --quiet)
tsurfaces_add_cli_test(NAME tsurfaces.UnknownMeshFormatFails EXIT 1 ERROR "cannot write a contour mesh as '.xyz'"
  ABSENT ${_cli_dir}/out.xyz
  ARGS segment ${_cli_in}/Disk2D.mha -o ${_cli_dir}/out.xyz --seed 24,24 --threshold 100 --quiet)
tsurfaces_add_cli_test(NAME tsurfaces.SeedsFromASlicerMarkupsFileInRas EXIT 0 PRESENT ${_cli_outputs}
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seeds ${_cli_in}/DiskSeedRAS.mrk.json --mean 200 --stddev 10)
tsurfaces_add_cli_test(NAME tsurfaces.UnreadableSeedsFileFails EXIT 1 ERROR "the seeds file .*NotAnImage.png, line 1" ABSENT ${_cli_outputs}
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seeds ${_cli_in}/NotAnImage.png --mean 200 --stddev 10)

# Models and constraints (docs/constraints.md).
tsurfaces_add_cli_test(NAME tsurfaces.SeparateModelsWriteEveryOutput EXIT 0 PRESENT ${_cli_outputs}
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 20,24 --seed 28,24 --mean 200 --stddev 10 --models separate)
tsurfaces_add_cli_test(NAME tsurfaces.SeedGridSegmentsWithoutASeedPoint EXIT 0 PRESENT ${_cli_outputs}
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed-grid 6 --mean 200 --stddev 10)
tsurfaces_add_cli_test(NAME tsurfaces.ConstraintsWriteEveryOutput EXIT 0 PRESENT ${_cli_outputs}
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 24,24 --mean 200 --stddev 10 --forbid-sphere 30,24,2
  --forbid-mask ${_cli_in}/ForbiddenBar2D.mha --spring 24,10,0.5 --volcano 14,24,3)
tsurfaces_add_cli_test(NAME tsurfaces.CellSeededSpringTiedRunWritesItsCells EXIT 0
  PRESENT "${_cli_outputs}|${_cli_dir}/cells.json"
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 24,24 --mean 200 --stddev 10 --cells --max-cells 4
  --cell-springs 1 --cells-out ${_cli_dir}/cells.json)
tsurfaces_add_cli_test(NAME tsurfaces.CellSpringsWithoutCellsIsAUsageError EXIT 2 ERROR "go with --cells"
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 24,24 --threshold 100 --cell-springs 1)
tsurfaces_add_cli_test(NAME tsurfaces.CellNeckRatioBelowOneIsAUsageError EXIT 2 ERROR "--cell-neck-ratio needs 0 .off. or a ratio in .1, 100."
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 24,24 --threshold 100 --cells --cell-neck-ratio 0.5)
tsurfaces_add_cli_test(NAME tsurfaces.CellsNeckRatioBelowOneIsAUsageError EXIT 2 ERROR "--cell-neck-ratio needs 0 .off. or a ratio in .1, 100."
  ARGS cells ${_cli_in}/Disk2D.mha -o ${_cli_dir}/cells.json --seed 24,24 --threshold 100 --cell-neck-ratio -1)
tsurfaces_add_cli_test(NAME tsurfaces.AdaptedCellStatisticsWithAThresholdIsAUsageError EXIT 2
  ERROR "--cell-statistics adapt re-estimates the mean"
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 24,24 --threshold 100 --cells --cell-statistics adapt)
tsurfaces_add_cli_test(NAME tsurfaces.TwoOutputsNamingOneFileIsAUsageError EXIT 2
  ERROR "--label and --overlay name the same file"
  ARGS segment ${_cli_in}/Disk2D.mha -o ${_cli_dir}/same.vtk --label ${_cli_dir}/same.png --overlay ${_cli_dir}/./same.png
  --seed 24,24 --threshold 100)
tsurfaces_add_cli_test(NAME tsurfaces.AnOutputOverTheInputIsAUsageError EXIT 2 ERROR "would overwrite the INPUT"
  ARGS cells ${_cli_in}/Disk2D.mha -o ${_cli_dir}/cells.json --overlay ${_cli_in}/../Input/Disk2D.mha --seed 24,24
  --threshold 100)
tsurfaces_add_cli_test(NAME tsurfaces.CellsWithASeedGridIsAUsageError EXIT 2 ERROR "--cells fits a cell at each seed point"
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed-grid 6 --threshold 100 --cells)
tsurfaces_add_cli_test(NAME tsurfaces.SeedGridWithSeedPointsIsAUsageError EXIT 2 ERROR "--seed-grid places the seeds itself"
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed-grid 6 --seed 24,24 --threshold 100)
tsurfaces_add_cli_test(NAME tsurfaces.SeparateModelsWithShrinkIsAUsageError EXIT 2 ERROR "--models separate"
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --shrink --models separate --threshold 100)
tsurfaces_add_cli_test(NAME tsurfaces.UnknownModelsChoiceIsAUsageError EXIT 2 ERROR "--models expects 'one' or 'separate'"
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 24,24 --models many --threshold 100)
tsurfaces_add_cli_test(NAME tsurfaces.ConstraintOfTheWrongDimensionIsAUsageError EXIT 2 ERROR "--forbid-sphere takes 3 numbers"
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 24,24 --threshold 100 --forbid-sphere 1,2,3,4)
tsurfaces_add_cli_test(NAME tsurfaces.SpringStiffnessOutOfRangeIsAUsageError EXIT 2 ERROR "--spring needs a stiffness"
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 24,24 --threshold 100 --spring 1,2,50)
tsurfaces_add_cli_test(NAME tsurfaces.SeedInAForbiddenZoneFails EXIT 1 ERROR "lies in a forbidden zone" ABSENT ${_cli_outputs}
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 24,24 --threshold 100 --forbid-sphere 24,24,3)
tsurfaces_add_cli_test(NAME tsurfaces.MissingForbiddenMaskFails EXIT 1 ERROR "NoSuchMask.mha" ABSENT ${_cli_outputs}
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 24,24 --threshold 100 --forbid-mask ${_cli_in}/NoSuchMask.mha)
tsurfaces_add_cli_test(NAME tsurfaces.SeedGridThatKeepsNoSeedFails EXIT 1 ERROR "holds no seed" ABSENT ${_cli_outputs}
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed-grid 6 --mean 10 --stddev 1)

# Adaptive intensity statistics (docs/adaptive-statistics.md): they run, and they need the statistics model.
tsurfaces_add_cli_test(NAME tsurfaces.AdaptiveStatisticsSegment EXIT 0 PRESENT ${_cli_dir}/adaptive.vtk
  ARGS segment ${_cli_in}/Disk2D.mha -o ${_cli_dir}/adaptive.vtk --seed 24,24 --mean 200 --stddev 10
  --adaptive-statistics 6 --quiet)
tsurfaces_add_cli_test(NAME tsurfaces.AdaptiveStatisticsWithAThresholdIsAUsageError EXIT 2
  ERROR "--adaptive-statistics re-estimates mean and standard deviation"
  ARGS segment ${_cli_in}/Disk2D.mha -o ${_cli_dir}/out.vtk --seed 24,24 --threshold 100 --adaptive-statistics 6)

# tsurfaces cells (superquadric cells, docs/superquadric-cells.md): CELLS.json and the overlay, the errors.
set(_cells_outputs "${_cli_dir}/cells.json|${_cli_dir}/cells.png")
tsurfaces_add_cli_test(NAME tsurfaces.CellsWritesCellsJsonAndOverlay EXIT 0 PRESENT ${_cells_outputs}
  ARGS cells ${_cli_in}/Disk2D.mha -o ${_cli_dir}/cells.json --overlay ${_cli_dir}/cells.png --seed 22,25
  --mean 200 --stddev 10 --quiet)
add_test(NAME tsurfaces.CellsJsonHoldsTheDisk
  COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:tsurfaces> -DINPUT=${_cli_in}/Disk2D.mha
  -DOUTPUT=${_cli_dir}/cells-disk.json -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/CheckCellsJson.cmake)
set_tests_properties(tsurfaces.CellsJsonHoldsTheDisk PROPERTIES LABELS cli RUN_SERIAL TRUE)
tsurfaces_add_cli_test(NAME tsurfaces.CellsHelpPrintsItsUsage EXIT 0 OUTPUT "^usage: tsurfaces cells INPUT"
  ARGS cells ${_cli_in}/Disk2D.mha --help)
tsurfaces_add_cli_test(NAME tsurfaces.CellsWithoutSeedIsAUsageError EXIT 2 ERROR "no seed"
  ARGS cells ${_cli_in}/Disk2D.mha -o ${_cli_dir}/cells.json --threshold 100)
tsurfaces_add_cli_test(NAME tsurfaces.CellsMoreSeedsThanCellsIsAUsageError EXIT 2 ERROR "2 seeds but --max-cells 1"
  ARGS cells ${_cli_in}/Disk2D.mha -o ${_cli_dir}/cells.json --threshold 100 --seed 20,20 --seed 24,24 --max-cells 1)
tsurfaces_add_cli_test(NAME tsurfaces.CellsUnknownOptionIsAUsageError EXIT 2 ERROR "unknown option '--bogus' of 'cells'"
  ARGS cells ${_cli_in}/Disk2D.mha -o ${_cli_dir}/cells.json --threshold 100 --seed 24,24 --bogus)
tsurfaces_add_cli_test(NAME tsurfaces.CellsSeedOutsideTheImageFails EXIT 1 ERROR "lies outside the image"
  ABSENT ${_cells_outputs}
  ARGS cells ${_cli_in}/Disk2D.mha -o ${_cli_dir}/cells.json --overlay ${_cli_dir}/cells.png --threshold 100
  --seed 240,24)
tsurfaces_add_cli_test(NAME tsurfaces.CellsMissingFileFails EXIT 1 ERROR "cannot open .*NoSuchFile.png"
  ABSENT ${_cells_outputs}
  ARGS cells ${_cli_in}/NoSuchFile.png -o ${_cli_dir}/cells.json --overlay ${_cli_dir}/cells.png --threshold 100
  --seed 24,24)
tsurfaces_add_cli_test(NAME tsurfaces.CellsEmptyImageFails EXIT 1 ERROR "is empty" ABSENT ${_cells_outputs}
  ARGS cells ${_cli_in}/Constant.mha -o ${_cli_dir}/cells.json --overlay ${_cli_dir}/cells.png --threshold 100
  --seed 8,8)
tsurfaces_add_cli_test(NAME tsurfaces.CellsUnwritableOutputFails EXIT 1 ERROR "tsurfaces: "
  ARGS cells ${_cli_in}/Disk2D.mha -o /nonexistent-folder/cells.json --seed 24,24 --threshold 100 --quiet)

# Regression tests on ITK's example data: the label images against stored baselines. The tolerance allows a
# few boundary pixels to differ; label values differ by 1, so the intensity tolerance must be 0 (a different compiler or CPU may round a node differently).
find_program(TSurfaces_ITK_TEST_DRIVER itkTestDriver)
set(_data "${TSurfaces_DATA_ROOT}")
if(TSurfaces_ITK_TEST_DRIVER AND EXISTS "${_data}/BrainProtonDensitySlice.png")
  # tsurfaces_add_label_regression(NAME n BASELINE file PIXELS tolerance ARGS tool-args...)
  function(tsurfaces_add_label_regression)
    cmake_parse_arguments(_r "" "NAME;BASELINE;PIXELS" "ARGS" ${ARGN})
    set(_output "${_cli_dir}/${_r_BASELINE}")
    add_test(NAME ${_r_NAME}
      COMMAND ${TSurfaces_ITK_TEST_DRIVER}
        --compare "${_output}" "${CMAKE_CURRENT_SOURCE_DIR}/Baseline/${_r_BASELINE}"
        --compareIntensityTolerance 0 --compareNumberOfPixelsTolerance ${_r_PIXELS}
        $<TARGET_FILE:tsurfaces> segment ${_r_ARGS} -o "${_cli_dir}/${_r_NAME}.vtk" --label "${_output}" --quiet)
    set_tests_properties(${_r_NAME} PROPERTIES LABELS regression)
  endfunction()
  tsurfaces_add_label_regression(NAME tsurfaces.BrainProtonDensityWhiteMatter
    BASELINE BrainProtonDensityWhiteMatter.png PIXELS 60
    ARGS ${_data}/BrainProtonDensitySlice.png --seed 60,116 --mean 165 --stddev 5 --k 3)
  tsurfaces_add_label_regression(NAME tsurfaces.BrainProtonDensityVentricle
    BASELINE BrainProtonDensityVentricle.png PIXELS 20
    ARGS ${_data}/BrainProtonDensitySlice.png --seed 81,112 --mean 230 --stddev 10 --k 2)
  tsurfaces_add_label_regression(NAME tsurfaces.RatLungShrinkWrap
    BASELINE RatLungShrinkWrap.png PIXELS 40
    ARGS ${_data}/RatLungSlice1.mha --shrink --threshold 30)
  tsurfaces_add_label_regression(NAME tsurfaces.T1WhiteMatter3D
    BASELINE T1WhiteMatter3D.nii.gz PIXELS 600
    ARGS ${_data}/KmeansTest_T1UCharRaw.nii.gz --seed 90,197,122 --mean 108 --stddev 6 --k 2)
else()
  message(STATUS "TSurfaces: itkTestDriver or ITK's example data missing; label regression tests are not added")
endif()

# The parameter table (itk::TSurfaceParameters): the tool prints it; docs/parameters.md, the README's table and
# the filters' header comments must agree with it. After a change to the table:
#   cmake --build <build> --target tsurfaces-parameter-docs
tsurfaces_add_cli_test(NAME tsurfaces.ParametersPrintsTheTable EXIT 0 ARGS parameters --markdown)
tsurfaces_add_cli_test(NAME tsurfaces.ParametersUnknownOptionIsAUsageError EXIT 2 ERROR "unknown option '--bogus'"
  ARGS parameters --bogus)
tsurfaces_add_cli_test(NAME tsurfaces.FreezeAboveTheTableIsAUsageError EXIT 2
  ERROR "--freeze expects a whole number in .0, 1000000., got .1000001."
  ARGS segment ${_cli_in}/Disk2D.mha -o ${_cli_dir}/out.vtk --seed 24,24 --threshold 100 --freeze 1000001)
tsurfaces_add_cli_test(NAME tsurfaces.ZeroDampingIsAUsageError EXIT 2 ERROR "--damping must lie in .0, 100., got 0"
  ARGS segment ${_cli_in}/Disk2D.mha -o ${_cli_dir}/out.vtk --seed 24,24 --threshold 100 --damping 0)
get_filename_component(_module_dir "${CMAKE_CURRENT_SOURCE_DIR}" DIRECTORY)
set(_parameter_documents "${_module_dir}/docs/parameters.md|${_module_dir}/README.md")
add_test(NAME tsurfaces.ParameterDocumentsMatchTheTable
  COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:tsurfaces> -DMODE=check "-DFILES=${_parameter_documents}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/ParameterDocs.cmake)
add_test(NAME tsurfaces.ParameterCommentsMatchTheTable
  COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:tsurfaces> -DINCLUDE_DIR=${_module_dir}/include
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/CheckParameterComments.cmake)
set_tests_properties(tsurfaces.ParameterDocumentsMatchTheTable tsurfaces.ParameterCommentsMatchTheTable
  PROPERTIES LABELS "cli;docs")
add_custom_target(tsurfaces-parameter-docs
  COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:tsurfaces> -DMODE=update "-DFILES=${_parameter_documents}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/ParameterDocs.cmake
  DEPENDS tsurfaces
  VERBATIM
  COMMENT "Writing the parameter table of docs/parameters.md and README.md from tsurfaces parameters --markdown")

# Mutation fuzzing of the image formats the tool reads (issue 20): fuzz_image_inputs.py writes damaged copies of
# small valid images (PNG, MetaImage, NRRD, NIfTI 2D/3D, JPEG and TIFF with Pillow) with a fixed seed and checks
# every run of the tool on them: exit 0, 1 or 2 (no signal, no timeout), one `tsurfaces: ` line on failure, no
# output left behind. 50 files per format, about 30 s here. Needs Debian's Python with numpy and nibabel.
find_program(TSurfaces_FUZZ_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(TSurfaces_FUZZ_PYTHON)
  execute_process(COMMAND ${TSurfaces_FUZZ_PYTHON} -c "import numpy, nibabel"
    RESULT_VARIABLE _ts_fuzz_modules OUTPUT_QUIET ERROR_QUIET)
  if(_ts_fuzz_modules EQUAL 0)
    add_test(NAME tsurfaces.FuzzedImagesKeepTheContract
      COMMAND ${TSurfaces_FUZZ_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/fuzz_image_inputs.py
        --tool $<TARGET_FILE:tsurfaces> --workdir ${_cli_dir}/fuzz --files 50 --seed 20 --timeout 20
        --json ${_cli_dir}/fuzz.json)
    set_tests_properties(tsurfaces.FuzzedImagesKeepTheContract PROPERTIES LABELS "fuzz;cli" TIMEOUT 300)
  else()
    message(STATUS "TSurfaces: /usr/bin/python3 lacks numpy or nibabel; the fuzz test is not added")
  endif()
endif()

# The seed files of `segment --seeds` (test/cli/fuzz_seed_inputs.py): mutated Slicer markups (.mrk.json), fiducial
# CSV (.fcsv) and x,y lines (.txt), 100 of each, under the same contract (test/cli/fuzz_contract.py). About 30 s.
if(TSurfaces_FUZZ_PYTHON)
  add_test(NAME tsurfaces.FuzzedSeedFilesKeepTheContract
    COMMAND ${TSurfaces_FUZZ_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/fuzz_seed_inputs.py
      --tool $<TARGET_FILE:tsurfaces> --image ${_cli_in}/Disk2D.mha --workdir ${_cli_dir}/fuzz-seeds --files 100
      --seed 23)
  set_tests_properties(tsurfaces.FuzzedSeedFilesKeepTheContract PROPERTIES LABELS "fuzz;cli" TIMEOUT 300)

  # Resources (issue 20): --memory-limit refuses a run before it reads the image, or stops a model that outgrows
  # it, with one line and no file; the report's estimate bounds the measured peak (test/cli/check_memory_budget.py).
  # Not in a sanitizer build, whose allocator needs several times the memory.
  if(NOT TSurfaces_USE_SANITIZERS)
    add_test(NAME tsurfaces.MemoryLimitRefusesOrStopsTheRun
      COMMAND ${TSurfaces_FUZZ_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_memory_budget.py
        --tool $<TARGET_FILE:tsurfaces> --workdir ${_cli_dir}/memory)
    set_tests_properties(tsurfaces.MemoryLimitRefusesOrStopsTheRun PROPERTIES LABELS "cli" TIMEOUT 300)
  endif()

  # 3D Slicer (issue 18): --xml describes segment as a command-line module, and the tool called the way Slicer
  # calls it (every default spelt out, the positional INPUT and MESH last) writes the plain run's label image.
  add_test(NAME tsurfaces.SlicerDescriptionRunsAsSlicerCallsIt
    COMMAND ${TSurfaces_FUZZ_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_slicer_xml.py
      --tool $<TARGET_FILE:tsurfaces> --image ${_cli_in}/Disk2D.mha --seed 24,24
      --markups ${_cli_in}/DiskSeedRAS.mrk.json --workdir ${_cli_dir}/slicer)
  set_tests_properties(tsurfaces.SlicerDescriptionRunsAsSlicerCallsIt PROPERTIES LABELS "cli" TIMEOUT 300)

  # --movie (issue 18): the evolution's frames, the last one the overlay; none left by a failed run.
  add_test(NAME tsurfaces.MovieFramesEndWithTheOverlay
    COMMAND ${TSurfaces_FUZZ_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_movie.py
      --tool $<TARGET_FILE:tsurfaces> --disk ${_cli_in}/Disk2D.mha --workdir ${_cli_dir}/movie)
  set_tests_properties(tsurfaces.MovieFramesEndWithTheOverlay PROPERTIES LABELS "cli" TIMEOUT 300)

  # VTK in the tool (issue 18): .vtp, .stl, .ply and .vtk read back by VTK's readers with the report's counts, the
  # rendered view under xvfb-run, overlays of at least 512 pixels, --render's errors before the run.
  if(TSurfaces_USE_VTK)
    add_test(NAME tsurfaces.VtkReadsTheMeshFilesAndTheRenderingShowsTheSurface
      COMMAND ${TSurfaces_FUZZ_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_vtk_outputs.py
        --tool $<TARGET_FILE:tsurfaces> --disk ${_cli_in}/Disk2D.mha --workdir ${_cli_dir}/vtk_outputs)
    set_tests_properties(tsurfaces.VtkReadsTheMeshFilesAndTheRenderingShowsTheSurface PROPERTIES
      LABELS "cli" TIMEOUT 300 SKIP_RETURN_CODE 77)
  endif()

  # Thesis 7.2.2 (issue 15): cells that adapt their statistics follow a vessel whose brightness drifts, where cells
  # that inherit the model stop in its bright part (test/cli/check_cell_statistics.py).
  add_test(NAME tsurfaces.AdaptedCellStatisticsFollowADriftingVessel
    COMMAND ${TSurfaces_FUZZ_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_cell_statistics.py
      --tool $<TARGET_FILE:tsurfaces> --workdir ${_cli_dir}/cell_statistics)
  set_tests_properties(tsurfaces.AdaptedCellStatisticsFollowADriftingVessel PROPERTIES LABELS "cli" TIMEOUT 300)

  # Files other than the outputs stay as they were (a named pipe written into, not replaced; the other inputs
  # refused as outputs), outputs that cannot be written fail before the run, and damaged or NaN .nii.gz files and
  # complex images are refused (test/cli/check_file_safety.py).
  add_test(NAME tsurfaces.FilesOtherThanTheOutputsAreSafe
    COMMAND ${TSurfaces_FUZZ_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_file_safety.py
      --tool $<TARGET_FILE:tsurfaces> --workdir ${_cli_dir}/file_safety)
  set_tests_properties(tsurfaces.FilesOtherThanTheOutputsAreSafe PROPERTIES LABELS "cli" TIMEOUT 300)

  # An interrupted run (SIGINT, SIGTERM, SIGHUP) leaves none of its files, also when interrupted while writing
  # (test/cli/check_interrupt_cleanup.py).
  add_test(NAME tsurfaces.InterruptedRunLeavesNoFile
    COMMAND ${TSurfaces_FUZZ_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_interrupt_cleanup.py
      --tool $<TARGET_FILE:tsurfaces> --workdir ${_cli_dir}/interrupt)
  set_tests_properties(tsurfaces.InterruptedRunLeavesNoFile PROPERTIES LABELS "cli" TIMEOUT 300)

  # Cohorts (issue 18): tools/batch/tsurfaces_batch.py runs a manifest of four cases (a disk, a ring, a torus and a
  # seed outside the image) as Dask tasks on a LocalCluster of 2 workers; the summary's topology against the reports
  # and the phantoms, the failed case, resumption, --force and malformed manifests (test/cli/check_batch.py). About
  # 15 s. Skipped (exit 77) when /usr/bin/python3 cannot import Dask's distributed (Debian: python3-distributed).
  add_test(NAME tsurfaces.BatchRunsACohortOnDask
    COMMAND ${TSurfaces_FUZZ_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_batch.py
      --batch ${CMAKE_CURRENT_SOURCE_DIR}/../tools/batch/tsurfaces_batch.py --tool $<TARGET_FILE:tsurfaces>
      --image ${_cli_in}/Disk2D.mha --workdir ${_cli_dir}/batch)
  set_tests_properties(tsurfaces.BatchRunsACohortOnDask PROPERTIES LABELS "cli" TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()

# tsurfaces approximate (B-splines fitted to point clouds, docs/point-clouds.md): the ring's object and hole, the
# noisy comb and frame's two objects and hole, and the errors.
set(_approximate_outputs "${_cli_dir}/approximate.vtp|${_cli_dir}/approximate.json|${_cli_dir}/approximate.png")
tsurfaces_add_cli_test(NAME tsurfaces.ApproximateFindsTheRingsObjectAndHole EXIT 0 PRESENT ${_approximate_outputs}
  OUTPUT "^1 object[(]s[)], 1 hole[(]s[)] from 347 points"
  ARGS approximate ${_cli_in}/RingPoints2D.xyz -o ${_cli_dir}/approximate.vtp --report ${_cli_dir}/approximate.json
  --overlay ${_cli_dir}/approximate.png)
tsurfaces_add_cli_test(NAME tsurfaces.ApproximateFindsTheNoisyCombAndFrame EXIT 0
  OUTPUT "^2 object[(]s[)], 1 hole[(]s[)]"
  ARGS approximate ${_cli_in}/CombAndFrameNoisyPoints2D.csv -o ${_cli_dir}/approximate-noisy.vtk)
tsurfaces_add_cli_test(NAME tsurfaces.ApproximateHelpPrintsItsUsage EXIT 0 OUTPUT "^usage: tsurfaces approximate POINTS"
  ARGS approximate --help)
tsurfaces_add_cli_test(NAME tsurfaces.ApproximateWithoutOutputIsAUsageError EXIT 2 ERROR "no output"
  ARGS approximate ${_cli_in}/RingPoints2D.xyz)
tsurfaces_add_cli_test(NAME tsurfaces.ApproximateNegativeToleranceIsAUsageError EXIT 2 ERROR "--tolerance must be positive"
  ARGS approximate ${_cli_in}/RingPoints2D.xyz -o ${_cli_dir}/approximate.vtp --tolerance -1)
tsurfaces_add_cli_test(NAME tsurfaces.ApproximateMissingFileFails EXIT 1 ERROR "cannot open the points file"
  ABSENT ${_approximate_outputs}
  ARGS approximate ${_cli_in}/NoSuchPoints.xyz -o ${_cli_dir}/approximate.vtp --report ${_cli_dir}/approximate.json)
tsurfaces_add_cli_test(NAME tsurfaces.ApproximateBadCoordinateFails EXIT 1 ERROR "line 3: 'x' is not a coordinate"
  ABSENT ${_approximate_outputs}
  ARGS approximate ${_cli_in}/BadPoints.txt -o ${_cli_dir}/approximate.vtp)
tsurfaces_add_cli_test(NAME tsurfaces.ApproximateMixedDimensionsFail EXIT 1 ERROR "mixes 2D and 3D points"
  ABSENT ${_approximate_outputs}
  ARGS approximate ${_cli_in}/MixedPoints.txt -o ${_cli_dir}/approximate.vtp)
tsurfaces_add_cli_test(NAME tsurfaces.ApproximateTooFewPointsFails EXIT 1 ERROR "at least 10 points"
  ABSENT ${_approximate_outputs}
  ARGS approximate ${_cli_in}/FewPoints.txt -o ${_cli_dir}/approximate.vtp --unit 1 -q)
tsurfaces_add_cli_test(NAME tsurfaces.ApproximateTakesTheBoundaryOfAnImagesRegion EXIT 0
  OUTPUT "^1 object[(]s[)], 0 hole[(]s[)]"
  ARGS approximate ${_cli_in}/Disk2D.mha --threshold 100 -o ${_cli_dir}/approximate-disk.vtp)
tsurfaces_add_cli_test(NAME tsurfaces.ApproximateThresholdOfAPointFileIsAUsageError EXIT 2 ERROR "is not one"
  ARGS approximate ${_cli_in}/RingPoints2D.xyz --threshold 100 -o ${_cli_dir}/approximate.vtp)
tsurfaces_add_cli_test(NAME tsurfaces.ApproximateConstantImageFails EXIT 1 ERROR "is empty"
  ABSENT ${_approximate_outputs}
  ARGS approximate ${_cli_in}/Constant.mha -o ${_cli_dir}/approximate.vtp)
tsurfaces_add_cli_test(NAME tsurfaces.ApproximateFindsTheGenusOfATorusCloud EXIT 0
  PRESENT "${_cli_dir}/approximate-torus.stl|${_cli_dir}/approximate-torus.png"
  OUTPUT "^1 object[(]s[)], genus 1 from 2325 points"
  ARGS approximate ${_cli_in}/TorusPoints3D.xyz -o ${_cli_dir}/approximate-torus.stl
  --overlay ${_cli_dir}/approximate-torus.png)
tsurfaces_add_cli_test(NAME tsurfaces.ApproximateTorusWithRasterJunctionsKeepsItsGenus EXIT 0
  OUTPUT "^1 object[(]s[)], genus 1 from 2325 points"
  ARGS approximate ${_cli_in}/TorusPoints3D.xyz -o ${_cli_dir}/approximate-torus-raster.vtk --junctions raster)
tsurfaces_add_cli_test(NAME tsurfaces.ApproximateUnknownJunctionsIsAUsageError EXIT 2
  ERROR "--junctions must be bezier or raster"
  ARGS approximate ${_cli_in}/TorusPoints3D.xyz -o ${_cli_dir}/approximate-torus-raster.vtk --junctions smooth)

# Hard fixed points (docs/constraints.md): the result passes through the point; impossible points are errors.
tsurfaces_add_cli_test(NAME tsurfaces.FixedPointRunWritesEveryOutput EXIT 0 PRESENT ${_cli_outputs}
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 24,24 --mean 200 --stddev 10 --fixed-point 24,38.3)
tsurfaces_add_cli_test(NAME tsurfaces.FixedPointOutsideTheImageFails EXIT 1
  ERROR "the fixed point .* lies outside the image" ABSENT ${_cli_outputs}
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 24,24 --mean 200 --stddev 10 --fixed-point 24,70)
tsurfaces_add_cli_test(NAME tsurfaces.FixedPointOfTheWrongDimensionIsAUsageError EXIT 2
  ERROR "a fixed point has 3 coordinates; the image is 2D"
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 24,24 --mean 200 --stddev 10 --fixed-point 24,30,1)
tsurfaces_add_cli_test(NAME tsurfaces.ApproximateReadsVtkPolydataPoints EXIT 0
  OUTPUT "^1 object[(]s[)], 1 hole[(]s[)] from 347 points"
  ARGS approximate ${_cli_in}/RingPoints2D.vtk -o ${_cli_dir}/approximate-vtk.vtp)

# The same contract for the point files of `tsurfaces approximate` (test/cli/fuzz_point_inputs.py): mutated .xyz,
# .csv, .vtk and .vtp clouds (byte flips, truncations, garbage lines, huge, NaN and infinite coordinates, duplicated
# and collinear points, mixed dimensions, absurd counts), each run ending with exit 0, 1 or 2, one `tsurfaces: `
# line on failure and no file left behind.
# A run takes seconds; under the sanitizers, up to ten times as long.
if(TSurfaces_USE_SANITIZERS)
  set(_point_fuzz_timeout 600)
else()
  set(_point_fuzz_timeout 60)
endif()
if(TSurfaces_FUZZ_PYTHON)
  add_test(NAME tsurfaces.FuzzedPointFilesKeepTheContract
    COMMAND ${TSurfaces_FUZZ_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/fuzz_point_inputs.py
      --tool $<TARGET_FILE:tsurfaces> --input ${_cli_in} --workdir ${_cli_dir}/fuzz-points --files 8 --seed 17
      --timeout ${_point_fuzz_timeout})
  set_tests_properties(tsurfaces.FuzzedPointFilesKeepTheContract PROPERTIES LABELS "fuzz;cli" TIMEOUT 1800)
endif()

# Pins and a polygon of fixed points as the initial model (docs/constraints.md).
tsurfaces_add_cli_test(NAME tsurfaces.PinRunWritesEveryOutput EXIT 0 PRESENT ${_cli_outputs}
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 24,24 --mean 200 --stddev 10 --pin 24,44,1)
tsurfaces_add_cli_test(NAME tsurfaces.PinStiffnessOutOfRangeIsAUsageError EXIT 2 ERROR "--pin needs a stiffness"
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 24,24 --threshold 100 --pin 24,44,50)
tsurfaces_add_cli_test(NAME tsurfaces.PinOfTheWrongDimensionIsAUsageError EXIT 2
  ERROR "--pin takes 3 numbers for a 2D image, got 4"
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 24,24 --threshold 100 --pin 24,44,1,1)
# A square inside the disk, its corners 1.6 pixels inside the disk's edge (the spring holds the model within two cells
# of them): the model starts from it (no seed) and its mesh file has the four corners as vertices.
set(_cli_square --fixed-point 17,17 --fixed-point 31,17 --fixed-point 31,31 --fixed-point 17,31)
tsurfaces_add_cli_test(NAME tsurfaces.FixedPolygonStartsTheModelWithoutASeed EXIT 0 PRESENT ${_cli_outputs}
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --mean 200 --stddev 10 ${_cli_square} --fixed-polygon)
string(REPLACE ";" "|" _cli_square_command
  "$<TARGET_FILE:tsurfaces>;segment;${_cli_in}/Disk2D.mha;-o;${_cli_dir}/polygon.vtk;--quiet;--mean;200;--stddev;10;${_cli_square};--fixed-polygon")
add_test(NAME tsurfaces.FixedPolygonMeshHoldsItsCorners
  COMMAND ${CMAKE_COMMAND} -DCOMMAND=${_cli_square_command} -DMESH=${_cli_dir}/polygon.vtk
    "-DVERTICES=17 17 0|31 17 0|31 31 0|17 31 0" -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/CheckMeshVertices.cmake)
set_tests_properties(tsurfaces.FixedPolygonMeshHoldsItsCorners PROPERTIES LABELS cli RUN_SERIAL TRUE)
tsurfaces_add_cli_test(NAME tsurfaces.FixedPolygonThatCrossesItselfFails EXIT 1
  ERROR "the polygon of fixed points crosses itself: its edges P2 .* and P4 .* meet" ABSENT ${_cli_outputs}
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --mean 200 --stddev 10 --fixed-point 18,18 --fixed-point 30,18
  --fixed-point 18,30 --fixed-point 30,30 --fixed-polygon)
tsurfaces_add_cli_test(NAME tsurfaces.FixedPolygonOfTwoPointsFails EXIT 1
  ERROR "a polygon of fixed points needs at least 3 points, got 2" ABSENT ${_cli_outputs}
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --mean 200 --stddev 10 --fixed-point 18,18 --fixed-point 30,18
  --fixed-polygon)
tsurfaces_add_cli_test(NAME tsurfaces.FixedPolygonWithoutAGridVertexInsideFails EXIT 1
  ERROR "holds no vertex of the grid" ABSENT ${_cli_outputs}
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --mean 200 --stddev 10 --fixed-point 20.2,24.3
  --fixed-point 28.2,24.3 --fixed-point 24.2,24.7 --fixed-polygon)
tsurfaces_add_cli_test(NAME tsurfaces.FixedPolygonWithASeedIsAUsageError EXIT 2
  ERROR "--fixed-polygon starts the model from the polygon" ABSENT ${_cli_outputs}
  ARGS segment ${_cli_in}/Disk2D.mha ${_cli_write} --seed 24,24 --mean 200 --stddev 10 ${_cli_square} --fixed-polygon)
