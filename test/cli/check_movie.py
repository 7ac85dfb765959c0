#!/usr/bin/env python3
"""`segment --movie DIR`: the evolution's frames (issue 18, item 2).

    check_movie.py --tool build/tools/tsurfaces/tsurfaces --disk test/Input/Disk2D.mha --workdir DIR

On the 2D disk: frames every 2 deformation steps, numbered from frame_00000.png, all of one size; the last frame is
the final model, so it equals the --overlay picture byte for byte, and the first differs from it (the model grew).
A run that fails after the frames were written (an output mesh of an unknown format) leaves neither frames nor the
folder; a folder that holds something is a usage error; examples/make_movie.py makes a GIF of the frames.
"""
import argparse
import os
import subprocess
import sys

from check_support import FAILURES, check  # noqa: E402  (beside this script)


def run(arguments):
    return subprocess.run(arguments, capture_output=True, text=True, timeout=300)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--tool", required=True)
    parser.add_argument("--disk", required=True)
    parser.add_argument("--workdir", required=True)
    arguments = parser.parse_args()
    work = arguments.workdir
    os.makedirs(work, exist_ok=True)
    frames = os.path.join(work, "frames")
    overlay = os.path.join(work, "overlay.png")
    for leftover in (frames,):
        if os.path.isdir(leftover):
            for name in os.listdir(leftover):
                os.remove(os.path.join(leftover, name))
            os.rmdir(leftover)
    common = [arguments.disk, "--threshold", "100", "--seed", "24,24", "-q"]
    result = run([arguments.tool, "segment", *common, "-o", os.path.join(work, "disk.vtk"), "--overlay", overlay,
                  "--movie", frames])
    check(result.returncode == 0, f"segment --movie exited {result.returncode}: {result.stderr.strip()}")
    names = sorted(os.listdir(frames)) if os.path.isdir(frames) else []
    check(len(names) >= 3, f"only {len(names)} frames")
    check(names == [f"frame_{i:05d}.png" for i in range(len(names))], f"frames not numbered from 0: {names[:3]}")
    if names:
        pictures = [open(os.path.join(frames, name), "rb").read() for name in names]
        sizes = {picture[16:24] for picture in pictures}
        check(len(sizes) == 1, "the frames differ in size")
        check(pictures[-1] == open(overlay, "rb").read(), "the last frame is not the --overlay picture")
        check(pictures[0] != pictures[-1], "the first frame is the last: the model did not grow")
    movie = os.path.join(work, "disk.gif")
    maker = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "make_movie.py")
    made = run([sys.executable, maker, frames, movie])
    check(made.returncode == 0 and os.path.getsize(movie) > 0, f"make_movie.py: {made.stderr.strip()}")
    # Refused up front: a folder that holds something.
    result = run([arguments.tool, "segment", *common, "-o", os.path.join(work, "again.vtk"), "--movie", frames])
    check(result.returncode == 2 and "new or empty directory" in result.stderr, "--movie into a full folder: " +
          result.stderr.strip())
    # A failure after the frames: none left, nor the folder the run made.
    failed = os.path.join(work, "failed_frames")
    result = run([arguments.tool, "segment", *common, "-o", os.path.join(work, "disk.unknown"), "--movie", failed])
    check(result.returncode == 1, f"an unknown mesh format exited {result.returncode}")
    check(not os.path.exists(failed), "a failed run left its frames")
    if FAILURES:
        print(f"{len(FAILURES)} check(s) failed")
        return 1
    print(f"OK: {len(names)} frames, the last one the overlay; a failed run leaves none")
    return 0


if __name__ == "__main__":
    sys.exit(main())
