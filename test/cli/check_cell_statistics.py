#!/usr/bin/python3
"""`tsurfaces segment --cells --cell-statistics adapt` on a vessel whose brightness drifts (thesis 7.2.2, issue 15).

Writes a Y of tubes 9 wide (a trunk and two branches, 200 x 160 pixels, spacing 1) whose brightness falls from 200
at the trunk's start to 100 at the branches' ends (background 40, blur 1, noise 8), seeds it at the bright end with
the statistics of the bright end (--mean 200 --stddev 10 --k 2.5: 175 to 225), and runs the tool with cells that
inherit the model and with cells that adapt it. The adapting run must cover the vessel (Dice >= 0.9), with more
than three cells whose `intensity_mean` (report) falls from the seed's 200 along the chain; the inheriting run
must stop in the bright part (Dice < 0.5). Needs only the standard library.

    /usr/bin/python3 check_cell_statistics.py --tool build/tools/tsurfaces/tsurfaces --workdir /tmp/cells
"""

import argparse
import json
import math
import os
import random
import struct
import subprocess
import sys

WIDTH, HEIGHT = 200, 160


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def distance_to_segment(x, y, start, end):
    dx, dy = end[0] - start[0], end[1] - start[1]
    t = max(0.0, min(1.0, ((x - start[0]) * dx + (y - start[1]) * dy) / (dx * dx + dy * dy)))
    return math.hypot(x - start[0] - t * dx, y - start[1] - t * dy)


def vessel():
    """The truth (a list of rows of 0/1) and the image (rows of floats), blurred by a 3 x 3 binomial kernel."""
    segments = [((20, 80), (90, 80)), ((90, 80), (170, 30)), ((90, 80), (170, 130))]
    truth = [[1 if min(distance_to_segment(x, y, a, b) for a, b in segments) <= 4.5 else 0 for x in range(WIDTH)]
             for y in range(HEIGHT)]
    sharp = [[(200.0 - 100.0 * (x - 20) / 150.0) if truth[y][x] else 40.0 for x in range(WIDTH)]
             for y in range(HEIGHT)]
    kernel = [1.0, 2.0, 1.0]
    rng = random.Random(3)
    image = []
    for y in range(HEIGHT):
        row = []
        for x in range(WIDTH):
            total = weight = 0.0
            for j, wy in zip((-1, 0, 1), kernel):
                for i, wx in zip((-1, 0, 1), kernel):
                    if 0 <= x + i < WIDTH and 0 <= y + j < HEIGHT:
                        total += wx * wy * sharp[y + j][x + i]
                        weight += wx * wy
            row.append(total / weight + rng.gauss(0.0, 8.0))
        image.append(row)
    return truth, image


def write_metaimage(path, image):
    header = ("ObjectType = Image\nNDims = 2\nBinaryData = True\nBinaryDataByteOrderMSB = False\nOffset = 0 0\n"
              f"ElementSpacing = 1 1\nDimSize = {WIDTH} {HEIGHT}\nElementType = MET_FLOAT\nElementDataFile = LOCAL\n")
    with open(path, "wb") as handle:
        handle.write(header.encode())
        for row in image:
            handle.write(struct.pack("<%df" % WIDTH, *row))


def read_label(path):
    """The tool's uncompressed NIfTI label (.nii, unsigned char) as rows of 0/1: the data start at vox_offset."""
    with open(path, "rb") as handle:
        data = handle.read()
    offset = int(struct.unpack("<f", data[108:112])[0])
    body = data[offset:offset + WIDTH * HEIGHT]
    if len(body) != WIDTH * HEIGHT:
        fail(f"{path}: {len(body)} label bytes, not {WIDTH * HEIGHT}")
    return [[1 if body[y * WIDTH + x] else 0 for x in range(WIDTH)] for y in range(HEIGHT)]


def dice(a, b):
    both = sum(p and q for ra, rb in zip(a, b) for p, q in zip(ra, rb))
    return 2.0 * both / (sum(map(sum, a)) + sum(map(sum, b)))


def run(tool, image, workdir, name, extra):
    label = os.path.join(workdir, name + ".nii")
    report = os.path.join(workdir, name + ".json")
    command = [tool, "segment", image, "-o", os.path.join(workdir, name + ".vtk"), "--label", label,
               "--report", report, "--seed", "25,80", "--mean", "200", "--stddev", "10", "--k", "2.5",
               "--cells", "--quiet"] + extra
    done = subprocess.run(command, capture_output=True, text=True, timeout=300)
    if done.returncode != 0:
        fail(f"{name} exits {done.returncode}: {done.stderr.strip()}")
    with open(report) as handle:
        return read_label(label), json.load(handle)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tool", required=True)
    parser.add_argument("--workdir", required=True)
    args = parser.parse_args()
    os.makedirs(args.workdir, exist_ok=True)
    truth, image = vessel()
    path = os.path.join(args.workdir, "vessel.mha")
    write_metaimage(path, image)
    inherited, _ = run(args.tool, path, args.workdir, "inherit", [])
    adapted, report = run(args.tool, path, args.workdir, "adapt", ["--cell-statistics", "adapt"])
    inherited_dice, adapted_dice = dice(inherited, truth), dice(adapted, truth)
    means = [cell.get("intensity_mean") for cell in report["cells"]]
    print(f"Dice: inherited {inherited_dice:.3f}, adapted {adapted_dice:.3f}; cell means {means}")
    if inherited_dice >= 0.5:
        fail(f"the inheriting run reaches Dice {inherited_dice:.3f}: the vessel does not drift enough to test")
    if adapted_dice < 0.9:
        fail(f"the adapting run's Dice is {adapted_dice:.3f} < 0.9")
    if len(means) <= 3 or None in means or means[0] != 200 or min(means[1:]) >= 200:
        fail(f"the cells' intensity means {means} do not adapt along the chain")
    print("ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
