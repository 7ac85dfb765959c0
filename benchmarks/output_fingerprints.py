#!/usr/bin/env python3
"""Fingerprints of the tool's outputs on the regression cases, for refactorings that must not change them.

    python3 benchmarks/output_fingerprints.py [--build build] [--work DIR] [--tool PATH] > fingerprints.txt

Runs `tsurfaces segment` with default weights on the phantom cases (written by TSurfacesPhantoms: every 2D and
3D phantom and the oblique 3D one) and on ITK's example data (the white matter, ventricle and rat lung slices,
the T1 volume grown from a seed and shrink-wrapped), and prints one line per case: its name and the SHA-256 of
the mesh (.vtk) and of the label image (.mha, uncompressed); with --reports also of the report without its timings. Two builds whose lines are equal produced the same
bytes. The phantoms are written once per --work directory and reused, so pass the same --work to compare two
builds. Needs only the standard library (no numpy).
"""

import argparse
import hashlib
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
ITK_DATA = "/usr/share/doc/insighttoolkit5-examples/examples/Data"


def real_cases():
    brain = os.path.join(ITK_DATA, "BrainProtonDensitySlice.png")
    t1 = os.path.join(ITK_DATA, "KmeansTest_T1UCharRaw.nii.gz")
    lung = os.path.join(ITK_DATA, "RatLungSlice1.mha")
    return [
        ("BrainWhiteMatter2D", brain, ["--seed", "60,116", "--mean", "165", "--stddev", "5", "--k", "3"]),
        ("BrainVentricle2D", brain, ["--seed", "81,112", "--mean", "230", "--stddev", "10", "--k", "2"]),
        ("RatLungBody2D", lung, ["--shrink", "--threshold", "30"]),
        ("T1WhiteMatter3D", t1, ["--seed", "90,197,122", "--mean", "108", "--stddev", "6", "--k", "2"]),
        ("T1ShrinkWrap3D", t1, ["--shrink", "--threshold", "40"]),
    ]


def phantom_cases(build, work):
    program = os.path.join(build, "benchmarks", "TSurfacesPhantoms")
    casedir = os.path.join(work, "cases")
    listing = os.path.join(casedir, "cases.json")
    if not os.path.exists(listing):
        # Written once per work directory, so that two builds are compared on the same images.
        os.makedirs(casedir, exist_ok=True)
        output = subprocess.run([program, casedir], check=True, capture_output=True, text=True).stdout
        with open(listing, "w") as handle:
            handle.write(output.strip().splitlines()[-1])
    with open(listing) as handle:
        names = json.load(handle)
    cases = []
    for name in names:
        with open(os.path.join(casedir, name + ".json")) as handle:
            sidecar = json.load(handle)
        arguments = []
        for seed in sidecar["seeds"]:
            arguments += ["--seed", ",".join(f"{c:.6f}" for c in seed)]
        intensity = sidecar["intensity"]
        arguments += ["--seed-radius", f"{sidecar['seed_radius']:.6f}"]
        arguments += ["--mean", f"{intensity['mean']:g}", "--stddev", f"{intensity['stddev']:g}"]
        arguments += ["--k", f"{intensity['k']:g}"]
        cases.append((name, os.path.join(casedir, sidecar["image"]), arguments))
    return cases


def digest(path):
    with open(path, "rb") as handle:
        return hashlib.sha256(handle.read()).hexdigest()[:16]


def timeless(value):
    """The report without what changes from run to run: timings, the command line, versions, and the memory
    measured or available (peak_mib, limit_mib)."""
    if isinstance(value, dict):
        return {
            k: timeless(v)
            for k, v in value.items()
            if not k.endswith("seconds")
            and k not in ("seconds", "command_line", "version", "versions", "peak_mib", "limit_mib")
        }
    if isinstance(value, list):
        return [timeless(v) for v in value]
    return value


def report_digest(path):
    with open(path) as handle:
        report = timeless(json.load(handle))
    return hashlib.sha256(json.dumps(report, sort_keys=True).encode()).hexdigest()[:16]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(REPO, "build"))
    parser.add_argument("--tool", default="")
    parser.add_argument("--work", default="")
    parser.add_argument("--reports", action="store_true",
                        help="also hash each report without its timings (every key named *seconds, the command line, versions)")
    args = parser.parse_args()
    tool = args.tool or os.path.join(args.build, "tools", "tsurfaces", "tsurfaces")
    work = args.work or tempfile.mkdtemp(prefix="tsurfaces-fingerprints-")
    os.makedirs(work, exist_ok=True)
    outputs = tempfile.mkdtemp(prefix="outputs-", dir=work)  # several builds may share one --work
    failures = 0
    for name, image, arguments in phantom_cases(args.build, work) + real_cases():
        mesh = os.path.join(outputs, name + ".vtk")
        label = os.path.join(outputs, name + "_label.mha")
        report = os.path.join(outputs, name + ".json")
        command = [tool, "segment", image, "-o", mesh, "--label", label, "--report", report, "--quiet"] + arguments
        result = subprocess.run(command, capture_output=True, text=True)
        if result.returncode != 0:
            print(f"{name} failed ({result.returncode}): {result.stderr.strip()}")
            failures += 1
            continue
        line = f"{name} mesh {digest(mesh)} label {digest(label)}"
        if args.reports:
            line += f" report {report_digest(report)}"
        print(line, flush=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
