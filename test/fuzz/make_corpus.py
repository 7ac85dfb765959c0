#!/usr/bin/python3
"""Writes the starting corpora of the libFuzzer targets (test/fuzz): valid inputs they mutate from.

input-files: one file per valid input, its first byte the format's index in TSurfacesInputFilesFuzzer.cxx's
Formats, then the file (the images of test/cli/fuzz_image_inputs.py, the seed files of fuzz_seed_inputs.py, the
point clouds of test/Input). command-line: typical argument lists, one argument a line.

    /usr/bin/python3 make_corpus.py --input test/Input --output build/test/fuzz/corpus
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "cli"))
import fuzz_image_inputs  # noqa: E402
import fuzz_seed_inputs  # noqa: E402

# The order of TSurfacesInputFilesFuzzer.cxx's Formats.
FORMATS = [".png", ".jpg", ".mha", ".nrrd", ".nii", ".tif", ".bmp", ".mrk.json", ".fcsv", ".txt", ".xyz", ".csv",
           ".vtk", ".vtp"]

COMMAND_LINES = [
    ["segment", "in.mha", "-o", "out.vtk", "--seed", "24,24", "--mean", "200", "--stddev", "10"],
    ["segment", "in.nii.gz", "-o", "out.vtk", "--seeds", "s.mrk.json", "--estimate-statistics", "--levels", "1",
     "--memory-limit", "2G", "--spring", "1,2,3,0.5", "--forbid-sphere", "1,2,3", "--topology", "preserve"],
    ["segment", "in.mha", "-o", "out.obj", "--shrink", "--threshold", "100", "--models", "separate",
     "--cell-size=0.5", "--fixed-point", "3,4", "--volcano", "1,1,2", "--cells", "--max-cells", "4"],
    ["cells", "in.mha", "-o", "cells.json", "--seed", "1,2,3", "--mean", "5", "--stddev", "1", "--max-cells", "3"],
    ["segment", "series", "--series", "1.2.840.1", "-o", "out.vtk", "--seed", "1,2,3", "--threshold", "7"],
    ["approximate", "points.xyz", "-o", "out.vtk", "--tolerance", "0.5", "--unit", "1", "--max-depth", "3"],
    ["approximate", "image.png", "-o", "out.vtp", "--threshold", "128", "--edges", "--control-spacing", "2"],
]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--input", required=True, help="test/Input")
    parser.add_argument("--output", required=True, help="the folder of the corpora")
    arguments = parser.parse_args()
    files_dir = os.path.join(arguments.output, "input-files")
    lines_dir = os.path.join(arguments.output, "command-line")
    for folder in (files_dir, lines_dir):
        os.makedirs(folder, exist_ok=True)

    # The DICOM series is a directory, which the libFuzzer target's one file cannot be.
    inputs = [(extension, data) for extension, _, _, data, _ in fuzz_image_inputs.valid_images().values()
              if not isinstance(data, dict)]
    inputs += [("." + kind, text.encode()) for kind, text in fuzz_seed_inputs.valid_files().items()]
    for name in ("RingPoints2D.xyz", "CombAndFrameNoisyPoints2D.csv", "RingPoints2D.vtk", "Disk2D.mha"):
        with open(os.path.join(arguments.input, name), "rb") as stream:
            inputs.append((os.path.splitext(name)[1], stream.read()))
    for n, (extension, data) in enumerate(inputs):
        with open(os.path.join(files_dir, "valid{:02d}{}".format(n, extension.replace(".", "-"))), "wb") as out:
            out.write(bytes([FORMATS.index(extension)]) + data)
    for n, line in enumerate(COMMAND_LINES):
        with open(os.path.join(lines_dir, "line{:02d}".format(n)), "w") as out:
            out.write("\n".join(line))
    print("{} input files, {} command lines".format(len(inputs), len(COMMAND_LINES)))


if __name__ == "__main__":
    main()
