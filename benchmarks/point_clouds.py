#!/usr/bin/python3
"""`tsurfaces approximate` on a randomised family of 2D point clouds no one tuned it to.

Run with Debian's Python (numpy, scipy, scikit-image):

    /usr/bin/python3 benchmarks/point_clouds.py [--build build] [--count 20] [--first 1] [--work DIR] [--check]

Each case (seeded, reproducible) is a scene of one to three objects, 8-30 units apart, each a smooth random blob
(radius 25-45) with up to two holes and up to two slots cut in from its outline (8-16 wide, 15-35 deep). Walls,
gaps and slots are at least 8 units wide. The truth is the scene's raster at a quarter unit; its boundary,
traced by marching squares, is sampled one unit apart as the clean cloud, and the noisy cloud keeps half of
those points and shifts each coordinate by up to 3 units (Liao and Medioni's Fig. 19).

Per case and cloud: whether the tool reports the truth's objects and holes, the 95th percentile and maximum of
the distances from the result to the true boundary and from the true boundary to the result, and the seconds.
The paper's bound is one unit for clean clouds and half the jitter plus one (2.5) for noisy ones.

--check (the test TSurfacesPointCloudFamilyKeepsTopologyAndBound): exit 1 unless every clean cloud gives the
truth's objects and holes with both 95th percentiles within one unit.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from scipy import ndimage
from skimage import measure

PIXEL = 0.25


def blob(rng, centre, radius, grid):
    """A smooth star-shaped blob: r(theta) = R (1 + sum a_k cos(k theta + phi_k))."""
    x, y = grid
    theta = np.arctan2(y - centre[1], x - centre[0])
    r = np.hypot(x - centre[0], y - centre[1])
    profile = np.ones_like(theta)
    for k in range(2, 5):
        profile += rng.uniform(0.0, 0.12) * np.cos(k * theta + rng.uniform(0, 2 * np.pi))
    return r <= radius * profile, profile


def scene(seed):
    rng = np.random.default_rng(seed)
    size = 260.0
    n = int(size / PIXEL)
    coordinates = (np.arange(n) + 0.5) * PIXEL
    x, y = np.meshgrid(coordinates, coordinates)
    mask = np.zeros((n, n), bool)
    objects = rng.integers(1, 4)
    placed = []
    for _ in range(objects):
        for _attempt in range(200):
            radius = rng.uniform(25, 45)
            centre = rng.uniform(radius * 1.2 + 5, size - radius * 1.2 - 5, 2)
            gap = rng.uniform(8, 30)
            if all(np.hypot(*(centre - c)) > radius * 1.25 + r * 1.25 + gap for c, r in placed):
                break
        else:
            continue
        shape, _ = blob(rng, centre, radius, (x, y))
        # Holes: circles well inside, at least 8 units from the outline and from each other.
        holes = []
        for _hole in range(rng.integers(0, 3)):
            hole_radius = rng.uniform(5, 10)
            offset = rng.uniform(0, radius * 0.85 - hole_radius - 8)
            angle = rng.uniform(0, 2 * np.pi)
            hole_centre = centre + offset * np.array([np.cos(angle), np.sin(angle)])
            if all(np.hypot(*(hole_centre - hc)) > hole_radius + hr + 8 for hc, hr in holes):
                holes.append((hole_centre, hole_radius))
                shape &= np.hypot(x - hole_centre[0], y - hole_centre[1]) > hole_radius
        # Slots: rectangles from outside the outline toward the centre, away from the holes.
        for _slot in range(rng.integers(0, 3)):
            width = rng.uniform(8, 16)
            depth = rng.uniform(15, 35)
            angle = rng.uniform(0, 2 * np.pi)
            direction = np.array([np.cos(angle), np.sin(angle)])
            normal = np.array([-direction[1], direction[0]])
            along = (x - centre[0]) * direction[0] + (y - centre[1]) * direction[1]
            across = (x - centre[0]) * normal[0] + (y - centre[1]) * normal[1]
            inner = radius * 0.8 - depth
            if any(abs(np.dot(hc - centre, normal)) < width / 2 + hr + 8 and np.dot(hc - centre, direction) >
                   inner - hr - 8 for hc, hr in holes):
                continue
            shape &= ~((along > inner) & (np.abs(across) < width / 2))
        # Keep the largest piece (a slot may cut a sliver off) and drop walls thinner than 8 units.
        shape = ndimage.binary_opening(shape, iterations=int(4 / PIXEL))
        labels, count = ndimage.label(shape)
        if count == 0:
            continue
        largest = np.argmax(ndimage.sum(shape, labels, range(1, count + 1))) + 1
        mask |= labels == largest
        placed.append((centre, radius))
    return mask


def topology(mask):
    objects = ndimage.label(mask, structure=np.ones((3, 3)))[1]
    background = ndimage.label(~np.pad(mask, 1))[1]
    return objects, background - 1


def boundary_samples(mask, spacing):
    points = []
    for contour in measure.find_contours(np.pad(mask, 1).astype(float), 0.5):
        contour = (contour - 1 + 0.5) * PIXEL  # rows, columns to units
        xy = contour[:, ::-1]
        steps = np.hypot(*np.diff(xy, axis=0).T)
        arc = np.concatenate([[0], np.cumsum(steps)])
        wanted = np.arange(0, arc[-1], spacing)
        points.append(np.stack([np.interp(wanted, arc, xy[:, 0]), np.interp(wanted, arc, xy[:, 1])], 1))
    return np.concatenate(points)


def read_vtk_points(path):
    """The points of the tool's legacy ASCII .vtk file (its own writer: POINTS n double, then x y z a line)."""
    lines = open(path).read().splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("POINTS "))
    count = int(lines[start].split()[1])
    return np.array(" ".join(lines[start + 1 : start + 1 + count]).split(), float).reshape(-1, 3)[:, :2]


def nearest_distances(from_points, to_points):
    from scipy.spatial import cKDTree
    return cKDTree(to_points).query(from_points)[0]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default="build")
    parser.add_argument("--count", type=int, default=20)
    parser.add_argument("--first", type=int, default=1)
    parser.add_argument("--work", default=None)
    parser.add_argument("--check", action="store_true")
    arguments = parser.parse_args()
    clean_failures = []
    tool = os.path.join(arguments.build, "tools", "tsurfaces", "tsurfaces")
    work = arguments.work or tempfile.mkdtemp(prefix="tsurfaces-point-clouds-")
    os.makedirs(work, exist_ok=True)
    print(f"{'case':>5} {'cloud':>6} {'truth':>7} {'found':>7} {'res>tru p95/max':>16} {'tru>res p95/max':>16} {'s':>6}")
    totals = {"clean": [0, 0], "noisy": [0, 0]}
    for seed in range(arguments.first, arguments.first + arguments.count):
        mask = scene(seed)
        objects, holes = topology(mask)
        truth = boundary_samples(mask, 0.25)
        clean = boundary_samples(mask, 1.0)
        rng = np.random.default_rng(1000 + seed)
        keep = clean[rng.uniform(size=len(clean)) < 0.5]
        noisy = keep + rng.uniform(-3, 3, keep.shape)
        for name, cloud, bound in (("clean", clean, 1.0), ("noisy", noisy, 2.5)):
            points = os.path.join(work, f"case{seed}-{name}.xyz")
            np.savetxt(points, cloud, fmt="%.4f")
            mesh = os.path.join(work, f"case{seed}-{name}.vtk")
            report = os.path.join(work, f"case{seed}-{name}.json")
            run = subprocess.run([tool, "approximate", points, "-o", mesh, "--report", report, "--quiet"],
                                 capture_output=True, text=True)
            totals[name][1] += 1
            if run.returncode != 0:
                print(f"{seed:>5} {name:>6} {objects:>3},{holes:<3} failed: {run.stderr.strip()}")
                if name == "clean":
                    clean_failures.append(seed)
                continue
            result = json.load(open(report))
            samples = read_vtk_points(mesh)
            forward = nearest_distances(samples, truth)
            backward = nearest_distances(truth, samples)
            right = result["components"] == objects and result["holes"] == holes
            totals[name][0] += right
            if name == "clean" and not (right and np.percentile(forward, 95) <= bound and
                                        np.percentile(backward, 95) <= bound):
                clean_failures.append(seed)
            print(f"{seed:>5} {name:>6} {objects:>3},{holes:<3} {result['components']:>3},{result['holes']:<3} "
                  f"{np.percentile(forward, 95):7.2f}/{forward.max():<7.2f} "
                  f"{np.percentile(backward, 95):7.2f}/{backward.max():<7.2f} {result['seconds']['total']:6.2f}"
                  f"{'' if right else '  TOPOLOGY'}")
    for name, (right, count) in totals.items():
        print(f"{name}: {right} of {count} with the truth's objects and holes")
    if arguments.check and clean_failures:
        print(f"check failed: clean cases {clean_failures} lose the topology or the one-unit bound")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
