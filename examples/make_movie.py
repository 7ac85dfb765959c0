#!/usr/bin/env python3
"""An animated GIF of an evolution's frames, with Pillow (Debian's python3-pil).

    make_movie.py FRAMES_DIRECTORY MOVIE.gif [--milliseconds 80]

FRAMES_DIRECTORY holds PNG frames named so that their names sort in time order (TSurfacesEvolveExample writes
tsnake_frames/frame_NNN.png). The last frame is held for a second.
"""
import argparse
import glob
import os
import sys

try:
    from PIL import Image
except ImportError:
    print("make_movie.py: Pillow is missing (Debian: python3-pil)", file=sys.stderr)
    sys.exit(1)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("frames")
    parser.add_argument("movie")
    parser.add_argument("--milliseconds", type=int, default=80, help="time a frame is shown")
    arguments = parser.parse_args()
    names = sorted(glob.glob(os.path.join(arguments.frames, "*.png")))
    if not names:
        print(f"make_movie.py: no PNG frames in {arguments.frames}", file=sys.stderr)
        return 1
    # A shared palette from the first frame keeps the colours steady from frame to frame.
    frames = [Image.open(name).convert("RGB") for name in names]
    palette = frames[0].quantize(colors=64)
    frames = [frame.quantize(palette=palette, dither=Image.Dither.NONE) for frame in frames]
    durations = [arguments.milliseconds] * (len(frames) - 1) + [1000]
    frames[0].save(arguments.movie, save_all=True, append_images=frames[1:], duration=durations, loop=0)
    print(f"wrote {arguments.movie}: {len(frames)} frames")
    return 0


if __name__ == "__main__":
    sys.exit(main())
