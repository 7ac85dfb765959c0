#!/usr/bin/python3
"""Deterministic mutation fuzzing of the point files `tsurfaces approximate` reads (issues 17 and 20).

From the valid clouds of test/Input (a ring as .xyz and .vtk, a noisy comb and frame as .csv) and a .vtp made
here, writes mutated copies with a fixed seed: byte flips, truncations, lines of garbage, huge, tiny, NaN and
infinite coordinates, duplicated and collinear points, lines of mixed dimension, empty files, absurd VTK point
counts. Every run must end with exit code 0, 1 or 2 (never a signal, never a timeout); on 1 or 2 the last line of
stderr starts with `tsurfaces: `; on failure no output file is left behind. Exit status 0 when every run keeps
the contract.

    /usr/bin/python3 fuzz_point_inputs.py --tool build/tools/tsurfaces/tsurfaces --input test/Input --workdir /tmp/f
"""

import argparse
import os
import random
import shutil
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fuzz_contract import run_and_check  # noqa: E402


def vtp_text(points):
    body = "\n".join(f"{x} {y} 0" for x, y in points)
    return ("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\">\n<PolyData><Piece NumberOfPoints=\""
            f"{len(points)}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
            "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n"
            f"{body}\n</DataArray></Points>\n</Piece></PolyData></VTKFile>\n")


def valid_files(input_dir):
    ring = open(os.path.join(input_dir, "RingPoints2D.xyz")).read()
    points = [tuple(float(v) for v in line.split()) for line in ring.splitlines() if line.strip()]
    return {
        "xyz": ring.encode(),
        "csv": open(os.path.join(input_dir, "CombAndFrameNoisyPoints2D.csv")).read().encode(),
        "vtk": open(os.path.join(input_dir, "RingPoints2D.vtk")).read().encode(),
        "vtp": vtp_text(points).encode(),
    }


def mutate(kind, data, rng):
    text = data.decode(errors="replace")
    lines = text.splitlines()
    choice = rng.randrange(12)
    if choice == 0:  # byte flips anywhere
        damaged = bytearray(data)
        for _ in range(rng.randint(1, 20)):
            damaged[rng.randrange(len(damaged))] = rng.randrange(256)
        return bytes(damaged)
    if choice == 1:  # truncation
        return data[: rng.randrange(len(data))]
    if choice == 2:  # garbage lines
        for _ in range(rng.randint(1, 5)):
            lines.insert(rng.randrange(len(lines) + 1), rng.choice(["abc", "1 2 3 4", ",,,", "--", "1e", "0x10 2"]))
    elif choice == 3:  # huge, tiny, NaN and infinite coordinates
        for _ in range(rng.randint(1, 5)):
            i = rng.randrange(len(lines))
            lines[i] = lines[i].replace(lines[i].split(",")[0].split(" ")[0] or "0",
                                        rng.choice(["1e300", "-1e300", "1e-300", "nan", "inf", "-inf", "1e20"]), 1)
    elif choice == 4:  # every coordinate scaled hugely or tinily
        scale = rng.choice([1e12, 1e-12, 1e200])
        lines = [" ".join(str(float(v) * scale) for v in line.replace(",", " ").split()) if kind in ("xyz", "csv")
                 else line for line in lines]
    elif choice == 5:  # duplicated points
        return ("\n".join([lines[0]] * rng.randint(1, 2000)) + "\n").encode() if kind in ("xyz", "csv") else data
    elif choice == 6:  # collinear points
        return ("\n".join(f"{i} {2 * i}" for i in range(rng.randint(1, 500))) + "\n").encode()
    elif choice == 7:  # mixed dimension
        i = rng.randrange(len(lines))
        lines[i] = lines[i] + " 7"
    elif choice == 8:  # empty
        return b""
    elif choice == 9:  # absurd VTK point counts
        if kind == "vtk":
            text = text.replace("POINTS 347", rng.choice(["POINTS 99999999999", "POINTS -5", "POINTS 0", "POINTS x"]))
            return text.encode()
        if kind == "vtp":
            text = text.replace("NumberOfPoints=\"347\"", rng.choice(["NumberOfPoints=\"99999999999\"",
                                                                     "NumberOfPoints=\"-1\"", "NumberOfPoints=\"\""]))
            return text.encode()
    elif choice == 10:  # a few points only
        lines = lines[: rng.randint(0, 15)]
    else:  # a small random cloud
        return ("\n".join(f"{rng.uniform(-5, 5)} {rng.uniform(-5, 5)}" for _ in range(rng.randint(10, 60)))
                + "\n").encode()
    return ("\n".join(lines) + "\n").encode()


def run_one(tool, path, out_dir, timeout):
    """'' when the run keeps the contract (fuzz_contract.py), else what broke it."""
    outputs = [os.path.join(out_dir, name) for name in ("out.vtk", "out.json", "out.png")]
    outcome, detail = run_and_check([tool, "approximate", path, "-o", outputs[0], "--report", outputs[1],
                                     "--overlay", outputs[2], "--quiet"], out_dir, timeout)
    return "" if outcome.startswith("exit") else f"{outcome}: {detail}"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tool", required=True)
    parser.add_argument("--input", required=True, help="test/Input")
    parser.add_argument("--workdir", required=True, help="a scratch folder (emptied)")
    parser.add_argument("--files", type=int, default=40, help="mutated files per format")
    parser.add_argument("--seed", type=int, default=17)
    parser.add_argument("--timeout", type=float, default=30.0)
    parser.add_argument("--verbose", action="store_true")
    arguments = parser.parse_args()
    shutil.rmtree(arguments.workdir, ignore_errors=True)
    os.makedirs(arguments.workdir)
    rng = random.Random(arguments.seed)
    problems = []
    runs = 0
    for kind, data in valid_files(arguments.input).items():
        for n in range(arguments.files):
            path = os.path.join(arguments.workdir, f"mutated{n}.{kind}")
            with open(path, "wb") as out:
                out.write(mutate(kind, data, rng))
            began = time.time()
            problem = run_one(arguments.tool, path, os.path.join(arguments.workdir, "out"), arguments.timeout)
            if arguments.verbose:
                print(f"{kind} {n} {time.time() - began:.2f} s {problem}")
            runs += 1
            if problem:
                kept = os.path.join(arguments.workdir, f"failing{n}.{kind}")
                shutil.copy(path, kept)
                problems.append(f"{kept}: {problem}")
    for problem in problems:
        print(problem)
    print(f"{runs} runs, {len(problems)} broke the contract")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
