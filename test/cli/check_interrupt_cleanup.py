#!/usr/bin/python3
"""A run of `tsurfaces segment` interrupted by SIGINT, SIGTERM or SIGHUP leaves none of its files (issue 20).

On a 3D ball made here, with four outputs (mesh, label image, overlay, report), the tool is interrupted
(a) at spread times during the run, and (b) as soon as one of its temporary files appears in the output folder,
i.e. while it writes. Each interrupted run must end by the signal (as a shell expects: 128 + the signal) and leave
the output folder empty; a run the signal came too late for (after its last output was renamed into place, which
a loaded machine can make happen) must hold all four outputs and no temporary.
At least one run of (b) must have been caught while writing, or the test proves nothing and fails.

    /usr/bin/python3 check_interrupt_cleanup.py --tool build/tools/tsurfaces/tsurfaces --workdir /tmp/interrupt
"""

import argparse
import os
import shutil
import signal
import subprocess
import sys
import time

import numpy as np

OUTPUTS = ("mesh.vtk", "label.nii.gz", "overlay.png", "report.json")


def write_ball(path, size=72):
    z, y, x = np.mgrid[0:size, 0:size, 0:size]
    c = size / 2
    pixels = np.where((x - c) ** 2 + (y - c) ** 2 + (z - c) ** 2 < (size / 3) ** 2, 200.0, 20.0).astype(np.float32)
    header = ("ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
              "DimSize = {0} {0} {0}\nElementSpacing = 1 1 1\nElementType = MET_FLOAT\nElementDataFile = LOCAL\n"
              ).format(size)
    with open(path, "wb") as out:
        out.write(header.encode())
        out.write(pixels.tobytes())
    return "{0},{0},{0}".format(size // 2)


def start(tool, image, seed, out_dir):
    shutil.rmtree(out_dir, ignore_errors=True)
    os.makedirs(out_dir)
    names = [os.path.join(out_dir, name) for name in OUTPUTS]
    return subprocess.Popen([tool, "segment", image, "-o", names[0], "--label", names[1], "--overlay", names[2],
                             "--report", names[3], "--seed", seed, "--threshold", "100", "--quiet"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


def outcome(process, out_dir, sent):
    """'' when the run kept the contract, else what went wrong."""
    try:
        process.wait(timeout=120)
    except subprocess.TimeoutExpired:
        process.kill()
        return "no end 120 s after the signal"
    left = sorted(os.listdir(out_dir))
    if process.returncode == -sent:
        # Empty, or every output in place: a signal after the last rename ends a run whose outputs are whole.
        if not left or left == sorted(OUTPUTS):
            return ""
        return "interrupted by {} but left {}".format(signal.Signals(sent).name, left)
    if process.returncode == 0:
        return "" if left == sorted(OUTPUTS) else "finished but the folder holds {}".format(left)
    return "exit {} after {}: {}".format(process.returncode, signal.Signals(sent).name,
                                          process.stderr.read().decode(errors="replace")[-200:])


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tool", required=True)
    parser.add_argument("--workdir", required=True, help="a scratch folder (emptied)")
    parser.add_argument("--attempts", type=int, default=6, help="runs interrupted while writing")
    arguments = parser.parse_args()
    shutil.rmtree(arguments.workdir, ignore_errors=True)
    os.makedirs(arguments.workdir)
    image = os.path.join(arguments.workdir, "ball.mha")
    seed = write_ball(image)
    out_dir = os.path.join(arguments.workdir, "out")
    signals = [signal.SIGINT, signal.SIGTERM, signal.SIGHUP]
    problems = []

    began = time.time()
    process = start(arguments.tool, image, seed, out_dir)
    problem = outcome(process, out_dir, signal.SIGINT)
    whole = time.time() - began
    print("uninterrupted run: {:.2f} s {}".format(whole, problem or "ok"))
    if problem:
        problems.append("uninterrupted: " + problem)

    for n, fraction in enumerate((0.05, 0.2, 0.4, 0.6, 0.8, 0.95)):
        sent = signals[n % len(signals)]
        process = start(arguments.tool, image, seed, out_dir)
        time.sleep(fraction * whole)
        process.send_signal(sent)
        problem = outcome(process, out_dir, sent)
        print("{} at {:.0%} of the run: exit {} {}".format(signal.Signals(sent).name, fraction, process.returncode,
                                                           problem or "ok"))
        if problem:
            problems.append(problem)

    caught = 0
    for n in range(arguments.attempts):
        sent = signals[n % len(signals)]
        process = start(arguments.tool, image, seed, out_dir)
        writing = False
        while process.poll() is None and not writing:
            writing = any(name.startswith(".tsurfaces-") for name in os.listdir(out_dir))
        if writing:
            process.send_signal(sent)
        problem = outcome(process, out_dir, sent)
        caught += writing and process.returncode == -sent and not os.listdir(out_dir)
        print("{} while writing: {} exit {} {}".format(signal.Signals(sent).name, "caught" if writing else "missed",
                                                        process.returncode, problem or "ok"))
        if problem:
            problems.append(problem)
    if caught == 0:
        problems.append("no run was interrupted while writing its outputs")
    for problem in problems:
        print("FAILED  " + problem)
    print("{} problems, {} of {} runs interrupted while writing".format(len(problems), caught, arguments.attempts))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
