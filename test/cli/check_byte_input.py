#!/usr/bin/python3
"""An image of bytes kept as bytes (issue 14): `tsurfaces segment` on a phantom written once as unsigned char and
once as float32 with the same values must write the same mesh and label image, byte for byte, with force tiles
(the byte file stays bytes in memory) and with whole images (it is cast to floats for the filters); the byte run's
memory estimate must be the smaller by about three bytes a voxel when tiles serve it. Two phantoms of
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
        values = np.clip(np.rint(np.asarray(source.dataobj, dtype=np.float64)), 0, 255)
        images = {}
        for kind, dtype in (("bytes", np.uint8), ("floats", np.float32)):
            images[kind] = os.path.join(args.workdir, f"{name}_{kind}.nii")
            write_as(source, values, dtype, images[kind])
        arguments = phantom_arguments(sidecar)
        for forces in (["--forces", "tiles", "--normalization-margin", "16"], ["--forces", "images"], []):
            runs = {kind: segment(args.tool, image, arguments + forces, args.workdir, f"{name}_{kind}_result")
                    for kind, image in images.items()}
            what = f"{name} {' '.join(forces) or '(default forces)'}"
            if runs["bytes"][0] != runs["floats"][0]:
                fail(f"{what}: the byte image's mesh differs from the float image's")
            if runs["bytes"][1] != runs["floats"][1]:
                fail(f"{what}: the byte image's label image differs from the float image's")
            estimates = {kind: run[2]["memory"]["image_sized_mib"] for kind, run in runs.items()}
            computed_in = runs["bytes"][2]["forces"]["computed_in"]
            pixels = np.prod(values.shape)
            if computed_in == "tiles" and estimates["floats"] - estimates["bytes"] < 3 * pixels / 2**20 - 1:
                fail(f"{what}: the byte run's memory estimate {estimates} is not about 3 bytes a voxel smaller")
            print(f"{what}: the same mesh and labels; forces in {computed_in}, image-sized MiB {estimates}")
    print("PASS")


if __name__ == "__main__":
    main()
