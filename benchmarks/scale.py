#!/usr/bin/env python3
"""The same small structure in larger and larger volumes (issue 14): what a run costs as the volume grows.

    /usr/bin/python3 benchmarks/scale.py [--sizes 128,256,512] [--peers-up-to 256] [--work DIR] [--check]

Each volume is N^3 unsigned-char voxels of spacing 1 (uncompressed NIfTI, as micro-CT and light-sheet volumes are
kept): a ball of radius 14 with a tube of radius 3.5 and length 50 leaving it, centred 40 voxels from the corner in
every size, blurred (sigma 1 voxel), intensity 200 on 50 with Gaussian noise of sigma 20 everywhere. The tool runs
`tsurfaces segment` from one seed in the ball with the label image written (its default forces: tiles where the
normalisation window leaves part of the volume out) on 1 and 2 threads; the peers, ITK's sparse level set of Shi and
Karl and the threshold level set (build/benchmarks/TSurfacesPeers), on 2 threads up to --peers-up-to. Each run is
timed from the outside (wall seconds, process start to exit, reading and writing included) and its peak resident
memory taken by GNU time. Printed and written to build/benchmarks/scale.md and scale.json: per size the
seconds, the peak memory, the ratios against the smallest volume, the 2-thread speed-up, and the Dice of each label
image against the smallest volume's over the corner they share (the same structure must give the same answer).

With --check it exits non-zero unless the largest volume takes at most 2.5 times the smallest one's seconds and at
most its input's bytes + 1 GiB of memory, and every Dice is at least 0.999 (issue 14's targets).
"""

import argparse
import json
import os
import subprocess
import sys

import nibabel as nib
import numpy as np
from scipy import ndimage

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
CORNER = 128  # the structure lies within the first 128 voxels along every axis
CENTRE = 40.0


def structure_block():
    """The corner block, as floats (axis order x, y, z): the blurred structure with its own noise, the same in every
    size, so that every volume holds the same picture there."""
    x, y, z = np.meshgrid(*(np.arange(CORNER, dtype=np.float64),) * 3, indexing="ij")
    ball = (x - CENTRE) ** 2 + (y - CENTRE) ** 2 + (z - CENTRE) ** 2 <= 14.0**2
    tube = ((y - CENTRE) ** 2 + (z - CENTRE) ** 2 <= 3.5**2) & (x >= CENTRE) & (x <= CENTRE + 50.0)
    clean = np.where(ball | tube, 200.0, 50.0)
    return ndimage.gaussian_filter(clean, 1.0, mode="nearest") + np.random.default_rng(1).normal(0.0, 20.0, clean.shape)


def write_volume(path, size, block):
    """An N^3 volume written slab by slab along z, so that a 1024^3 volume never needs 1 GB of floats."""
    if os.path.exists(path):
        return
    header = nib.Nifti1Header()
    header.set_data_shape((size, size, size))
    header.set_data_dtype(np.uint8)
    header.set_xyzt_units("mm")
    header.set_qform(np.eye(4), code=1)
    header.set_sform(np.eye(4), code=1)
    header["scl_slope"] = 1.0
    header["scl_inter"] = 0.0
    header["vox_offset"] = 352
    random = np.random.default_rng(size)
    partial = path + ".partial"
    with open(partial, "wb") as out:
        header.write_to(out)
        out.write(b"\0" * (int(header["vox_offset"]) - out.tell()))
        slab = 16
        for z0 in range(0, size, slab):
            z1 = min(size, z0 + slab)
            values = 50.0 + random.normal(0.0, 20.0, (size, size, z1 - z0))
            if z0 < CORNER:
                top = min(z1, CORNER)
                extent = min(size, CORNER)
                values[:extent, :extent, : top - z0] = block[:extent, :extent, z0:top]
            # NIfTI's voxel order: x fastest, then y, then z.
            out.write(np.clip(np.rint(values), 0, 255).astype(np.uint8).transpose(2, 1, 0).tobytes())
    os.replace(partial, path)


def timed(command):
    """(wall seconds, peak resident MiB) of one process, measured by GNU time (a child forked from this Python
    process would count the interpreter's memory in its peak)."""
    measure = os.path.join(os.environ.get("TMPDIR", "/tmp"), f"tsurfaces-scale-{os.getpid()}.time")
    result = subprocess.run(["/usr/bin/time", "-f", "%e %M", "-o", measure] + command, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)
    if result.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} failed: {result.stderr.strip()}")
    with open(measure) as handle:
        seconds, kilobytes = handle.read().split()[-2:]
    os.remove(measure)
    return float(seconds), float(kilobytes) / 1024.0


def seed_point(image_path):
    """The seed's physical point: ITK reads NIfTI's RAS as LPS, so x and y change sign."""
    return [-CENTRE, -CENTRE, CENTRE]


def corner_labels(path):
    data = np.asarray(nib.load(path).dataobj)
    return data[:CORNER, :CORNER, :CORNER] > 0


def dice(a, b):
    total = a.sum() + b.sum()
    return 1.0 if total == 0 else 2.0 * np.logical_and(a, b).sum() / total


def run_ours(tool, image, work, size, threads, repeat):
    label = os.path.join(work, f"ours_{size}_{threads}.nii")
    report = os.path.join(work, f"ours_{size}_{threads}.json")
    seed = ",".join(f"{c:g}" for c in seed_point(image))
    command = [tool, "segment", image, "-o", os.path.join(work, f"ours_{size}.vtk"), "--label", label,
               "--report", report, f"--seed={seed}", "--mean", "200", "--stddev", "20", "--k", "2.5",
               "--threads", str(threads), "--quiet"]
    best = None
    for _ in range(repeat):
        # The previous run's label file goes first, untimed: replacing a 1 GB file frees its page cache inside the
        # tool's rename (0.29 s at 1024^3), a cost of the repetition rather than of the run.
        if os.path.exists(label):
            os.remove(label)
        seconds, memory = timed(command)
        with open(report) as handle:
            data = json.load(handle)
        if best is None or seconds < best[0]:
            best = (seconds, memory, data)
    seconds, memory, data = best
    # The fastest run's report: its parts show what the wall time outside them (start, exit) and the label file's
    # write (in "outputs", the least steady part on a VM) cost.
    return {"seconds": seconds, "peak_mib": memory, "label": label, "report_seconds": data["seconds"]["total"],
            "parts": {part: data["seconds"][part] for part in ("reading", "force_images", "evolution", "outputs")},
            "forces": data["forces"], "genus": data["genus"], "volume": data["volume"]}


def run_peer(peers, subcommand, image, work, size):
    label = os.path.join(work, f"{subcommand}_{size}.nii")
    seed = ",".join(f"{c:g}" for c in seed_point(image))
    command = [peers, subcommand, image, label, "--seed", seed, "--seed-radius", "2", "--lower", "150",
               "--upper", "250", "--iterations", "2000", "--threads", "2"]
    if subcommand == "threshold-levelset":
        command += ["--max-rms", "0.002"]
    seconds, memory = timed(command)
    return {"seconds": seconds, "peak_mib": memory, "label": label}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sizes", default="128,256,512")
    parser.add_argument("--peers-up-to", type=int, default=256)
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--work", default=None)
    parser.add_argument("--check", action="store_true")
    args = parser.parse_args()
    sizes = sorted(int(s) for s in args.sizes.split(","))
    tool = os.path.join(args.build, "tools", "tsurfaces", "tsurfaces")
    peers = os.path.join(args.build, "benchmarks", "TSurfacesPeers")
    work = args.work or os.path.join(args.build, "benchmarks", "scale")
    os.makedirs(work, exist_ok=True)
    block = structure_block()
    rows = []
    for size in sizes:
        image = os.path.join(work, f"volume_{size}.nii")
        write_volume(image, size, block)
        row = {"size": size, "input_mib": os.path.getsize(image) / 2**20}
        row["ours_2"] = run_ours(tool, image, work, size, 2, args.repeat)
        row["ours_1"] = run_ours(tool, image, work, size, 1, args.repeat)
        if size <= args.peers_up_to and os.path.exists(peers):
            row["shi"] = run_peer(peers, "shi-levelset", image, work, size)
            row["threshold"] = run_peer(peers, "threshold-levelset", image, work, size)
        rows.append(row)
        print(f"{size}^3: ours {row['ours_2']['seconds']:.3f} s, {row['ours_2']['peak_mib']:.0f} MiB", flush=True)
    reference = corner_labels(rows[0]["ours_2"]["label"])
    for row in rows:
        row["dice_vs_smallest"] = dice(corner_labels(row["ours_2"]["label"]), reference)
        row["dice_one_vs_two_threads"] = dice(corner_labels(row["ours_1"]["label"]),
                                              corner_labels(row["ours_2"]["label"]))
        for peer in ("shi", "threshold"):
            if peer in row:
                row[peer]["dice_vs_ours"] = dice(corner_labels(row[peer]["label"]), corner_labels(row["ours_2"]["label"]))
    smallest = rows[0]["ours_2"]
    lines = ["| volume | input MiB | ours s (2 threads) | × smallest | peak MiB | × smallest | 1 thread s | 2-thread speed-up "
             "| Dice vs smallest | Shi s (peak MiB) | threshold LS s (peak MiB) |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for row in rows:
        ours, one = row["ours_2"], row["ours_1"]
        peer_cells = []
        for peer in ("shi", "threshold"):
            peer_cells.append(f"{row[peer]['seconds']:.2f} ({row[peer]['peak_mib']:.0f})" if peer in row else "–")
        lines.append(f"| {row['size']}³ | {row['input_mib']:.0f} | {ours['seconds']:.3f} | {ours['seconds'] / smallest['seconds']:.2f} "
                     f"| {ours['peak_mib']:.0f} | {ours['peak_mib'] / smallest['peak_mib']:.2f} | {one['seconds']:.3f} "
                     f"| {one['seconds'] / ours['seconds']:.2f} | {row['dice_vs_smallest']:.4f} | {peer_cells[0]} | {peer_cells[1]} |")
    lines += ["", "The fastest runs' reports, seconds (2 threads / 1 thread); the rest of the wall time is process start and exit:",
              "", "| volume | reading | forces | evolution with the labels | outputs (measures and files) | report total |",
              "|---|---:|---:|---:|---:|---:|"]
    for row in rows:
        two, one = row["ours_2"], row["ours_1"]
        cells = [f"{two['parts'][part]:.3f} / {one['parts'][part]:.3f}"
                 for part in ("reading", "force_images", "evolution", "outputs")]
        lines.append(f"| {row['size']}³ | " + " | ".join(cells) +
                     f" | {two['report_seconds']:.3f} / {one['report_seconds']:.3f} |")
    table = "\n".join(lines)
    print(table)
    out = os.path.join(args.build, "benchmarks")
    with open(os.path.join(out, "scale.md"), "w") as handle:
        handle.write(table + "\n")
    with open(os.path.join(out, "scale.json"), "w") as handle:
        json.dump(rows, handle, indent=1)
    if args.check:
        largest = rows[-1]
        failures = []
        if largest["ours_2"]["seconds"] > 2.5 * smallest["seconds"]:
            failures.append(f"{largest['size']}^3 takes {largest['ours_2']['seconds'] / smallest['seconds']:.2f} x the smallest volume's time")
        if largest["ours_2"]["peak_mib"] > largest["input_mib"] + 1024.0:
            failures.append(f"{largest['size']}^3 peaks at {largest['ours_2']['peak_mib']:.0f} MiB")
        failures += [f"{row['size']}^3: Dice {row['dice_vs_smallest']:.4f} against the smallest volume"
                     for row in rows if row["dice_vs_smallest"] < 0.999]
        for failure in failures:
            print("FAIL:", failure, file=sys.stderr)
        return 1 if failures else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
