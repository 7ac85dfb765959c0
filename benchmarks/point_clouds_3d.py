#!/usr/bin/python3
"""`tsurfaces approximate` on a randomised family of 3D point clouds no one tuned it to.

Run with Debian's Python (numpy, scipy, scikit-image):

    /usr/bin/python3 benchmarks/point_clouds_3d.py [--build build] [--count 12] [--first 1] [--work DIR]
        [--clouds clean,noisy,dense] [--scale S] [--check]

Each case (seeded) is a scene of one or two objects, at least 12 units apart: a ball (radius 12-17, squashed
along a random axis by up to 0.7), a torus (radii 10-13 and 4-5.5, random axis) or a ball (radius 13-17) with a
straight tunnel (radius 3.5-4.5) through it. The truth is the scene's raster at half a unit; its iso-surface (marching cubes) is thinned to points
about one unit apart, the clean cloud; the noisy cloud keeps half of those and shifts each coordinate by up to one
unit; the dense cloud is the iso-surface's vertices themselves, unthinned (about 0.2-0.4 apart and unevenly spaced,
as the vertices of a T-surface or any other mesh are). The truth's objects and genus are the construction's (a ball 0, a torus or a tunnel 1), checked against
the iso-surface's connected pieces and Euler characteristic. --scale S multiplies every size and distance of the
scene by S, the clouds' spacing staying one unit (larger parts for the same sampling).

--check (the test TSurfacesPointCloudFamily3DKeepsTopologyAndBound): exit 1 unless every clean and dense cloud
gives the truth's objects and genus with both 95th-percentile distances within one unit.

--junctions raster runs the tool without connecting surfaces, for comparison; the last column says which
junctions each result has.

Per case and cloud: whether the tool reports the truth's objects and genus, the 95th percentile and maximum of
the distances from the result's vertices to the true surface and from the true surface to the result, and the
seconds.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from scipy import ndimage
from scipy.spatial import cKDTree
from skimage import measure

VOXEL = 0.5


def random_axis(rng):
    axis = rng.normal(size=3)
    return axis / np.linalg.norm(axis)


def object_mask(rng, kind, centre, grid, scale):
    x, y, z = (g - c for g, c in zip(grid, centre))
    axis = random_axis(rng)
    along = x * axis[0] + y * axis[1] + z * axis[2]
    radial = np.sqrt(np.maximum(x * x + y * y + z * z - along * along, 0.0))
    if kind == "ball":
        radius = scale * rng.uniform(12, 17)
        squash = rng.uniform(0.7, 1.0)
        return (radial / radius) ** 2 + (along / (radius * squash)) ** 2 <= 1.0, radius
    if kind == "torus":
        big, small = scale * rng.uniform(10, 13), scale * rng.uniform(4, 5.5)
        return (radial - big) ** 2 + along ** 2 <= small * small, big + small
    radius = scale * rng.uniform(13, 17)
    tunnel = scale * rng.uniform(3.5, 4.5)
    return (x * x + y * y + z * z <= radius * radius) & (radial > tunnel), radius


def scene(seed, scale=1.0):
    rng = np.random.default_rng(seed)
    size = 110.0 * scale
    n = int(size / VOXEL)
    coordinates = (np.arange(n) + 0.5) * VOXEL
    grid = np.meshgrid(coordinates, coordinates, coordinates, indexing="ij")
    mask = np.zeros((n, n, n), bool)
    genus = 0
    objects = rng.integers(1, 3)
    kinds = ["ball", "torus", "tunnel"]
    first = size / 2 - (22 * scale if objects == 2 else 0)
    for k in range(objects):
        centre = np.array([first + k * 46.0 * scale + scale * rng.uniform(-2, 2),
                           size / 2 + scale * rng.uniform(-4, 4), size / 2 + scale * rng.uniform(-4, 4)])
        kind = kinds[rng.integers(0, 3)]
        part, _ = object_mask(rng, kind, centre, grid, scale)
        mask |= part
        genus += 0 if kind == "ball" else 1
    return mask, objects, genus


def surface_of(mask):
    # Smoothed by a voxel first: marching cubes on a bare binary mask makes ambiguous cells at sharp rims.
    smooth = ndimage.gaussian_filter(np.pad(mask, 1).astype(np.float32), 1.0)
    vertices, faces, _, _ = measure.marching_cubes(smooth, 0.5)
    vertices = (vertices - 1 + 0.5) * VOXEL
    return vertices, faces


def topology(vertices, faces):
    """Components by union-find over the faces; genus from V - E + F, summed over the components."""
    parent = np.arange(len(vertices))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for a, b, c in faces:
        for u, v in ((a, b), (b, c)):
            ru, rv = find(u), find(v)
            if ru != rv:
                parent[max(ru, rv)] = min(ru, rv)
    roots = np.array([find(i) for i in range(len(vertices))])
    edges = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), axis=1)
    edges = np.unique(edges, axis=0)
    components = len(np.unique(roots))
    euler = len(np.unique(faces)) - len(edges) + len(faces)
    return components, (2 * components - euler) // 2


def thin(points, spacing, rng):
    order = rng.permutation(len(points))
    kept = []
    occupied = {}
    for i in order:
        key = tuple(np.floor(points[i] / spacing).astype(int))
        if key not in occupied:
            occupied[key] = True
            kept.append(points[i])
    return np.array(kept)


# The report's "junctions", short: Bezier connecting surfaces or the raster composition.
JOINS = {"connecting surfaces": "bezier", "raster": "raster"}


def read_vtk_points(path):
    words = open(path).read().split()
    start = words.index("POINTS")
    count = int(words[start + 1])
    return np.array(words[start + 3:start + 3 + 3 * count], float).reshape(-1, 3)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default="build")
    parser.add_argument("--count", type=int, default=12)
    parser.add_argument("--first", type=int, default=1)
    parser.add_argument("--work", default=None)
    parser.add_argument("--clouds", default="clean,noisy", help="a comma list of clean, noisy, dense")
    parser.add_argument("--scale", type=float, default=1.0)
    parser.add_argument("--check", action="store_true")
    parser.add_argument("--junctions", default="bezier", choices=["bezier", "raster"],
                        help="the tool's --junctions (default bezier)")
    arguments = parser.parse_args()
    tool = os.path.join(arguments.build, "tools", "tsurfaces", "tsurfaces")
    work = arguments.work or tempfile.mkdtemp(prefix="tsurfaces-point-clouds-3d-")
    os.makedirs(work, exist_ok=True)
    print(f"{'case':>5} {'cloud':>6} {'points':>7} {'truth':>7} {'found':>7} {'res>tru p95/max':>16} "
          f"{'tru>res p95/max':>16} {'s':>6} join")
    kinds = arguments.clouds.split(",")
    totals = {name: [0, 0] for name in kinds}
    failures = []
    for seed in range(arguments.first, arguments.first + arguments.count):
        mask, objects, genus = scene(seed, arguments.scale)
        vertices, faces = surface_of(mask)
        if topology(vertices, faces) != (objects, genus):
            print(f"{seed:>5} the truth's iso-surface has {topology(vertices, faces)}, not {(objects, genus)}")
        rng = np.random.default_rng(2000 + seed)
        clean = thin(vertices, 1.0, rng)
        keep = clean[rng.uniform(size=len(clean)) < 0.5]
        noisy = keep + rng.uniform(-1, 1, keep.shape)
        truth = cKDTree(vertices)
        clouds = {"clean": clean, "noisy": noisy, "dense": vertices}
        for name, cloud in ((name, clouds[name]) for name in kinds):
            points = os.path.join(work, f"case{seed}-{name}.xyz")
            np.savetxt(points, cloud, fmt="%.4f")
            mesh = os.path.join(work, f"case{seed}-{name}.vtk")
            report = os.path.join(work, f"case{seed}-{name}.json")
            run = subprocess.run([tool, "approximate", points, "-o", mesh, "--report", report, "--quiet",
                                  "--junctions", arguments.junctions], capture_output=True, text=True)
            totals[name][1] += 1
            if run.returncode != 0:
                print(f"{seed:>5} {name:>6} {len(cloud):>7} {objects:>3},{genus:<3} failed: {run.stderr.strip()}")
                failures.append((seed, name))
                continue
            result = json.load(open(report))
            samples = read_vtk_points(mesh)
            forward = truth.query(samples)[0]
            backward = cKDTree(samples).query(vertices)[0]
            right = result["components"] == objects and result["genus"] == genus
            totals[name][0] += right
            if name != "noisy" and not (right and np.percentile(forward, 95) <= 1.0 and
                                        np.percentile(backward, 95) <= 1.0):
                failures.append((seed, name))
            print(f"{seed:>5} {name:>6} {len(cloud):>7} {objects:>3},{genus:<3} {result['components']:>3},"
                  f"{result['genus']:<3} {np.percentile(forward, 95):7.2f}/{forward.max():<7.2f} "
                  f"{np.percentile(backward, 95):7.2f}/{backward.max():<7.2f} {result['seconds']['total']:6.2f}"
                  f" {JOINS.get(result.get('junctions'), '?')}{'' if right else '  TOPOLOGY'}")
    for name, (right, count) in totals.items():
        print(f"{name}: {right} of {count} with the truth's objects and genus")
    if arguments.check and failures:
        print(f"check failed: {failures} lose the topology or the one-unit bound")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
