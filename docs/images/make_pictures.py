#!/usr/bin/python3
"""The pictures of docs/classical-model.md and docs/adaptive-statistics.md.

    /usr/bin/python3 docs/images/make_pictures.py BUILD_DIR

BUILD_DIR holds the tool (tools/tsurfaces/tsurfaces) and the GoogleTest output of
TSurfaceClassicalModel.NodesSpreadEvenlyWhileTheShapeStays2D (test/Testing/Temporary/classical_*.csv): run that
test first. Needs Debian's python3-numpy, python3-matplotlib and python3-skimage.
"""
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import skimage.io  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
build = sys.argv[1]
tool = os.path.join(build, "tools", "tsurfaces", "tsurfaces")
output = os.path.join(build, "test", "Testing", "Temporary")


def read_loops(path):
    data = np.loadtxt(path, delimiter=",", ndmin=2)
    return [data[data[:, 2] == loop, :2] for loop in np.unique(data[:, 2])]


def plot_classical(name):
    figure, axes = plt.subplots(1, 2, figsize=(8, 4.2))
    for axis, stage, title in zip(axes, ("before", "after"), ("T-snake (grid)", "classical, 200 steps")):
        for loop in read_loops(os.path.join(output, f"classical_{name}_{stage}.csv")):
            closed = np.vstack([loop, loop[:1]])
            axis.plot(closed[:, 0], closed[:, 1], "-", color="0.6", linewidth=0.8)
            axis.plot(loop[:, 0], loop[:, 1], ".", color="C3", markersize=3)
        axis.set_title(title)
        axis.set_aspect("equal")
        axis.invert_yaxis()
        axis.set_xticks([])
        axis.set_yticks([])
    figure.tight_layout()
    figure.savefig(os.path.join(here, f"classical-{name}.png"), dpi=90)
    plt.close(figure)


def ramp_phantom(path):
    """The drifting ellipse of test TSurfaceAdaptiveStatistics (spacing 1 here): inside 200 -> 120, outside
    50 -> 0 from left to right, noise 8."""
    generator = np.random.default_rng(11)
    y, x = np.mgrid[0:96, 0:128].astype(float)
    fraction = x / 127.0
    inside = ((x - 64.0) / 54.0) ** 2 + ((y - 44.0) / 22.0) ** 2 <= 1.0
    image = np.where(inside, 200.0 - 80.0 * fraction, 50.0 - 50.0 * fraction)
    image = image + generator.normal(0.0, 8.0, image.shape)
    skimage.io.imsave(path, np.clip(image, 0, 255).astype(np.uint8), check_contrast=False)


def segment_ramp():
    phantom = os.path.join(output, "ramp_phantom.png")
    ramp_phantom(phantom)
    for radius, picture in (("0", "adaptive-off.png"), ("8", "adaptive-on.png")):
        subprocess.run([tool, "segment", phantom, "-o", os.path.join(output, "ramp.vtk"), "--seed", "20,44",
                        "--seed-radius", "6", "--estimate-statistics", "--k", "2.5", "--adaptive-statistics",
                        radius, "--overlay", os.path.join(here, picture), "--quiet"], check=True)


plot_classical("Blobs")
plot_classical("ShapeWithHoles")
segment_ramp()
