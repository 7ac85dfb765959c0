#!/usr/bin/python3
"""A 3D experiment in the spirit of the thesis's §7.3.3: superquadric cells grown from one seed at the apex of a
left ventricle phantom, their blend as the initial T-surface, against the plain T-surface from the same seed.

Run with Debian's Python (numpy, scipy, nibabel):

    /usr/bin/python3 benchmarks/ventricle_cells.py [--build build] [--work DIR] [--seed 1] [--check]

The phantom (written here as a MetaImage, spacing 1 x 1 x 1.25 mm, origin (-40, -35, -20) mm, so that physical
space is honoured): a contrast-filled chamber, a prolate half-ellipsoid (semi-axes 13, 13, 26 mm, its base plane
cut 18 mm above the centre) with two papillary muscles bulging into it from the wall; the aorta, a tube of
radius 5 mm leaving the base at an angle; the left atrium, a ball of radius 11 mm beside the base, joined to the
chamber only through a channel of radius 2 mm (a narrow valve opening). Chamber, aorta and atrium 200, myocardium
(an 8 mm shell around the chamber) 100, background 40; Gaussian blur of 1 voxel and noise of standard deviation 20.
The truth is the chamber and the aorta: what §7.3.3's three cells capture, "the coarse shape of the LV and the
initial portion of the aorta". The seed lies near the apex.

Runs (tsurfaces segment, --mean 200 --stddev 20 --k 2.5, the tool's defaults otherwise):

    tsurfaces         the plain T-surface from the seed
    tsurfaces-cells   --cells --max-cells 3 --cell-springs 1: three cells grown and split from the seed (the
                      thesis's limit), their blend the initial model, springs tying it to the blended skin
    cells-preserve    the same with --topology preserve: the blend's topology (one surface, genus 0) is kept

Measures: Dice against the truth, the voxels in the atrium (leak), the surfaces and genus of the mesh (from the
report), the seconds (total less reading and outputs) and the cells' own seconds.

--check: exit 1 unless both cell-seeded runs have Dice >= 0.9 against the truth and at most 2% of the atrium,
the preserving one is one surface of genus 0, and the plain run fills more than half of the atrium (so the
comparison shows what the cells do). The free cell-seeded run's genus is reported, not asserted: on three
noise seeds it was 1, 4 and 0 (small handles where the springs hold the model to the blend against the
image), which is what the preserving run is for. --seed changes the noise only.
"""

import argparse
import json
import os
import sys

import nibabel as nib
import numpy as np
from scipy import ndimage as ndi

from benchmark_programs import ProgramError, run_checked

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
SIZE = (80, 72, 96)  # x, y, z voxels
SPACING = (1.0, 1.0, 1.25)
ORIGIN = (-40.0, -35.0, -20.0)
SEED = (0.0, 0.0, 8.0)  # physical, near the apex (z = 4)


def physical_grid():
    axes = [ORIGIN[a] + SPACING[a] * np.arange(SIZE[a]) for a in range(3)]
    return np.meshgrid(*axes, indexing="ij")


def tube(x, y, z, start, end, radius):
    start, end = np.asarray(start, float), np.asarray(end, float)
    axis = end - start
    length = np.linalg.norm(axis)
    axis /= length
    relative = np.stack([x - start[0], y - start[1], z - start[2]], axis=-1)
    along = np.clip(relative @ axis, 0.0, length)
    nearest = start + along[..., None] * axis
    return np.linalg.norm(np.stack([x, y, z], axis=-1) - nearest, axis=-1) <= radius


def phantom(seed):
    x, y, z = physical_grid()
    centre_z = 30.0
    ellipsoid = (x / 13.0) ** 2 + (y / 13.0) ** 2 + ((z - centre_z) / 26.0) ** 2
    base = centre_z + 18.0
    chamber = (ellipsoid <= 1.0) & (z <= base)
    # Papillary muscles: two ellipsoids of myocardium bulging in from the wall below the base.
    for side in (-1.0, 1.0):
        muscle = ((x - side * 11.0) / 5.0) ** 2 + (y / 4.0) ** 2 + ((z - 26.0) / 9.0) ** 2 <= 1.0
        chamber &= ~muscle
    aorta = tube(x, y, z, (4.0, 0.0, base - 4.0), (12.0, 2.0, 95.0), 5.0)
    atrium = (x + 19.0) ** 2 + y ** 2 + (z - base - 8.0) ** 2 <= 11.0 ** 2
    channel = tube(x, y, z, (-6.0, 0.0, base - 3.0), (-13.0, 0.0, base + 4.0), 2.0)
    truth = chamber | aorta
    outer = ((x / 21.0) ** 2 + (y / 21.0) ** 2 + ((z - centre_z) / 34.0) ** 2 <= 1.0) & (z <= base + 2.0)
    image = np.full(SIZE, 40.0)
    image[outer] = 100.0
    image[truth | atrium | channel] = 200.0
    image = ndi.gaussian_filter(image, sigma=1.0)
    image += np.random.default_rng(seed).normal(0.0, 20.0, SIZE)
    return image.astype(np.float32), truth, atrium & ~truth


def write_metaimage(path, volume):
    header = (
        "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
        f"TransformMatrix = 1 0 0 0 1 0 0 0 1\nOffset = {ORIGIN[0]} {ORIGIN[1]} {ORIGIN[2]}\n"
        f"ElementSpacing = {SPACING[0]} {SPACING[1]} {SPACING[2]}\n"
        f"DimSize = {SIZE[0]} {SIZE[1]} {SIZE[2]}\nElementType = MET_FLOAT\nElementDataFile = LOCAL\n"
    )
    with open(path, "wb") as handle:
        handle.write(header.encode())
        # MetaImage runs x fastest: the array is indexed [x, y, z], so write it transposed.
        handle.write(np.ascontiguousarray(volume.transpose(2, 1, 0)).astype("<f4").tobytes())


def read_label(path):
    """The tool's label image as a [x, y, z] array (NIfTI keeps ITK's index order)."""
    return np.asarray(nib.load(path).dataobj) > 0


def run(build, image, work, name, extra):
    tool = os.path.join(build, "tools", "tsurfaces", "tsurfaces")
    label = os.path.join(work, name + "_label.nii.gz")
    report = os.path.join(work, name + ".json")
    command = [tool, "segment", image, "-o", os.path.join(work, name + ".vtk"), "--label", label,
               "--report", report, "--seed", ",".join(str(c) for c in SEED), "--mean", "200", "--stddev", "20",
               "--k", "2.5", "--quiet"] + extra
    run_checked(command, name)
    with open(report) as handle:
        return read_label(label), json.load(handle)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(REPO, "build"), help="the CMake build tree")
    parser.add_argument("--work", help="where the runs' files go (default BUILD/benchmarks/ventricle_cells)")
    parser.add_argument("--seed", type=int, default=1, help="the noise's random seed")
    parser.add_argument("--check", action="store_true", help="exit 1 unless the cells keep the model out of the atrium")
    args = parser.parse_args()
    build = os.path.abspath(args.build)
    work = os.path.abspath(args.work or os.path.join(build, "benchmarks", "ventricle_cells"))
    os.makedirs(work, exist_ok=True)
    volume, truth, atrium = phantom(args.seed)
    image = os.path.join(work, "ventricle.mha")
    write_metaimage(image, volume)

    results = {}
    try:
        cells = ["--cells", "--max-cells", "3", "--cell-springs", "1"]
        for name, extra in (("tsurfaces", []),
                            ("tsurfaces-cells", cells + ["--cells-out", os.path.join(work, "cells.json"),
                                                         "--overlay", os.path.join(work, "cells_overlay.png")]),
                            ("cells-preserve", cells + ["--topology", "preserve"])):
            mask, report = run(build, image, work, name, extra)
            seconds = report["seconds"]
            results[name] = {
                "dice": float(2.0 * (mask & truth).sum() / (mask.sum() + truth.sum())),
                "atrium_fraction": float((mask & atrium).sum() / atrium.sum()),
                "surfaces": report["components"],
                "genus": report["genus"],
                "cells": len(report.get("cells", [])),
                "seconds": seconds["total"] - seconds["reading"] - seconds["outputs"],
                "seconds_cells": seconds["cells"],
            }
    except ProgramError as error:
        sys.exit(f"ventricle_cells.py: {error}")

    print(f"{'run':<16} {'Dice':>6} {'atrium':>7} {'surfaces':>8} {'genus':>5} {'cells':>5} {'seconds':>8} {'cells s':>8}")
    for name, r in results.items():
        print(f"{name:<16} {r['dice']:>6.3f} {r['atrium_fraction']:>7.3f} {r['surfaces']:>8} {r['genus']:>5} "
              f"{r['cells']:>5} {r['seconds']:>8.2f} {r['seconds_cells']:>8.2f}")
    with open(os.path.join(work, "ventricle_cells.json"), "w") as handle:
        json.dump(results, handle, indent=2)

    if args.check:
        plain = results["tsurfaces"]
        failures = []
        for name in ("tsurfaces-cells", "cells-preserve"):
            cells = results[name]
            if cells["dice"] < 0.9:
                failures.append(f"{name}: Dice {cells['dice']:.3f} < 0.9")
            if cells["atrium_fraction"] > 0.02:
                failures.append(f"{name}: {cells['atrium_fraction']:.3f} of the atrium > 0.02")
        preserved = results["cells-preserve"]
        if preserved["surfaces"] != 1 or preserved["genus"] != 0:
            failures.append(f"cells-preserve: {preserved['surfaces']} surfaces of genus {preserved['genus']}")
        if plain["atrium_fraction"] <= 0.5:
            failures.append(f"the plain run fills only {plain['atrium_fraction']:.3f} of the atrium: nothing to show")
        if failures:
            sys.exit("ventricle_cells.py: " + "; ".join(failures))
        print("check passed: the cells keep the T-surface in the ventricle and aorta; the plain run fills the atrium")


if __name__ == "__main__":
    main()
