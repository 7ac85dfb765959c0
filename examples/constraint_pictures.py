#!/usr/bin/env python3
"""The pictures of docs/constraints.md: each capability of issue 16 on a small noisy 2D phantom, with and without it.

    python3 examples/constraint_pictures.py [--tool build/tools/tsurfaces/tsurfaces] [--out docs/images]

Writes the phantoms (MetaImage, float) to a temporary folder, runs `tsurfaces segment ... --overlay` on them and
prints, per run, the report's contours, holes, area and models. Needs numpy.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
INTENSITY = ["--mean", "200", "--stddev", "20", "--k", "2.5"]


def write_metaimage(path, pixels, element_type="MET_FLOAT"):
    height, width = pixels.shape
    header = (
        "ObjectType = Image\nNDims = 2\n"
        f"DimSize = {width} {height}\nElementSpacing = 1 1\nOffset = 0 0\n"
        f"ElementType = {element_type}\nElementDataFile = LOCAL\n"
    )
    dtype = "<f4" if element_type == "MET_FLOAT" else "u1"
    with open(path, "wb") as handle:
        handle.write(header.encode() + np.ascontiguousarray(pixels, dtype=dtype).tobytes())


def noisy(mask, seed):
    """Inside 200, outside 50, Gaussian noise of 20 (the project's phantoms' contrast and noise)."""
    rng = np.random.default_rng(seed)
    return np.where(mask, 200.0, 50.0) + rng.normal(0.0, 20.0, mask.shape)


def disk(x, y, cx, cy, r):
    return np.hypot(x - cx, y - cy) < r


def phantoms():
    y, x = np.mgrid[0:100, 0:100]
    touching = disk(x, y, 35, 50, 18) | disk(x, y, 66, 50, 16)
    dumbbell = disk(x, y, 22, 50, 15) | disk(x, y, 78, 50, 15) | ((abs(y - 49.5) < 2.5) & (x > 22) & (x < 78))
    spring = disk(x, y, 50, 58, 22)
    y, x = np.mgrid[0:120, 0:120]
    annulus = disk(x, y, 30, 30, 20) & ~disk(x, y, 30, 30, 9)
    holed = disk(x, y, 60, 85, 25) & ~disk(x, y, 50, 85, 6) & ~disk(x, y, 72, 85, 6)
    objects = annulus | disk(x, y, 85, 30, 16) | holed
    return {"touching": touching, "dumbbell": dumbbell, "spring": spring, "objects": objects}


RUNS = [
    ("separate-off", "touching", ["--seed", "35,50", "--seed", "66,50"]),
    ("separate-on", "touching", ["--seed", "35,50", "--seed", "66,50", "--models", "separate"]),
    ("zone-off", "dumbbell", ["--seed", "22,50"]),
    ("zone-on", "dumbbell", ["--seed", "22,50", "--forbid-sphere", "50,50,4"]),
    ("spring-off", "spring", ["--seed", "50,58"]),
    ("spring-on", "spring", ["--seed", "50,58", "--spring", "50,22,1"]),
    ("grid-off", "objects", ["--seed", "30,12"]),
    ("grid-on", "objects", ["--seed-grid", "8"]),
]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tool", default=os.path.join(REPO, "build", "tools", "tsurfaces", "tsurfaces"))
    parser.add_argument("--out", default=os.path.join(REPO, "docs", "images"))
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    with tempfile.TemporaryDirectory() as work:
        images = {}
        for number, (name, mask) in enumerate(phantoms().items()):
            images[name] = os.path.join(work, name + ".mha")
            write_metaimage(images[name], noisy(mask, 11 + number))
        for run, phantom, arguments in RUNS:
            report = os.path.join(work, run + ".json")
            command = [args.tool, "segment", images[phantom], "-o", os.path.join(work, run + ".vtk"), "--report",
                       report, "--overlay", os.path.join(args.out, "constraints-" + run + ".png"), "--quiet"]
            subprocess.run(command + INTENSITY + arguments, check=True)
            with open(report) as handle:
                data = json.load(handle)
            models = [(m["identifier"], round(m["area"])) for m in data.get("models", [])]
            print(f"{run:14s} contours {data['contours']} holes {data['holes']} area {data['area']:.0f}"
                  + (f" models {models}" if models else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
