#!/usr/bin/python3
"""The corpus callosum of ITK's BrainMidSagittalSlice.png: superquadric cells against ITK's shape-prior level set.

Run with Debian's Python (numpy, scipy, Pillow):

    /usr/bin/python3 benchmarks/corpus_callosum.py [--build build] [--data DIR] [--threshold 100]
        [--work DIR] [--picture PICTURE.png] [--check]

The image and the seeds are those of the ITK Software Guide's shape-guided geodesic active contour example
(GeodesicActiveContourShapePriorLevelSetImageFilter.cxx): a 217 x 180 synthesised T1 mid-sagittal slice, seeds
in the rostrum (60, 102), the splenium (120, 85) and the body (88, 83), pixel = physical here. Four runs:

    itk-shape-prior   TSurfacesPeers shape-prior-levelset: the Guide's pipeline and figures (anisotropic
                      diffusion, sigma 1, propagation 0.5, shape prior 0.02, curvature and advection 1, the PCA
                      corpus callosum model of 3 modes started at (10, 0) mm, seed circles of radius 6, 400
                      iterations or RMS change 0.005)
    itk-no-shape      the same with shape prior scaling 0 (the Guide's "without shape guidance")
    tsurfaces         tsurfaces segment, the three seeds, --threshold T (the tool's defaults otherwise)
    tsurfaces-cells   the same with --cells --max-cells 3 --cell-springs 1: one cell per seed, their blend as
                      the initial model and springs tying the model to the blended skin

The threshold: the corpus callosum is 125-145 here and the tissue around it 40-110, the fornix below the body
about 100; T = 100 is halfway between the callosum and the darker surroundings, which is where a user without
a shape prior would put it, and where the region-driven model leaks into the fornix, as the Guide's geodesic
contour without shape guidance leaks where the callosum blends into its surroundings.

Measures, each against itk-shape-prior: Dice, the mean symmetric distance between the two boundaries (pixels),
and the leak: the pixels more than 2 pixels outside the shape-prior region. Also the area, the 8-connected
components and 4-connected holes, and the seconds (the report's total less reading and outputs; the peer's
own "seconds").

--check: exit 1 unless tsurfaces-cells is one region without holes, within Dice 0.9 of itk-shape-prior, with a
leak of at most 10 pixels, and the plain tsurfaces run leaks at least 50 pixels (the fornix): the cells are
what keeps the model in the callosum. --picture writes the boundaries over the image (itk-shape-prior red,
tsurfaces-cells green, tsurfaces blue), cropped to the callosum, 4 x enlarged; the cells themselves are on the
tool's own --overlay of the cell-seeded run (WORK/tsurfaces-cells_overlay.png).
"""

import argparse
import json
import os
import sys

import numpy as np
from PIL import Image
from scipy import ndimage as ndi

from benchmark_programs import ProgramError, run_checked

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
DATA = "/usr/share/doc/insighttoolkit5-examples/examples/Data"
SEEDS = [(60, 102), (120, 85), (88, 83)]
REFERENCE = "itk-shape-prior"


def seed_arguments():
    arguments = []
    for x, y in SEEDS:
        arguments += ["--seed", f"{x},{y}"]
    return arguments


def run_tool(build, data, work, name, threshold, extra):
    tool = os.path.join(build, "tools", "tsurfaces", "tsurfaces")
    label = os.path.join(work, name + ".png")
    report = os.path.join(work, name + ".json")
    command = [tool, "segment", os.path.join(data, "BrainMidSagittalSlice.png"), "-o",
               os.path.join(work, name + ".vtk"), "--label", label, "--report", report,
               "--threshold", str(threshold), "--quiet"] + seed_arguments() + extra
    run_checked(command, name)
    with open(report) as handle:
        seconds = json.load(handle)["seconds"]
    return label, seconds["total"] - seconds["reading"] - seconds["outputs"]


def run_peer(build, data, work, name, shape_prior_scaling):
    peer = os.path.join(build, "benchmarks", "TSurfacesPeers")
    label = os.path.join(work, name + ".png")
    command = [peer, "shape-prior-levelset", os.path.join(data, "BrainMidSagittalSlice.png"), label,
               "--seed-radius", "6", "--sigma", "1", "--propagation", "0.5",
               "--shape-prior-scaling", str(shape_prior_scaling),
               "--mean-shape", os.path.join(data, "CorpusCallosumMeanShape.mha"), "--modes", "3",
               "--mode-pattern", os.path.join(data, "CorpusCallosumMode%d.mha"), "--start", "10,0",
               "--iterations", "400", "--max-rms", "0.005", "--stall-interval", "0"] + seed_arguments()
    record = json.loads(run_checked(command, name).strip().splitlines()[-1])
    return label, record["seconds"]


def read_mask(path):
    return np.asarray(Image.open(path)) > 0


def boundary(mask):
    return mask & ~ndi.binary_erosion(mask)


def mean_boundary_distance(a, b):
    """The mean over both boundaries of each boundary pixel's distance to the other boundary."""
    to_a = ndi.distance_transform_edt(~boundary(a))
    to_b = ndi.distance_transform_edt(~boundary(b))
    return 0.5 * (to_b[boundary(a)].mean() + to_a[boundary(b)].mean())


def measures(mask, reference):
    components = ndi.label(mask, structure=np.ones((3, 3)))[1]
    background, pieces = ndi.label(~mask)
    border = set(np.unique(np.concatenate([background[0], background[-1], background[:, 0], background[:, -1]])))
    holes = len(set(range(1, pieces + 1)) - border)
    near = ndi.binary_dilation(reference, iterations=2)
    return {
        "area": int(mask.sum()),
        "components": int(components),
        "holes": int(holes),
        "dice": float(2.0 * (mask & reference).sum() / (mask.sum() + reference.sum())),
        "boundary_distance": float(mean_boundary_distance(mask, reference)),
        "leak": int((mask & ~near).sum()),
    }


def draw_picture(data, masks, path):
    image = np.asarray(Image.open(os.path.join(data, "BrainMidSagittalSlice.png"))).astype(float)
    picture = np.repeat(image[:, :, None], 3, axis=2)
    colours = {REFERENCE: (255, 40, 40), "tsurfaces-cells": (40, 230, 40), "tsurfaces": (60, 140, 255)}
    for name, colour in colours.items():
        picture[boundary(masks[name])] = colour
    rows, columns = np.nonzero(masks[REFERENCE] | masks["tsurfaces"])
    top, bottom = max(rows.min() - 12, 0), min(rows.max() + 13, image.shape[0])
    left, right = max(columns.min() - 12, 0), min(columns.max() + 13, image.shape[1])
    crop = Image.fromarray(picture[top:bottom, left:right].astype(np.uint8))
    crop.resize((crop.width * 4, crop.height * 4), Image.NEAREST).save(path)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(REPO, "build"), help="the CMake build tree")
    parser.add_argument("--data", default=DATA, help="ITK's example data (insighttoolkit5-examples)")
    parser.add_argument("--threshold", type=float, default=100.0, help="the tool's --threshold")
    parser.add_argument("--work", help="where the runs' files go (default BUILD/benchmarks/corpus_callosum)")
    parser.add_argument("--picture", help="write the boundaries over the image to this PNG")
    parser.add_argument("--check", action="store_true", help="exit 1 unless the cells keep the model in the callosum")
    args = parser.parse_args()
    build = os.path.abspath(args.build)
    work = os.path.abspath(args.work or os.path.join(build, "benchmarks", "corpus_callosum"))
    os.makedirs(work, exist_ok=True)

    labels, seconds = {}, {}
    try:
        labels[REFERENCE], seconds[REFERENCE] = run_peer(build, args.data, work, REFERENCE, 0.02)
        labels["itk-no-shape"], seconds["itk-no-shape"] = run_peer(build, args.data, work, "itk-no-shape", 0.0)
        labels["tsurfaces"], seconds["tsurfaces"] = run_tool(build, args.data, work, "tsurfaces", args.threshold, [])
        cells_out = os.path.join(work, "tsurfaces-cells_cells.json")
        labels["tsurfaces-cells"], seconds["tsurfaces-cells"] = run_tool(
            build, args.data, work, "tsurfaces-cells", args.threshold,
            ["--cells", "--max-cells", "3", "--cell-springs", "1", "--cells-out", cells_out,
             "--overlay", os.path.join(work, "tsurfaces-cells_overlay.png")])
    except ProgramError as error:
        sys.exit(f"corpus_callosum.py: {error}")

    masks = {name: read_mask(path) for name, path in labels.items()}
    results = {name: dict(measures(mask, masks[REFERENCE]), seconds=seconds[name]) for name, mask in masks.items()}
    print(f"{'run':<16} {'area':>5} {'comp':>4} {'holes':>5} {'Dice':>6} {'dist px':>7} {'leak':>5} {'seconds':>8}")
    for name, result in results.items():
        print(f"{name:<16} {result['area']:>5} {result['components']:>4} {result['holes']:>5} {result['dice']:>6.3f} "
              f"{result['boundary_distance']:>7.2f} {result['leak']:>5} {result['seconds']:>8.3f}")
    with open(os.path.join(work, "corpus_callosum.json"), "w") as handle:
        json.dump({"threshold": args.threshold, "runs": results}, handle, indent=2)
    if args.picture:
        draw_picture(args.data, masks, args.picture)

    if args.check:
        cells, plain = results["tsurfaces-cells"], results["tsurfaces"]
        failures = []
        if cells["components"] != 1 or cells["holes"] != 0:
            failures.append(f"the cell-seeded run has {cells['components']} regions and {cells['holes']} holes")
        if cells["dice"] < 0.9:
            failures.append(f"the cell-seeded run's Dice against the shape-prior level set is {cells['dice']:.3f} < 0.9")
        if cells["leak"] > 10:
            failures.append(f"the cell-seeded run leaks {cells['leak']} pixels > 10")
        if plain["leak"] < 50:
            failures.append(f"the plain run leaks only {plain['leak']} pixels: the comparison shows nothing")
        if failures:
            sys.exit("corpus_callosum.py: " + "; ".join(failures))
        print("check passed: one region, Dice >= 0.9 against the shape-prior level set, no leak; the plain run leaks")


if __name__ == "__main__":
    main()
