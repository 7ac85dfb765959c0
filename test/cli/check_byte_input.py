#!/usr/bin/python3
"""An image of 8- or 16-bit integers kept in its type (issue 14): `tsurfaces segment` on a phantom written once as
unsigned char, short or unsigned short and once as float32 with the same values must write the same mesh and label
image, byte for byte, with force tiles (the file's type stays in memory) and with whole images (it is cast to
floats for the filters); the narrow run's memory estimate must be the smaller by about 3 (bytes) or 2 (16 bits)
bytes a voxel when tiles serve it. The 16-bit images hold a·I + b, the intensity model moved with them. Two phantoms of
TSurfacesPhantoms: the oblique, anisotropic torus (3D, rotated direction, origin) and the annulus (2D). Needs
numpy and nibabel.

    /usr/bin/python3 check_byte_input.py --tool build/tools/tsurfaces/tsurfaces \
        --phantoms build/benchmarks/TSurfacesPhantoms --workdir /tmp/bytes
"""

import json
import os
import subprocess
import sys

import nibabel as nib
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_support import phantom_arguments, phantom_check_arguments, phantom_sidecars  # noqa: E402  (beside this script)

CASES = ("Torus3DOblique", "Annulus2D")


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def segment(tool, image, arguments, workdir, name):
    mesh, label, report = (os.path.join(workdir, name + suffix) for suffix in (".vtk", ".nii", ".json"))
    command = [tool, "segment", image, "-o", mesh, "--label", label, "--report", report, "--quiet"] + arguments
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        fail(f"{' '.join(command)} exited {result.returncode}: {result.stderr.strip()}")
    with open(mesh, "rb") as a, open(label, "rb") as b, open(report) as c:
        return a.read(), b.read(), json.load(c)


def write_as(source, values, dtype, path):
    """`values` in a copy of `source`'s header (its geometry) with pixels of `dtype`, unscaled."""
    header = source.header.copy()
    header.set_data_dtype(dtype)
    image = nib.Nifti1Image(values.astype(dtype), source.affine, header)
    image.header["scl_slope"], image.header["scl_inter"] = 1.0, 0.0
    nib.save(image, path)


def main():
    args = phantom_check_arguments()
    for cases, name, sidecar in phantom_sidecars(args.phantoms, args.workdir, CASES):
        source = nib.load(os.path.join(cases, sidecar["image"]))
        original = np.asarray(source.dataobj, dtype=np.float64)
        intensity = sidecar["intensity"]
        for narrow, scale, offset, saved in ((np.uint8, 1, 0, 3), (np.int16, 5, -400, 2), (np.uint16, 5, 1000, 2)):
            limits = np.iinfo(narrow)
            values = np.clip(np.rint(scale * original + offset), limits.min, limits.max)
            images = {}
            for kind, dtype in (("narrow", narrow), ("floats", np.float32)):
                images[kind] = os.path.join(args.workdir, f"{name}_{kind}.nii")
                write_as(source, values, dtype, images[kind])
            moved = dict(sidecar, intensity=dict(intensity, mean=scale * intensity["mean"] + offset,
                                                 stddev=scale * intensity["stddev"]))
            arguments = phantom_arguments(moved)
            for forces in (["--forces", "tiles", "--normalization-margin", "16"], ["--forces", "images"], []):
                runs = {kind: segment(args.tool, image, arguments + forces, args.workdir, f"{name}_{kind}_result")
                        for kind, image in images.items()}
                what = f"{name} as {np.dtype(narrow).name} {' '.join(forces) or '(default forces)'}"
                if runs["narrow"][0] != runs["floats"][0]:
                    fail(f"{what}: the mesh differs from the float image's")
                if runs["narrow"][1] != runs["floats"][1]:
                    fail(f"{what}: the label image differs from the float image's")
                estimates = {kind: run[2]["memory"]["image_sized_mib"] for kind, run in runs.items()}
                computed_in = runs["narrow"][2]["forces"]["computed_in"]
                pixels = np.prod(values.shape)
                if computed_in == "tiles" and estimates["floats"] - estimates["narrow"] < saved * pixels / 2**20 - 1:
                    fail(f"{what}: the memory estimate {estimates} is not about {saved} bytes a voxel smaller")
                print(f"{what}: the same mesh and labels; forces in {computed_in}, image-sized MiB {estimates}")
    print("PASS")


if __name__ == "__main__":
    main()
