#!/usr/bin/python3
"""`tsurfaces segment --memory-limit` and the report's memory figures (issue 20).

On a 2D disk and a 3D ball made here:
1. without a limit the run succeeds and its report's `memory.estimate_mib` bounds `memory.peak_mib` (the
   process's peak resident memory) from above, by no more than a factor 2.5 (an estimate that says nothing would
   refuse runs that fit);
2. a limit below the image-sized part is refused before the image is read: exit 1, one line naming the pixels;
3. a limit above the image-sized part but below what the model grows to stops the run between deformation steps:
   exit 1, one line naming the model's nodes;
4. in both, nothing is written; a malformed limit is a usage error (exit 2).

    /usr/bin/python3 check_memory_budget.py --tool build/tools/tsurfaces/tsurfaces --workdir /tmp/memory
"""

import argparse
import json
import os
import shutil
import subprocess
import sys

import numpy as np


def write_mha(path, pixels):
    pixels = np.ascontiguousarray(pixels.astype(np.float32))
    header = ("ObjectType = Image\nNDims = {}\nBinaryData = True\nBinaryDataByteOrderMSB = False\nDimSize = {}\n"
              "ElementSpacing = {}\nElementType = MET_FLOAT\nElementDataFile = LOCAL\n").format(
        pixels.ndim, " ".join(str(n) for n in pixels.shape[::-1]), " ".join("1" for _ in pixels.shape))
    with open(path, "wb") as out:
        out.write(header.encode())
        out.write(pixels.tobytes())


def phantoms(workdir):
    rng = np.random.default_rng(5)
    y, x = np.mgrid[0:512, 0:512]
    disk = np.where((x - 256) ** 2 + (y - 256) ** 2 < 170 ** 2, 200.0, 20.0) + rng.normal(0, 5, (512, 512))
    z, y, x = np.mgrid[0:64, 0:64, 0:64]
    ball = np.where((x - 32) ** 2 + (y - 32) ** 2 + (z - 32) ** 2 < 21 ** 2, 200.0, 20.0) + rng.normal(0, 5, x.shape)
    paths = {"disk": os.path.join(workdir, "disk.mha"), "ball": os.path.join(workdir, "ball.mha")}
    write_mha(paths["disk"], disk)
    write_mha(paths["ball"], ball)
    return [(paths["disk"], "256,256"), (paths["ball"], "32,32,32")]


def run(tool, image, seed, out_dir, extra):
    shutil.rmtree(out_dir, ignore_errors=True)
    os.makedirs(out_dir)
    command = [tool, "segment", image, "-o", os.path.join(out_dir, "mesh.vtk"), "--label",
               os.path.join(out_dir, "label.nii.gz"), "--report", os.path.join(out_dir, "report.json"), "--seed",
               seed, "--mean", "200", "--stddev", "30", "--quiet"] + extra
    result = subprocess.run(command, capture_output=True, text=True, timeout=300)
    return result.returncode, result.stderr.strip().splitlines(), sorted(os.listdir(out_dir))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tool", required=True)
    parser.add_argument("--workdir", required=True, help="a scratch folder (emptied)")
    arguments = parser.parse_args()
    shutil.rmtree(arguments.workdir, ignore_errors=True)
    os.makedirs(arguments.workdir)
    out_dir = os.path.join(arguments.workdir, "out")
    problems = []

    def expect(condition, text):
        print(("ok      " if condition else "FAILED  ") + text)
        if not condition:
            problems.append(text)

    for image, seed in phantoms(arguments.workdir):
        name = os.path.basename(image)
        code, lines, files = run(arguments.tool, image, seed, out_dir, [])
        expect(code == 0, "{}: runs without a limit (exit {}, {})".format(name, code, lines[-1:]))
        if code != 0:
            continue
        with open(os.path.join(out_dir, "report.json")) as stream:
            memory = json.load(stream)["memory"]
        expect(memory["peak_mib"] <= memory["estimate_mib"] <= 2.5 * memory["peak_mib"],
               "{}: peak {} MiB <= estimate {} MiB <= 2.5 x peak (image-sized {} MiB)".format(
                   name, memory["peak_mib"], memory["estimate_mib"], memory["image_sized_mib"]))

        below_image = "{}M".format(max(1, memory["image_sized_mib"] // 2))
        code, lines, files = run(arguments.tool, image, seed, out_dir, ["--memory-limit", below_image])
        expect(code == 1 and len(lines) == 1 and "pixels of" in lines[0] and "--memory-limit allows" in lines[0]
               and not files, "{}: --memory-limit {} is refused before reading: exit {}, {}, files {}".format(
                   name, below_image, code, lines, files))

        # Between the image-sized part and the estimate: the model outgrows it.
        between = "{}M".format((memory["image_sized_mib"] + memory["estimate_mib"]) // 2)
        code, lines, files = run(arguments.tool, image, seed, out_dir, ["--memory-limit", between])
        expect(code == 1 and len(lines) == 1 and "the model has grown to" in lines[0] and not files,
               "{}: --memory-limit {} stops the growing model: exit {}, {}, files {}".format(
                   name, between, code, lines, files))

        code, lines, files = run(arguments.tool, image, seed, out_dir,
                                 ["--memory-limit", "{}M".format(2 * memory["estimate_mib"])])
        expect(code == 0, "{}: --memory-limit of twice the estimate runs (exit {})".format(name, code))

    code, lines, files = run(arguments.tool, phantoms(arguments.workdir)[0][0], "256,256", out_dir,
                             ["--memory-limit", "lots"])
    expect(code == 2 and lines and lines[0].startswith("tsurfaces: --memory-limit") and not files,
           "a malformed --memory-limit is a usage error (exit {}, {})".format(code, lines[:1]))
    print("{} problems".format(len(problems)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
