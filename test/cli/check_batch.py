#!/usr/bin/python3
"""`tsurfaces-batch` (tools/batch/tsurfaces_batch.py) on a small cohort, with a LocalCluster of 2 workers.

The manifest has four cases: test/Input/Disk2D.mha (one contour, no hole), a 2D ring phantom (two contours, one
hole), a 3D torus phantom (one surface, genus 1, Euler characteristic 0; four seeds around the tube), and a case
whose seed lies outside the image. The phantoms are MetaImages this script writes. Checked:

- the first run: exit 1; the three good cases `done`, their reports written, the summary's topology numbers those
  of each report and the phantoms' truth; the bad case `failed` with exit code 1 and the tool's line, and no
  report;
- a second run: the finished cases `skipped` and not run again (their reports' and meshes' times unchanged);
- a changed parameter of one case runs that case alone again;
- `--force` runs every case again;
- a JSON manifest with defaults gives the same topology;
- malformed manifests: exit 2, one line on stderr, nothing run.

Exits 77 (ctest's SKIP_RETURN_CODE) when Dask's distributed cannot be imported.

    /usr/bin/python3 check_batch.py --batch tools/batch/tsurfaces_batch.py --tool build/tools/tsurfaces/tsurfaces \
        --image test/Input/Disk2D.mha --workdir /tmp/batch
"""

import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import time

try:
    import distributed  # noqa: F401  (only whether it imports)
except ImportError as error:
    print("SKIP: Dask's distributed does not import ({}); apt-get install python3-distributed".format(error))
    sys.exit(77)

from check_support import FAILURES, check  # noqa: E402  (beside this script)


def write_metaimage(path, size, value):
    """An unsigned-char MetaImage of spacing 1 and origin 0 whose pixel at index (x, y[, z]) is value(x, y, z)."""
    dimension = len(size)
    pixels = bytearray()
    depth = size[2] if dimension == 3 else 1
    for z in range(depth):
        for y in range(size[1]):
            for x in range(size[0]):
                pixels.append(value(x, y, z))
    header = ("ObjectType = Image\nNDims = {0}\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
              "ElementSpacing = {1}\nOffset = {2}\nDimSize = {3}\nElementType = MET_UCHAR\n"
              "ElementDataFile = LOCAL\n").format(dimension, " ".join(["1"] * dimension), " ".join(["0"] * dimension),
                                                   " ".join(str(n) for n in size))
    with open(path, "wb") as stream:
        stream.write(header.encode("ascii") + bytes(pixels))


def make_phantoms(workdir):
    # A ring of radii 7 and 15 about (23.5, 23.5) on 48 x 48; a torus of radii 12 and 5 about (23.5, 23.5, 11.5)
    # on 48 x 48 x 24. Inside 200, outside 20.
    write_metaimage(os.path.join(workdir, "ring.mha"), (48, 48),
                    lambda x, y, z: 200 if 7 <= math.hypot(x - 23.5, y - 23.5) <= 15 else 20)
    write_metaimage(os.path.join(workdir, "torus.mha"), (48, 48, 24),
                    lambda x, y, z: 200 if (math.hypot(x - 23.5, y - 23.5) - 12) ** 2 + (z - 11.5) ** 2 <= 25
                    else 20)


# The truth of each good case: the report keys and their values.
TRUTH = {
    "disk": {"dimension": 2, "components": 1, "holes": 0},
    # In 2D the report's components are the mesh's connected pieces, the contours: the ring's outer and inner one.
    "ring": {"dimension": 2, "components": 2, "holes": 1},
    "torus": {"dimension": 3, "components": 1, "genus": 1, "euler_characteristic": 0},
}
GOOD = sorted(TRUTH)
RING_SEEDS = "34.5,23.5;12.5,23.5;23.5,34.5;23.5,12.5"
TORUS_SEEDS = "35.5,23.5,11.5;11.5,23.5,11.5;23.5,35.5,11.5;23.5,11.5,11.5"


def write_csv_manifest(path, image, ring_levels=""):
    with open(path, "w", newline="") as stream:
        stream.write("# check_batch.py: three good cases and one that fails\n")
        writer = csv.writer(stream, lineterminator="\n")
        writer.writerow(["id", "image", "seeds", "threshold", "mean", "stddev", "k", "levels", "overlay"])
        writer.writerow(["disk", image, "24,24", "100", "", "", "", "", "out/disk.png"])
        writer.writerow(["ring", "ring.mha", RING_SEEDS, "", "200", "10", "3", ring_levels, ""])
        writer.writerow(["torus", "torus.mha", TORUS_SEEDS, "100", "", "", "", "", ""])
        writer.writerow(["outside", image, "240,240", "100", "", "", "", "", ""])


def run_batch(arguments, manifest, *extra):
    command = [sys.executable, arguments.batch, manifest, "--tool", arguments.tool, "--workers", "2",
               "--output-dir", os.path.join(arguments.workdir, "out")] + list(extra)
    started = time.monotonic()
    process = subprocess.run(command, capture_output=True, text=True, timeout=600)
    print("$ {}  -> exit {} in {:.1f} s".format(" ".join(command[1:]), process.returncode,
                                                time.monotonic() - started))
    return process


def read_summary(path):
    with open(path, newline="") as stream:
        return {row["id"]: row for row in csv.DictReader(stream)}


def output_times(directory, case_id):
    return {name: os.stat(os.path.join(directory, name)).st_mtime_ns
            for name in (case_id + ".json", case_id + ".vtk")}


def check_first_run(process, out, summary, image):
    check(process.returncode == 1, "the first run exits with 1 (one case fails), not {}".format(process.returncode))
    check("| id | status |" in process.stdout, "the summary table is printed on stdout")
    check(set(summary) == set(GOOD) | {"outside"}, "the summary has the four cases: {}".format(sorted(summary)))
    for case_id in GOOD:
        row = summary.get(case_id, {})
        check(row.get("status") == "done", "{} is done: {}".format(case_id, row.get("status")))
        report_path = os.path.join(out, case_id + ".json")
        if not check(os.path.isfile(report_path), "{}'s report exists".format(case_id)):
            continue
        with open(report_path) as stream:
            report = json.load(stream)
        check(row.get("report") == report_path, "{}'s summary names its report".format(case_id))
        check(os.path.isfile(os.path.join(out, case_id + "-label.nii.gz")), "{}'s label image exists".format(case_id))
        for key in ("dimension", "components", "holes", "genus", "euler_characteristic", "deformation_steps"):
            expected = report.get(key, "")
            check(row.get(key) == str(expected), "{}: the summary's {} {} is the report's {}".format(
                case_id, key, row.get(key), expected))
        measure = "area" if report["dimension"] == 2 else "volume"
        check(row.get(measure) and math.isclose(float(row[measure]), report[measure], rel_tol=1e-9),
              "{}: the summary's {} is the report's".format(case_id, measure))
        check(row.get("converged") == str(report["converged"]).lower(), "{}: converged as reported".format(case_id))
        for key, value in TRUTH[case_id].items():
            check(report.get(key) == value, "{}: {} is {} (the phantom's truth), not {}".format(
                case_id, key, value, report.get(key)))
        if case_id == "ring":
            check(report.get("contours") == 2, "ring: 2 contours, not {}".format(report.get("contours")))
    check(os.path.isfile(os.path.join(os.path.dirname(out), "out", "disk.png")),
          "the disk's overlay, a relative path, is written against the manifest's folder")
    bad = summary.get("outside", {})
    check(bad.get("status") == "failed" and bad.get("exit_code") == "1",
          "the outside case failed with exit code 1: {} {}".format(bad.get("status"), bad.get("exit_code")))
    check(bad.get("message", "").startswith("tsurfaces: the seed") and "outside the image" in bad.get("message", ""),
          "the outside case's message is the tool's line: {}".format(bad.get("message")))
    check(not os.path.exists(os.path.join(out, "outside.json")), "the failed case left no report")
    check(os.path.isfile(os.path.join(out, "outside.stderr.txt")), "the failed case's stderr is kept")


def check_malformed(arguments, workdir):
    image = os.path.abspath(arguments.image)
    cases = {
        "no-id.csv": "id,image,seeds,threshold\n,{},\"24,24\",100\n".format(image),
        "unknown-option.csv": "id,image,seeds,threshold,no-such-option\na,{},\"24,24\",100,1\n".format(image),
        "two-models.csv": "id,image,seeds,threshold,mean,stddev\na,{},\"24,24\",100,200,10\n".format(image),
        "bad-seed.csv": "id,image,seeds,threshold\na,{},\"24,y\",100\n".format(image),
        "missing-image.csv": "id,image,seeds,threshold\na,no-such-image.mha,\"24,24\",100\n",
        "same-id.csv": "id,image,seeds,threshold\na,{0},\"24,24\",100\nb,{0},\"20,20\",100\na,{0},\"20,20\",100\n"
                       .format(image),
        "broken.json": "[{\"id\": \"a\", \"image\": ",
    }
    for name, text in sorted(cases.items()):
        path = os.path.join(workdir, name)
        with open(path, "w") as stream:
            stream.write(text)
        command = [sys.executable, arguments.batch, path, "--tool", arguments.tool, "--workers", "2",
                   "--output-dir", os.path.join(workdir, "malformed-out")]
        process = subprocess.run(command, capture_output=True, text=True, timeout=120)
        lines = process.stderr.splitlines()
        check(process.returncode == 2, "{}: exit 2, not {}".format(name, process.returncode))
        check(len(lines) == 1 and lines[0].startswith("tsurfaces-batch: "),
              "{}: one line on stderr: {!r}".format(name, process.stderr))
        check(process.stdout == "", "{}: nothing on stdout".format(name))
        print("  {}: {}".format(name, lines[0] if lines else ""))
    check(not os.path.exists(os.path.join(workdir, "malformed-out")), "no malformed manifest ran anything")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--batch", required=True, help="tools/batch/tsurfaces_batch.py")
    parser.add_argument("--tool", required=True, help="the tsurfaces executable")
    parser.add_argument("--image", required=True, help="test/Input/Disk2D.mha")
    parser.add_argument("--workdir", required=True)
    arguments = parser.parse_args()
    arguments.batch = os.path.abspath(arguments.batch)
    arguments.tool = os.path.abspath(arguments.tool)
    workdir = arguments.workdir = os.path.abspath(arguments.workdir)
    shutil.rmtree(workdir, ignore_errors=True)
    os.makedirs(workdir)
    make_phantoms(workdir)
    image = os.path.abspath(arguments.image)
    manifest = os.path.join(workdir, "cohort.csv")
    write_csv_manifest(manifest, image)
    out = os.path.join(workdir, "out")
    summary_path = os.path.join(out, "summary.csv")

    # 1. The first run.
    process = run_batch(arguments, manifest)
    print(process.stdout + process.stderr)
    summary = read_summary(summary_path)
    check_first_run(process, out, summary, image)
    times = {case_id: output_times(out, case_id) for case_id in GOOD}

    # 2. Again: the finished cases are skipped and not run; the failed one runs and fails again.
    time.sleep(0.05)
    process = run_batch(arguments, manifest)
    summary = read_summary(summary_path)
    check(process.returncode == 1, "the second run exits with 1 again, not {}".format(process.returncode))
    for case_id in GOOD:
        check(summary[case_id]["status"] == "skipped", "second run: {} skipped, not {}".format(
            case_id, summary[case_id]["status"]))
        check(output_times(out, case_id) == times[case_id], "second run: {}'s outputs untouched".format(case_id))
        for key, value in TRUTH[case_id].items():
            check(summary[case_id][key] == str(value), "second run: {}'s {} still {} in the summary".format(
                case_id, key, value))
    check(summary["outside"]["status"] == "failed", "second run: the outside case ran and failed again")

    # 3. A parameter of the ring changes: the ring alone runs again.
    write_csv_manifest(manifest, image, ring_levels="2")
    process = run_batch(arguments, manifest)
    summary = read_summary(summary_path)
    check(summary["ring"]["status"] == "done" and output_times(out, "ring") != times["ring"],
          "a changed parameter runs the ring again: {}".format(summary["ring"]["status"]))
    check(summary["ring"]["holes"] == "1", "the ring on 2 levels still has one hole")
    for case_id in ("disk", "torus"):
        check(summary[case_id]["status"] == "skipped" and output_times(out, case_id) == times[case_id],
              "the ring's change leaves {} alone: {}".format(case_id, summary[case_id]["status"]))
    times["ring"] = output_times(out, "ring")

    # 4. --force runs everything again.
    process = run_batch(arguments, manifest, "--force", "--quiet")
    summary = read_summary(summary_path)
    check(process.returncode == 1, "--force: exit 1 (the outside case), not {}".format(process.returncode))
    check(process.stderr == "", "--quiet: no progress lines: {!r}".format(process.stderr))
    for case_id in GOOD:
        check(summary[case_id]["status"] == "done", "--force: {} done, not {}".format(
            case_id, summary[case_id]["status"]))
        check(output_times(out, case_id) != times[case_id], "--force: {}'s outputs rewritten".format(case_id))

    # 5. The same cases from JSON with defaults (the outside case left out): exit 0, the same topology.
    json_manifest = os.path.join(workdir, "cohort.json")
    with open(json_manifest, "w") as stream:
        json.dump({
            "defaults": {"intensity": {"threshold": 100}},
            "cases": [
                {"id": "disk", "image": image, "seeds": ["24,24"]},
                {"id": "ring", "image": "ring.mha", "seeds": RING_SEEDS.split(";"),
                 "intensity": {"mean": 200, "stddev": 10, "k": 3}},
                {"id": "torus", "image": "torus.mha", "seeds": [[float(c) for c in s.split(",")]
                                                                for s in TORUS_SEEDS.split(";")],
                 "outputs": {"mesh": "json-out/torus.vtp", "label": False}},
            ]}, stream, indent=1)
    json_out = os.path.join(workdir, "json-out")
    command = [sys.executable, arguments.batch, json_manifest, "--tool", arguments.tool, "--workers", "2",
               "--output-dir", json_out]
    process = subprocess.run(command, capture_output=True, text=True, timeout=600)
    check(process.returncode == 0, "the JSON manifest runs with exit 0, not {}: {}".format(
        process.returncode, process.stderr))
    summary = read_summary(os.path.join(json_out, "summary.csv"))
    for case_id in GOOD:
        for key, value in TRUTH[case_id].items():
            check(summary.get(case_id, {}).get(key) == str(value), "JSON: {}'s {} is {}".format(case_id, key, value))
    check(os.path.isfile(os.path.join(json_out, "torus.vtp")), "JSON: the torus's own mesh path")
    check(not os.path.exists(os.path.join(json_out, "torus-label.nii.gz")), "JSON: label false writes no label")

    # 6. Malformed manifests.
    check_malformed(arguments, workdir)

    if FAILURES:
        print("{} check(s) failed".format(len(FAILURES)))
        return 1
    print("OK: the batch ran, skipped, re-ran and refused as it should")
    return 0


if __name__ == "__main__":
    sys.exit(main())
