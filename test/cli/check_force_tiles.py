#!/usr/bin/python3
"""Forces in tiles against whole force images (issue 14): `tsurfaces segment --forces tiles` with a small
normalisation window against `--forces images`, on every phantom of TSurfacesPhantoms (2D 256^2, 3D 96^3, one
oblique and anisotropic) and its truth.

`--forces tiles` with the default margin (64 voxels: the window holds most of each phantom) must agree with the
whole-image run (Dice >= 0.999): the same forces wherever the window holds the image's strongest edges. With
`--normalization-margin 16` the window is a small box around the seeds and the edge force is normalised by its
maxima instead of the image's: the label image must still agree (Dice >= 0.995) and keep its Dice against the
truth (within 0.002). Every tiled run must report `"computed_in": "tiles"` and the tiles it computed. A default run,
whose window holds more than half of every phantom, must be the whole-image run itself (the same label bytes,
`"computed_in": "images"`). Needs numpy and nibabel.

    /usr/bin/python3 check_force_tiles.py --tool build/tools/tsurfaces/tsurfaces \
        --phantoms build/benchmarks/TSurfacesPhantoms --workdir /tmp/tiles
"""

import json
import os
import subprocess
import sys

import nibabel as nib
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_support import phantom_arguments, phantom_check_arguments, phantom_sidecars  # noqa: E402  (beside this script)


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def labels(path):
    return np.asarray(nib.load(path).dataobj) > 0


def dice(a, b):
    total = int(a.sum()) + int(b.sum())
    return 1.0 if total == 0 else 2.0 * int(np.logical_and(a, b).sum()) / total


def segment(tool, image, arguments, workdir, name, extra):
    label = os.path.join(workdir, name + ".nii")
    report = os.path.join(workdir, name + ".json")
    command = [tool, "segment", image, "-o", os.path.join(workdir, name + ".vtk"), "--label", label, "--report",
               report, "--quiet"] + arguments + extra
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        fail(f"{' '.join(command)} exited {result.returncode}: {result.stderr.strip()}")
    with open(report) as handle:
        return label, json.load(handle)


def main():
    args = phantom_check_arguments()
    for cases, name, sidecar in phantom_sidecars(args.phantoms, args.workdir):
        image = os.path.join(cases, sidecar["image"])
        truth = labels(os.path.join(cases, sidecar["truth"])) if "truth" in sidecar else None
        arguments = phantom_arguments(sidecar)
        whole_label, whole = segment(args.tool, image, arguments, args.workdir, name + "_images", ["--forces", "images"])
        default_label, default = segment(args.tool, image, arguments, args.workdir, name + "_default", [])
        if default["forces"]["computed_in"] != "images":
            fail(f"{name}: the default run's window holds most of the image, yet it computed {default['forces']}")
        with open(whole_label, "rb") as a, open(default_label, "rb") as b:
            if a.read() != b.read():
                fail(f"{name}: the default run's label image differs from the whole-image run's")
        whole_labels = labels(whole_label)
        for margin, least in (("64", 0.999), ("16", 0.995)):
            tiled_label, tiled = segment(args.tool, image, arguments, args.workdir, f"{name}_tiles{margin}",
                                         ["--forces", "tiles", "--normalization-margin", margin])
            forces = tiled["forces"]
            if forces["computed_in"] != "tiles" or not 0 < forces["computed_tiles"] <= forces["tiles"]:
                fail(f"{name}: the tiled run's forces are {forces}")
            tiled_labels = labels(tiled_label)
            agreement = dice(whole_labels, tiled_labels)
            line = (f"{name}, margin {margin}: {forces['computed_tiles']} of {forces['tiles']} tiles, Dice tiles vs "
                    f"images {agreement:.4f}")
            if truth is not None:
                whole_truth, tiled_truth = dice(whole_labels, truth), dice(tiled_labels, truth)
                line += f", vs truth {tiled_truth:.4f} (images {whole_truth:.4f})"
                if tiled_truth < whole_truth - 0.002:
                    fail(line)
            print(line)
            if agreement < least:
                fail(line)
    print("PASS")


if __name__ == "__main__":
    main()
