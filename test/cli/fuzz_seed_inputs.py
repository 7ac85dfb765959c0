#!/usr/bin/python3
"""Deterministic mutation fuzzing of the seed files `tsurfaces segment --seeds FILE` reads (issue 20): Slicer
markups (.mrk.json, JSON), Slicer fiducial CSV (.fcsv) and plain `x,y[,z]` lines (.txt).

From valid files made here for test/Input/Disk2D.mha, writes mutated copies with a fixed seed: byte flips,
truncations, deep nesting, wrong types and counts, unknown coordinate systems, huge, NaN and infinite
coordinates, points outside the image, long lines, many points, escapes and stray bytes. Every run keeps the
contract of fuzz_contract.py (exit 0, 1 or 2; one `tsurfaces: ` line; nothing left behind). Exit status 0 when
every run keeps it.

    /usr/bin/python3 fuzz_seed_inputs.py --tool build/tools/tsurfaces/tsurfaces --image test/Input/Disk2D.mha \\
        --workdir /tmp/fuzz-seeds
"""

import argparse
import collections
import json
import os
import random
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fuzz_contract import run_and_check  # noqa: E402

# Disk2D.mha's centre in LPS (RAS flips x and y).
CENTRE_LPS = (24.0, 24.0)


def markups_json(points, system="RAS"):
    control = [{"id": str(i + 1), "label": "F-%d" % (i + 1), "position": list(p), "positionStatus": "defined"}
               for i, p in enumerate(points)]
    return json.dumps({"@schema": "markups-schema-v1.0.3.json#", "markups": [
        {"type": "Fiducial", "coordinateSystem": system, "coordinateUnits": "mm", "controlPoints": control}]},
        indent=2)


def fcsv_text(points, system="RAS"):
    header = ("# Markups fiducial file version = 4.11\n# CoordinateSystem = {}\n"
              "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n").format(system)
    rows = ["vtkMRMLMarkupsFiducialNode_{0},{1},{2},{3},0,0,0,1,1,1,0,F-{0},,".format(i, *p)
            for i, p in enumerate(points)]
    return header + "\n".join(rows) + "\n"


def valid_files():
    ras = [(-CENTRE_LPS[0], -CENTRE_LPS[1], 0.0)]
    return {
        "mrk.json": markups_json(ras),
        "fcsv": fcsv_text(ras),
        "txt": "{},{}\n".format(*CENTRE_LPS),
    }


NUMBERS = ["1e308", "-1e308", "1e999", "nan", "NaN", "inf", "-Infinity", "1e-320", "0x10", "", "-", "1e", "9" * 400,
           "null", "true", "\"24\"", "[]", "{}"]


def mutate_json(text, rng):
    choice = rng.randrange(10)
    if choice == 0:
        return "[" * rng.choice([65, 1000, 100000]) + "]" * rng.choice([0, 65])
    if choice == 1:  # a position of the wrong length or type
        return text.replace("[\n            -24.0,\n            -24.0,\n            0.0\n          ]",
                            rng.choice(["[]", "[1]", "[1, 2, 3, 4]", "\"x\"", "{}", "null", "[[1, 2, 3]]"]))
    if choice == 2:  # a number replaced
        return text.replace("-24.0", rng.choice(NUMBERS), rng.randint(1, 2))
    if choice == 3:  # an unknown or missing coordinate system
        return text.replace("\"RAS\"", rng.choice(["\"XYZ\"", "\"\"", "1", "null", "\"ras\"", "\"LPS\""]))
    if choice == 4:  # keys removed
        for key in rng.sample(["markups", "controlPoints", "position", "coordinateSystem", "type"], 2):
            text = text.replace("\"" + key + "\"", "\"" + key + "_gone\"")
        return text
    if choice == 5:  # many points, some outside the image
        points = [(rng.uniform(-100, 100), rng.uniform(-100, 100), 0.0) for _ in range(rng.choice([2, 300, 5000]))]
        return markups_json(points)
    if choice == 6:  # escapes and stray bytes inside strings
        return text.replace("F-1", rng.choice(["\\u0000", "\\uD800", "\\x", "\u00e9\u4e2d", "\\\"", "\x01"]))
    if choice == 7:  # unterminated
        return text[: rng.randrange(len(text))]
    if choice == 8:  # duplicated members and trailing garbage
        return text.replace("\"markups\"", "\"markups\": [], \"markups\"") + rng.choice(["", "}", "x", "\0"])
    return None  # byte flips


def mutate_csv(text, rng, header):
    lines = text.splitlines()
    choice = rng.randrange(8)
    if choice == 0:  # a coordinate replaced
        i = rng.randrange(len(lines))
        fields = lines[i].split(",")
        fields[rng.randrange(len(fields))] = rng.choice(NUMBERS)
        lines[i] = ",".join(fields)
    elif choice == 1:  # fields missing or added
        i = rng.randrange(len(lines))
        fields = lines[i].split(",")
        lines[i] = ",".join(fields[: rng.randrange(len(fields) + 1)] + ["7"] * rng.randint(0, 3))
    elif choice == 2 and header:  # a strange coordinate system header
        lines = [line.replace("RAS", rng.choice(["XYZ", "", "LPS", "0", "ras"])) for line in lines]
    elif choice == 3:  # one very long line
        lines.append("1," * rng.choice([1000, 200000]))
    elif choice == 4:  # points outside the image, and many of them
        lines += ["{},{}".format(rng.uniform(-1e6, 1e6), rng.uniform(-1e6, 1e6)) for _ in range(rng.randint(1, 50))]
    elif choice == 5:  # blank, comment and separator lines
        for _ in range(rng.randint(1, 5)):
            lines.insert(rng.randrange(len(lines) + 1), rng.choice(["", "#", ",", ",,,", " ", "\t", ";"]))
    elif choice == 6:  # nothing but comments
        lines = [line for line in lines if line.startswith("#")]
    else:
        return None  # byte flips
    return "\n".join(lines) + "\n"


def mutate(kind, text, rng):
    if rng.random() < 0.1:
        return b""
    if kind == "mrk.json":
        mutated = mutate_json(text, rng)
    else:
        mutated = mutate_csv(text, rng, kind == "fcsv")
    if mutated is None:
        damaged = bytearray(text.encode())
        for _ in range(rng.randint(1, 12)):
            damaged[rng.randrange(len(damaged))] = rng.randrange(256)
        return bytes(damaged)
    return mutated.encode("utf-8", "surrogatepass")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tool", required=True)
    parser.add_argument("--image", required=True, help="test/Input/Disk2D.mha")
    parser.add_argument("--workdir", required=True, help="a scratch folder (emptied)")
    parser.add_argument("--files", type=int, default=100, help="mutated files per format")
    parser.add_argument("--seed", type=int, default=23)
    parser.add_argument("--timeout", type=float, default=20.0)
    arguments = parser.parse_args()
    shutil.rmtree(arguments.workdir, ignore_errors=True)
    os.makedirs(arguments.workdir)
    out_dir = os.path.join(arguments.workdir, "out")

    def run(path):
        outputs = [os.path.join(out_dir, name) for name in ("out.vtk", "out.json")]
        return run_and_check([arguments.tool, "segment", arguments.image, "--seeds", path, "-o", outputs[0],
                              "--report", outputs[1], "--threshold", "100", "--max-deformations", "10",
                              "--threads", "1", "--quiet"], out_dir, arguments.timeout)

    problems = []
    print("{:<9} {:>6} {:>6} {:>6} {:>6} {:>10}".format("format", "files", "exit0", "exit1", "exit2", "violations"))
    for kind, text in valid_files().items():
        rng = random.Random("{}-{}".format(arguments.seed, kind))
        valid = os.path.join(arguments.workdir, "valid." + kind)
        with open(valid, "w") as out:
            out.write(text)
        outcome, detail = run(valid)
        if outcome != "exit0":
            problems.append("{}: the valid file fails: {} {}".format(valid, outcome, detail))
        counts = collections.Counter()
        for n in range(arguments.files):
            path = os.path.join(arguments.workdir, "mutated{:04d}.{}".format(n, kind))
            with open(path, "wb") as out:
                out.write(mutate(kind, text, rng))
            outcome, detail = run(path)
            counts[outcome] += 1
            if outcome.startswith("exit"):
                os.remove(path)
            else:
                problems.append("{}: {} {}".format(path, outcome, detail))
        violations = sum(v for k, v in counts.items() if not k.startswith("exit"))
        print("{:<9} {:>6} {:>6} {:>6} {:>6} {:>10}".format(kind, arguments.files, counts["exit0"], counts["exit1"],
                                                             counts["exit2"], violations))
    for problem in problems:
        print(problem)
    print("{} problems".format(len(problems)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
