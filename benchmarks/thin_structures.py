#!/usr/bin/python3
"""The tsurfaces tool on the randomised family of thin structures, in several configurations side by side.

Run with Debian's Python (numpy, scipy, nibabel; no scikit-image needed):

    /usr/bin/python3 benchmarks/thin_structures.py [--build build] [--count2 24] [--count3 16] [--first 1]
        [--config NAME="ARGS" ...] [--peer] [--jobs 2] [--check TOLERANCE]

Cases: benchmarks/TSurfacesThinStructures writes the cases of the seeds FIRST .. FIRST + COUNT - 1 of
itk::PhantomThinStructureFamily (test/support/itkPhantomThinStructureFamily.h) in 2D and 3D: curved tubes,
spirals, combs and small trees 3-8 voxels wide (3D: 4-8), isotropic or anisotropic, some on a rotated grid,
200 inside / 50 outside, blur 1 voxel, noise 20, each seeded at one end with a seed radius of half the local
tube radius. The intensity model of every run is the sidecar's: mean 200, stddev 20, k 2.5.

Configurations: each is a name and extra arguments of `tsurfaces segment`, added after the common ones
(IMAGE -o MESH --label LABEL --report REPORT --seed P --seed-radius R --mean M --stddev S --k K --quiet):

    default     (nothing: the tool's defaults)
    reference   --levels 1 --freeze 6 --edge-weight 1.2   (the conservative reference of issue 13)

--config NAME="ARGS" adds a configuration, or replaces the one of that name; it is repeatable. A
configuration whose ARGS hold --seed-radius gets no --seed-radius of the case (--seed-radius 0 is the tool's
own default, two cells). --peer adds ITK's threshold level set (TSurfacesPeers threshold-levelset, thresholds
M -/+ K S, the conventions of benchmarks/compare_peers.py: RMS change 0.002 or its stall rule, caps 10000 /
2000 iterations).

Measures per run: Dice against the exact truth, the topology of the label (2D components 8-connected and
holes 4-connected; 3D components 26-connected, cavities 6-connected, Euler characteristic of the closed
voxels, genus = components + cavities - Euler characteristic), the seconds of the segmentation (the report's
total less reading and outputs, as compare_peers.py; for the peer its own "seconds") and the wall time of the
process. A run that fails (non-zero exit) is recorded with its last stderr line and Dice 0.

--check TOLERANCE: exit 1 when, on any case, the default's Dice is more than TOLERANCE below the reference's
(a failed default run counts as Dice 0), after the table; meant for a ctest property test.

Outputs: the table and summary on stdout, and WORKDIR/thin_structures.json (WORKDIR defaults to
BUILD/benchmarks/thin_structures).
"""

import argparse
import concurrent.futures
import json
import os
import shlex
import shutil
import sys
import time

import numpy as np
import nibabel as nib
from scipy import ndimage as ndi

from benchmark_programs import ProgramError as RunError, run_checked

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
DEFAULT_CONFIGS = [("default", ""), ("reference", "--levels 1 --freeze 6 --edge-weight 1.2")]
PEER = "itk-threshold"




# --------------------------------------------------------------------------------------------------
# Cases
# --------------------------------------------------------------------------------------------------


def write_cases(build, casedir, args):
    """Writes the family with TSurfacesThinStructures; returns the sidecars, 2D cases first."""
    program = os.path.join(build, "benchmarks", "TSurfacesThinStructures")
    if not os.path.exists(program):
        sys.exit(f"thin_structures.py: {program} is missing; build it with "
                 f"cmake --build {build} --target TSurfacesThinStructures")
    os.makedirs(casedir, exist_ok=True)
    names = []
    for dimension, count in ((2, args.count2), (3, args.count3)):
        if count <= 0:
            continue
        command = [program, casedir, "--count", str(count), "--first", str(args.first), "--dimension", str(dimension)]
        names += json.loads(run_checked(command, "TSurfacesThinStructures").strip().splitlines()[-1])
    cases = []
    for name in names:
        with open(os.path.join(casedir, name + ".json")) as handle:
            case = json.load(handle)
        case["image"] = os.path.join(casedir, case["image"])
        case["truth"] = os.path.join(casedir, case["truth"])
        cases.append(case)
    if args.kinds:
        cases = [c for c in cases if c["kind"] in args.kinds]
    return cases


# --------------------------------------------------------------------------------------------------
# Measures
# --------------------------------------------------------------------------------------------------


def read_mask(path, dimension):
    data = np.asarray(nib.load(path).dataobj)
    while data.ndim > dimension and data.shape[-1] == 1:
        data = data[..., 0]
    return data > 0


def dice(a, b):
    total = int(a.sum()) + int(b.sum())
    return 1.0 if total == 0 else 2.0 * int(np.logical_and(a, b).sum()) / total


def euler_characteristic_3d(mask):
    """Euler characteristic of the union of the closed voxels (V - E + F - C of the cubical complex), the
    same as skimage.measure.euler_number(mask, connectivity=3)."""
    p = np.pad(mask, 1)
    # A lattice vertex, edge or face is in the complex when a voxel that contains it is set.
    vertices = p[:-1, :-1, :-1] | p[1:, :-1, :-1] | p[:-1, 1:, :-1] | p[1:, 1:, :-1]
    vertices = vertices | p[:-1, :-1, 1:] | p[1:, :-1, 1:] | p[:-1, 1:, 1:] | p[1:, 1:, 1:]
    edges = 0
    faces = 0
    for axis in range(3):
        # Edges along `axis`: shared by the 2 x 2 voxels around it in the other two axes.
        q = np.moveaxis(p, axis, 0)[1:-1]
        edges += int((q[:, :-1, :-1] | q[:, 1:, :-1] | q[:, :-1, 1:] | q[:, 1:, 1:]).sum())
        # Faces normal to `axis`: shared by the 2 voxels on either side along it.
        r = np.moveaxis(p, axis, 0)[:, 1:-1, 1:-1]
        faces += int((r[:-1] | r[1:]).sum())
    return int(vertices.sum()) - edges + faces - int(mask.sum())


def topology(mask):
    dimension = mask.ndim
    full = np.ones((3,) * dimension, dtype=bool)
    face = ndi.generate_binary_structure(dimension, 1)
    _, components = ndi.label(mask, structure=full)
    _, background = ndi.label(~np.pad(mask, 1), structure=face)
    enclosed = int(background) - 1
    if dimension == 2:
        return {"components": int(components), "holes": enclosed}
    euler = euler_characteristic_3d(mask)
    return {"components": int(components), "cavities": enclosed, "euler": euler,
            "genus": int(components) + enclosed - euler}


def topology_text(top):
    if not top:
        return "-"
    if "holes" in top:
        return f"{top['components']}/{top['holes']}"
    return f"{top['components']}/{top['genus']}"


# --------------------------------------------------------------------------------------------------
# Runs
# --------------------------------------------------------------------------------------------------


def seed_arguments(case, with_radius):
    arguments = []
    for seed in case["seeds"]:
        arguments += ["--seed", ",".join(f"{c:.6f}" for c in seed)]
    if with_radius:
        arguments += ["--seed-radius", f"{case['seed_radius']:.6f}"]
    return arguments


def run_tool(case, name, extra, paths, rundir, threads):
    label = os.path.join(rundir, f"{name}_label.nii.gz")
    report = os.path.join(rundir, f"{name}_report.json")
    mesh = os.path.join(rundir, f"{name}_mesh.vtk")
    extra_words = shlex.split(extra)
    intensity = case["intensity"]
    command = [paths["tool"], "segment", case["image"], "-o", mesh, "--label", label, "--report", report]
    command += seed_arguments(case, "--seed-radius" not in extra_words)
    command += ["--mean", f"{intensity['mean']:g}", "--stddev", f"{intensity['stddev']:g}",
                "--k", f"{intensity['k']:g}", "--quiet"]
    if threads:
        command += ["--threads", str(threads)]
    command += extra_words
    start = time.perf_counter()
    run_checked(command, "tsurfaces segment")
    wall = time.perf_counter() - start
    with open(report) as handle:
        data = json.load(handle)
    seconds = data.get("seconds", {})
    total = seconds.get("total", wall)
    return {"label": label, "seconds": total - seconds.get("reading", 0.0) - seconds.get("outputs", 0.0),
            "wall": wall, "steps": data.get("deformation_steps"), "converged": data.get("converged"),
            "command": " ".join(shlex.quote(c) for c in command)}


def run_peer(case, paths, rundir, threads):
    label = os.path.join(rundir, f"{PEER}_label.nii.gz")
    intensity = case["intensity"]
    command = [paths["peers"], "threshold-levelset", case["image"], label] + seed_arguments(case, True)
    command += ["--lower", f"{intensity['lower']:g}", "--upper", f"{intensity['upper']:g}"]
    command += ["--iterations", "10000" if case["dimension"] == 2 else "2000", "--max-rms", "0.002"]
    if threads:
        command += ["--threads", str(threads)]
    start = time.perf_counter()
    data = json.loads(run_checked(command, PEER).strip().splitlines()[-1])
    return {"label": label, "seconds": data["seconds"], "wall": time.perf_counter() - start,
            "steps": int(data["iterations"]), "converged": bool(data["converged"]),
            "command": " ".join(shlex.quote(c) for c in command)}


def run_case(case, configs, paths, args):
    """Every configuration (and the peer) on one case; returns the case with its results."""
    rundir = os.path.join(paths["workdir"], "runs", case["case"])
    os.makedirs(rundir, exist_ok=True)
    truth = read_mask(case["truth"], case["dimension"])
    case["truth_topology"] = topology(truth)
    methods = [(name, extra) for name, extra in configs] + ([(PEER, None)] if args.peer else [])
    results = {}
    for name, extra in methods:
        try:
            if extra is None:
                record = run_peer(case, paths, rundir, args.threads)
            else:
                record = run_tool(case, name, extra, paths, rundir, args.threads)
            mask = read_mask(record["label"], case["dimension"])
            record["dice"] = dice(mask, truth)
            record["topology"] = topology(mask)
            record["status"] = "ok"
        except (RunError, OSError, ValueError) as error:
            record = {"status": "failed", "reason": str(error), "dice": 0.0}
        results[name] = record
    case["results"] = results
    if not args.keep:
        shutil.rmtree(rundir, ignore_errors=True)
    return case


# --------------------------------------------------------------------------------------------------
# Output
# --------------------------------------------------------------------------------------------------


def case_geometry_text(case):
    spacing = "x".join(f"{s:.2f}" for s in case["spacing"])
    rotated = f" rot {case['rotation_degrees']:.0f}" if case["rotation_degrees"] else ""
    return f"{'x'.join(str(s) for s in case['size'])} @ {spacing}{rotated}"


def print_cases(cases, names):
    header = f"{'case':<22} {'width':>9} {'geometry':<30} {'truth':>5}  " + "  ".join(f"{n[:16]:>16}" for n in names)
    print(header + "\n" + "-" * len(header))
    for case in cases:
        width = case["width_voxels"]
        cells = []
        for name in names:
            record = case["results"][name]
            if record["status"] != "ok":
                cells.append(f"{'FAILED':>16}")
            else:
                cells.append(f"{record['dice']:.3f} {record['seconds']:5.2f}s {topology_text(record['topology']):>4}")
        print(f"{case['case']:<22} {width['smallest']:4.1f}-{width['largest']:<4.1f} {case_geometry_text(case):<30} "
              f"{topology_text(case['truth_topology']):>5}  " + "  ".join(cells))
    failures = [(c["case"], n, c["results"][n]["reason"]) for c in cases for n in names
                if c["results"][n]["status"] != "ok"]
    for case_name, name, reason in failures:
        print(f"  failed: {case_name} {name}: {reason}")


def summary(cases, names, tolerance):
    """Per dimension and kind, and overall: mean and min Dice per method; cases below the reference."""
    groups = []
    for dimension in (2, 3):
        for kind in ("CurvedTube", "Spiral", "Comb", "Tree"):
            members = [c for c in cases if c["dimension"] == dimension and c["kind"] == kind]
            if members:
                groups.append((f"{dimension}D {kind}", members))
        members = [c for c in cases if c["dimension"] == dimension]
        if members:
            groups.append((f"{dimension}D all", members))
    groups.append(("all", cases))
    rows = []
    for label, members in groups:
        row = {"group": label, "cases": len(members), "methods": {}}
        for name in names:
            dices = [c["results"][name]["dice"] for c in members]
            seconds = [c["results"][name].get("seconds", 0.0) for c in members]
            below = [c for c in members if "reference" in names and c["results"][name]["dice"] <
                     c["results"]["reference"]["dice"] - tolerance]
            failed = sum(c["results"][name]["status"] != "ok" for c in members)
            row["methods"][name] = {"mean": float(np.mean(dices)), "min": float(np.min(dices)),
                                    "below_reference": len(below), "failed": failed, "seconds": float(np.sum(seconds))}
        rows.append(row)
    return rows


def print_summary(rows, names, tolerance):
    print(f"\nmean / min Dice vs truth; [n] cases more than {tolerance} below the reference; failed runs; seconds")
    header = f"{'group':<14} {'n':>3}  " + "  ".join(f"{n[:27]:>27}" for n in names)
    print(header + "\n" + "-" * len(header))
    for row in rows:
        cells = []
        for name in names:
            m = row["methods"][name]
            cells.append(f"{m['mean']:.3f}/{m['min']:.3f} [{m['below_reference']:2d}] f{m['failed']} {m['seconds']:6.1f}s")
        print(f"{row['group']:<14} {row['cases']:>3}  " + "  ".join(f"{c:>27}" for c in cells))


# --------------------------------------------------------------------------------------------------
# Main
# --------------------------------------------------------------------------------------------------


def parse_configs(items):
    configs = list(DEFAULT_CONFIGS)
    for item in items:
        if "=" not in item:
            sys.exit(f"thin_structures.py: --config expects NAME=\"ARGS\", got {item!r}")
        name, extra = item.split("=", 1)
        if not name or name == PEER:
            sys.exit(f"thin_structures.py: --config: bad name {name!r}")
        configs = [(n, e) for n, e in configs if n != name] + [(name, extra)]
    return configs


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", default=os.path.join(REPO, "build"), help="the CMake build tree")
    parser.add_argument("--tool", default="", help="the tsurfaces program (default: BUILD/tools/tsurfaces/tsurfaces)")
    parser.add_argument("--workdir", default="", help="cases and runs (default: BUILD/benchmarks/thin_structures)")
    parser.add_argument("--count2", type=int, default=24, help="2D cases (default 24)")
    parser.add_argument("--count3", type=int, default=16, help="3D cases (default 16)")
    parser.add_argument("--first", type=int, default=1, help="first seed of the family (default 1)")
    parser.add_argument("--kinds", default="", help="comma-separated kinds to keep (CurvedTube,Spiral,Comb,Tree)")
    parser.add_argument("--config", action="append", default=[], metavar='NAME="ARGS"',
                        help="a configuration of the tool (repeatable; replaces one of the same name)")
    parser.add_argument("--peer", action="store_true", help="also ITK's threshold level set (TSurfacesPeers)")
    parser.add_argument("--jobs", type=int, default=2, help="cases run at the same time (default 2)")
    parser.add_argument("--threads", type=int, default=1, help="threads per run, 0 = the program's default (1)")
    parser.add_argument("--keep", action="store_true", help="keep the labels, meshes and reports of the runs")
    parser.add_argument("--check", type=float, default=None, metavar="TOLERANCE",
                        help="exit 1 when the default is more than TOLERANCE below the reference on any case")
    args = parser.parse_args()
    args.kinds = [k for k in args.kinds.split(",") if k]
    configs = parse_configs(args.config)
    names = [n for n, _ in configs] + ([PEER] if args.peer else [])
    build = os.path.abspath(args.build)
    workdir = os.path.abspath(args.workdir or os.path.join(build, "benchmarks", "thin_structures"))
    paths = {"workdir": workdir, "tool": args.tool or os.path.join(build, "tools", "tsurfaces", "tsurfaces"),
             "peers": os.path.join(build, "benchmarks", "TSurfacesPeers")}
    for key in ("tool",) + (("peers",) if args.peer else ()):
        if not os.path.exists(paths[key]):
            sys.exit(f"thin_structures.py: {paths[key]} is missing; build it first")

    start = time.perf_counter()
    cases = write_cases(build, os.path.join(workdir, "cases"), args)
    written = time.perf_counter() - start
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        cases = list(pool.map(lambda case: run_case(case, configs, paths, args), cases))
    elapsed = time.perf_counter() - start

    tolerance = args.check if args.check is not None else 0.01
    print_cases(cases, names)
    rows = summary(cases, names, tolerance)
    print_summary(rows, names, tolerance)
    print(f"\n{len(cases)} cases; writing them {written:.1f} s; all {elapsed:.1f} s wall "
          f"({args.jobs} jobs x {args.threads or 'default'} threads)")
    document = {"configs": dict(configs), "peer": args.peer, "wall_seconds": elapsed, "cases": cases, "summary": rows}
    with open(os.path.join(workdir, "thin_structures.json"), "w") as handle:
        json.dump(document, handle, indent=1, default=float)

    if args.check is not None:
        below = [c for c in cases
                 if c["results"]["default"]["dice"] < c["results"]["reference"]["dice"] - args.check]
        for case in below:
            print(f"CHECK: {case['case']}: default Dice {case['results']['default']['dice']:.3f} < reference "
                  f"{case['results']['reference']['dice']:.3f} - {args.check}")
        if below:
            print(f"CHECK FAILED: {len(below)} of {len(cases)} cases")
            return 1
        print(f"CHECK PASSED: {len(cases)} cases")
    return 0


if __name__ == "__main__":
    sys.exit(main())
