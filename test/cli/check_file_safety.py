#!/usr/bin/python3
"""What `tsurfaces segment` does to files other than its outputs, and to its outputs when it fails (found by an
outside robustness check, 2026-12-25).

- An output that is a named pipe (like /dev/null or /dev/stdout, a file that is not a regular one) is written
  into, never replaced by a regular file.
- An output naming another input of the run (the seed mask, the forbidden mask, a seeds file) is a usage error
  (exit 2), and that input is left as it was.
- An output in a folder that does not exist, or naming a directory, fails before the run (exit 1, one line naming
  the output) and leaves no file.
- A gzip-compressed NIfTI file cut short (inside the pixels, or only its trailer), one whose stream ends before its
  pixels do, or one with NaN or infinite float pixels is refused (exit 1); ITK 5.2's reader hands the first ones
  over with zeros for the missing pixels, and NaN pixels as 0.
- A complex NIfTI image is refused (exit 1) instead of segmenting one of its components.
- An image path (INPUT, a mask) that names a named pipe or a device is refused at once (exit 1): ITK's readers open
  a file more than once, and a pipe without a writer had blocked the tool.

    /usr/bin/python3 check_file_safety.py --tool build/tools/tsurfaces/tsurfaces --workdir /tmp/file-safety
"""

import argparse
import gzip
import json
import os
import shutil
import stat
import struct
import subprocess
import sys
import threading

import numpy as np

from check_support import FAILURES, check  # beside this script


def nifti_bytes(pixels, datatype, bitpix):
    """A single-file NIfTI-1 image of `pixels` (2D or 3D, x fastest), unit spacing, at the origin."""
    header = bytearray(348)
    struct.pack_into("<i", header, 0, 348)
    dims = [pixels.ndim] + list(pixels.shape[::-1]) + [1] * (7 - pixels.ndim)
    struct.pack_into("<8h", header, 40, *dims)
    struct.pack_into("<hh", header, 70, datatype, bitpix)
    struct.pack_into("<8f", header, 76, 1.0, *([1.0] * 7))
    struct.pack_into("<f", header, 108, 352.0)
    struct.pack_into("<f", header, 112, 1.0)
    # sform_code 1: the affine in the rows below, NIfTI's RAS for ITK's LPS identity (x and y negated).
    struct.pack_into("<h", header, 254, 1)
    struct.pack_into("<12f", header, 280, -1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 0)
    header[344:348] = b"n+1\0"
    return bytes(header) + b"\0\0\0\0" + pixels.tobytes()


def disk(size=48, radius=10.0):
    """A bright disk in noise (the noise keeps a compressed file long, so that half of it holds the header)."""
    y, x = np.mgrid[0:size, 0:size]
    noise = np.random.default_rng(7).normal(0.0, 5.0, (size, size))
    return (np.where((x - size / 2) ** 2 + (y - size / 2) ** 2 < radius**2, 200.0, 20.0) + noise).astype(np.float32)


def run(tool, arguments):
    process = subprocess.run([tool, "segment"] + arguments + ["--quiet", "--threads", "1"], capture_output=True,
                             text=True, timeout=120)
    first = process.stderr.strip().splitlines()[0] if process.stderr.strip() else ""
    return process.returncode, first


def special_output(tool, work, image, seed):
    fifo = os.path.join(work, "report.fifo")
    os.mkfifo(fifo)
    received = []
    reader = threading.Thread(target=lambda: received.append(open(fifo, "rb").read()), daemon=True)
    reader.start()
    code, _ = run(tool, [image, "--seed", seed, "--threshold", "100", "-o", os.path.join(work, "pipe.vtk"),
                         "--report", fifo])
    reader.join(timeout=10)
    if reader.is_alive():  # the tool never opened the pipe: open it here, so that the reader ends
        os.close(os.open(fifo, os.O_WRONLY | os.O_NONBLOCK))
    check(code == 0, "a run reporting into a named pipe succeeds")
    check(stat.S_ISFIFO(os.stat(fifo).st_mode), "the named pipe is still a named pipe")
    text = received[0].decode() if received else ""
    check(text.startswith("{") and json.loads(text)["dimension"] == 2, "the report came through the pipe")


def special_inputs(tool, work, seed):
    fifo = os.path.join(work, "input.fifo.nii")
    os.mkfifo(fifo)
    try:
        code, line = run(tool, [fifo, "--seed", seed, "--threshold", "100", "-o", os.path.join(work, "fifo.vtk")])
    except subprocess.TimeoutExpired:
        code, line = None, "the tool was still waiting for a writer after 120 s"
    check(code == 1 and "it is a named pipe, not an image file" in line,
          "a named pipe as INPUT is refused at once (" + str(code) + ": " + line + ")")
    code, line = run(tool, [os.path.join(work, "disk.nii"), "--seed-mask", "/dev/zero", "-o",
                            os.path.join(work, "zero.vtk"), "--threshold", "100"])
    check(code == 1 and "/dev/zero: it is a device" in line,
          "a device as the seed mask is refused (" + str(code) + ": " + line + ")")


def other_inputs(tool, work, image, seed):
    mask = os.path.join(work, "mask.nii")
    seeds = os.path.join(work, "seeds.txt")
    pixels = (disk(radius=4.0) > 100).astype(np.uint8)
    with open(mask, "wb") as out:
        out.write(nifti_bytes(pixels, 2, 8))
    with open(seeds, "w") as out:
        out.write(seed + "\n")
    before = {path: open(path, "rb").read() for path in (mask, seeds)}
    mesh = os.path.join(work, "inputs.vtk")
    cases = [
        ("--seed-mask", [image, "--seed-mask", mask, "--threshold", "100", "-o", mesh, "--label", mask]),
        ("--forbid-mask", [image, "--seed", seed, "--forbid-mask", mask, "--threshold", "100", "-o", mesh,
                           "--label", os.path.join(work, ".", "mask.nii")]),
        ("--seeds", [image, "--seeds", seeds, "--threshold", "100", "-o", mesh, "--report", seeds]),
    ]
    for flag, arguments in cases:
        code, line = run(tool, arguments)
        check(code == 2 and ("would overwrite the " + flag + " input") in line,
              "an output over the " + flag + " input is a usage error (" + str(code) + ": " + line + ")")
    check(all(open(path, "rb").read() == content for path, content in before.items()), "the inputs are unchanged")
    check(not os.path.exists(mesh), "no mesh was written")


def unwritable_outputs(tool, work, image, seed):
    out = os.path.join(work, "unwritable")
    os.makedirs(out)
    mesh = os.path.join(out, "mesh.vtk")
    base = [image, "--seed", seed, "--threshold", "100", "-o", mesh]
    code, line = run(tool, base + ["--label", os.path.join(out, "no-such-folder", "label.nii.gz")])
    check(code == 1 and "does not exist" in line and "--label" in line,
          "a label in a missing folder fails before the run (" + str(code) + ": " + line + ")")
    code, line = run(tool, base + ["--label", os.path.join(out, "label.nii.gz"), "--report", out])
    check(code == 1 and "is a directory" in line, "a report naming a directory fails (" + str(code) + ": " + line + ")")
    check(os.listdir(out) == [], "the failed runs left no file (" + ", ".join(os.listdir(out)) + ")")


def damaged_compressed_nifti(tool, work, seed):
    good = nifti_bytes(disk(), 16, 32)
    compressed = gzip.compress(good)
    files = {
        "cut inside the pixels": compressed[: len(compressed) // 2],
        "cut in the trailer": compressed[:-4],
        "a whole stream that ends before the pixels": gzip.compress(good[: 352 + 48 * 48 * 2]),
    }
    with_nan = disk()
    with_nan[3, 5] = np.nan
    with_infinity = disk()
    with_infinity[40, 2] = -np.inf
    files["a NaN pixel"] = gzip.compress(nifti_bytes(with_nan, 16, 32))
    files["an infinite float64 pixel"] = gzip.compress(nifti_bytes(with_infinity.astype(np.float64), 64, 64))
    complex_pixels = disk().astype(np.complex64) + 1j * disk(radius=5.0)
    files["complex pixels"] = gzip.compress(nifti_bytes(complex_pixels, 32, 64))
    expected = {"cut inside the pixels": "cut short", "cut in the trailer": "cut short",
                "a whole stream that ends before the pixels": "cut short", "a NaN pixel": "NaN or infinite",
                "an infinite float64 pixel": "NaN or infinite", "complex pixels": "complex pixels"}
    out = os.path.join(work, "damaged")
    os.makedirs(out)
    for number, (what, content) in enumerate(files.items()):
        path = os.path.join(work, "image%d.nii.gz" % number)
        with open(path, "wb") as stream:
            stream.write(content)
        code, line = run(tool, [path, "--seed", seed, "--threshold", "100", "-o", os.path.join(out, "mesh.vtk")])
        check(code == 1 and expected[what] in line, "a .nii.gz with " + what + " is refused (" + str(code) + ": " +
              line + ")")
    whole = os.path.join(work, "whole.nii.gz")
    with open(whole, "wb") as stream:
        stream.write(compressed)
    code, line = run(tool, [whole, "--seed", seed, "--threshold", "100", "-o", os.path.join(out, "mesh.vtk")])
    check(code == 0, "the whole .nii.gz segments (" + str(code) + ": " + line + ")")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tool", required=True)
    parser.add_argument("--workdir", required=True)
    arguments = parser.parse_args()
    work = os.path.abspath(arguments.workdir)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    image = os.path.join(work, "disk.nii")
    with open(image, "wb") as out:
        out.write(nifti_bytes(disk(), 16, 32))
    seed = "24,24"
    special_output(arguments.tool, work, image, seed)
    special_inputs(arguments.tool, work, seed)
    other_inputs(arguments.tool, work, image, seed)
    unwritable_outputs(arguments.tool, work, image, seed)
    damaged_compressed_nifti(arguments.tool, work, seed)
    if FAILURES:
        print("%d check(s) failed" % len(FAILURES))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
