#!/usr/bin/python3
"""Side-by-side comparison of the `tsurfaces` tool with three peers, on the same inputs, in one run.

Run with Debian's Python (it has numpy, scipy, nibabel and scikit-image):

    /usr/bin/python3 benchmarks/compare_peers.py [--build build] [--cases A,B,...] [--quick] [--repeat N]

--repeat N runs ours and the ITK peers N times per case and keeps the fastest run (the machine's noise only
ever slows a run down); scikit-image runs once.

Methods, all seeded alike (the same physical seed points and seed radius R):

  ours           build/tools/tsurfaces/tsurfaces segment ... --seed ... --seed-radius R
                 --mean M --stddev S --k K --quiet   (skipped when the binary is missing)
  itk-threshold  itk::ThresholdSegmentationLevelSetImageFilter, thresholds M -/+ K S
                 (TSurfacesPeers threshold-levelset)
  itk-shi        Shi and Karl's sparse level set of ITK's LevelSetsv4 (itk::ShiSparseLevelSetImage) driven
                 by their own rule, a term whose value is F = +1 inside M -/+ K S and -1 outside, from
                 the seed balls (TSurfacesPeers shi-levelset)
  itk-flood      itk::ConnectedThresholdImageFilter over M -/+ K S from the seed voxels: the floor of
                 region-driven segmentation, listed but not counted among the peers to beat
                 (TSurfacesPeers connected-threshold)
  itk-gac        the ITK Software Guide's geodesic active contour: curvature anisotropic diffusion,
                 GradientMagnitudeRecursiveGaussian, Sigmoid, GeodesicActiveContourLevelSet
                 (TSurfacesPeers geodesic-levelset)
  skimage-mgac   skimage.segmentation.morphological_geodesic_active_contour on
                 inverse_gaussian_gradient, balloon=1, in this process

Both ITK level sets start from the signed distance to the seed balls; skimage starts from the union
of the seed balls. Convergence (the same for every case):

  itk-*          the filter's own rule (RMS change of an iteration < 0.002) or, as on noisy images
                 the RMS change of the active layer never gets small once the front has stopped, a
                 stall rule: every 25 iterations the inside set is compared with the previous check,
                 and the run stops when at most max(2, 1e-4 x inside voxels) voxels changed at two
                 checks in a row (so a run goes on 25-50 iterations after its front has stopped: the
                 price of noticing it). The iteration cap (10000 in 2D, 2000 in 3D) means "not
                 converged".
  skimage-mgac   stops when the level set comes back to a state of the last 16 iterations: a fixed
                 point or a short cycle (the smoothing alternates SI.IS and IS.SI, so a stopped
                 front flickers between 2 or 4 states); the cap (3000 in 2D, 250 in 3D) means
                 "not converged".
  ours           the tool's own rule (its report's `converged`).

Times are the seconds of the segmentation alone, without reading or writing files: for ours the
report's `seconds.total` minus `seconds.reading` and `seconds.outputs` (the force images and the
evolution; the total is kept in the JSON as seconds_total), the "seconds" of TSurfacesPeers (initial level set + preprocessing + evolution) and the
wall time of skimage's preprocessing and evolution. Ratios are peer seconds / our seconds.

Topology of a label image: 2D components are 8-connected, holes are the 4-connected background
components that do not reach the border; 3D components are 26-connected, cavities the 6-connected
enclosed background components, the Euler characteristic is skimage.measure.euler_number with
connectivity 3 (26-connected foreground, the cubical complex of closed voxels), and the total genus is
components + cavities - Euler characteristic.

Cases: the phantoms of TSurfacesPhantoms (itk::PhantomShapeCatalogue, 256^2 and 96^3, 200 inside /
50 outside, blur 1, noise 20, k = 2.5, and Torus3DOblique on a 1 x 1 x 1.5 grid with a rotated
direction), Annulus2DPreserve and Torus3DPreserve (the same phantoms, ours with --topology preserve; the
peers run the free problem again), and ITK's example data:

  BrainPDWhiteMatter2D  BrainProtonDensitySlice.png, seed index (60, 116), thresholds 150-180
  BrainPDVentricle2D    BrainProtonDensitySlice.png, seed index (81, 112), thresholds 210-250
                        (the ITK Software Guide's seeds and thresholds; seed radius 5 as its
                        initial distance 5)
  T1WhiteMatter3D       KmeansTest_T1UCharRaw.nii.gz (origin (0, 254, 0), spacing 2 x 2 x 3, rotated
                        direction), seed index (74, 71, 23) = physical (148, 185, 142), radius 6 mm,
                        thresholds 90-125. Chosen by inspecting the volume: the white-matter class of
                        the example's own k-means segmentation (KmeansTest_T1KmeansPrelimSegmentation,
                        label 6) has intensities 88-113 (5th-95th percentile, median 102), grey matter
                        (label 5) 62-89 (median 76) and fat / scalp lie above 130; the seed is the voxel
                        of the 90-125 set that lies deepest (10 mm) inside it, in the left centrum
                        semiovale, and the 90-125 set there is one 26-connected piece of 62 000 voxels
                        that joins both hemispheres through the corpus callosum.

GAC sigmoid: the Guide's rule alpha = -(K1 - K2) / 6, beta = (K1 + K2) / 2, K1 the gradient on the
edges to stop at and K2 the gradient inside the object. Phantoms: K2 = the mean gradient magnitude in
the seed balls (measured by TSurfacesPeers --edge-gradient) and K1 = a third of the gradient peak of
the blurred step edge, (inside - outside) / (sqrt(2 pi) sqrt(blur^2 + sigma^2)) / 3: with the peak
itself the valley of the speed image is about two voxels wide and the propagation term leaks through
it. Brain slice: the Guide's own parameters for that structure (ventricle: sigma 1, alpha -0.5,
beta 3, propagation 2; white matter: sigma 1, alpha -0.3, beta 2, propagation 10). T1 volume:
sigma 2 mm, K1 = 3.0 and K2 = 1.4, the median gradient magnitude (after the Guide's diffusion) on the
boundary and in the eroded interior of the k-means white-matter class, so alpha = -0.27, beta = 2.2;
propagation 2.
skimage: the image divided by 255, inverse_gaussian_gradient(alpha=100, sigma=GAC sigma in physical
units, per axis in voxels), smoothing 1, balloon 1, and the balloon threshold at the gradient level
beta_sk = (K1 + K2) / 2 of the same rule on skimage's own gradient (per voxel, no diffusion; K2 from
the seed balls; on the T1 volume K1 = 8.8, the median on the k-means white-matter boundary; on the
brain slice beta_sk = the Guide's beta), i.e. threshold = 1 / sqrt(1 + alpha beta_sk / 255).

Outputs: build/benchmarks/comparison.json and build/benchmarks/comparison.md; the images, labels and
reports of every run stay under build/benchmarks/comparison/.
"""

import argparse
import json
import math
import os
import platform
import shlex
import shutil
import sys
import time

import numpy as np
import nibabel as nib
from scipy import ndimage as ndi
import skimage
import skimage.color
import skimage.io
import skimage.measure
from skimage.segmentation import inverse_gaussian_gradient, morphological_geodesic_active_contour

from benchmark_programs import ProgramError, run_checked

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
ITK_DATA = "/usr/share/doc/insighttoolkit5-examples/examples/Data"
METHODS = ["ours", "itk-threshold", "itk-gac", "itk-shi", "skimage-mgac", "itk-flood"]
# The deformable-model peers; the flood fill is the floor, not a peer to beat (it leaks and keeps noise holes).
MODEL_PEERS = ["itk-threshold", "itk-gac", "itk-shi", "skimage-mgac"]
QUICK_CASES = ["Blobs2D", "Annulus2D", "Torus3D", "BrainPDWhiteMatter2D"]


# A method failed on a case (ProgramError): recorded, and the run goes on.
CaseError = ProgramError


# --------------------------------------------------------------------------------------------------
# Cases
# --------------------------------------------------------------------------------------------------


def real_cases():
    """The ITK example-data cases: seeds as voxel indices, converted to physical points later."""
    brain = os.path.join(ITK_DATA, "BrainProtonDensitySlice.png")
    t1 = os.path.join(ITK_DATA, "KmeansTest_T1UCharRaw.nii.gz")
    return [
        {
            "name": "BrainPDWhiteMatter2D",
            "kind": "real",
            "image": brain,
            "seed_indices": [[60, 116]],
            "seed_radius": 5.0,
            "lower": 150.0,
            "upper": 180.0,
            "gac": {"sigma": 1.0, "alpha": -0.3, "beta": 2.0, "propagation": 10.0},
            "note": "ITK Software Guide: white matter, seed (60,116), thresholds 150-180",
        },
        {
            "name": "BrainPDVentricle2D",
            "kind": "real",
            "image": brain,
            "seed_indices": [[81, 112]],
            "seed_radius": 5.0,
            "lower": 210.0,
            "upper": 250.0,
            "gac": {"sigma": 1.0, "alpha": -0.5, "beta": 3.0, "propagation": 2.0},
            "note": "ITK Software Guide: ventricle, seed (81,112), thresholds 210-250",
        },
        {
            "name": "T1WhiteMatter3D",
            "kind": "real",
            "image": t1,
            "seed_indices": [[74, 71, 23]],
            "seed_radius": 6.0,
            "lower": 90.0,
            "upper": 125.0,
            # The Guide's rule with gradients measured on this volume (see the docstring).
            "gac": {"sigma": 2.0, "alpha": -0.27, "beta": 2.2, "propagation": 2.0, "skimage_edge_gradient": 8.8},
            "note": "white matter, seed chosen by inspection (see the script's docstring)",
        },
    ]


def make_phantoms(build, workdir, quick):
    """Writes the phantom cases with TSurfacesPhantoms and returns their descriptions."""
    program = os.path.join(build, "benchmarks", "TSurfacesPhantoms")
    if not os.path.exists(program):
        sys.exit(f"compare_peers.py: {program} is missing; build it with cmake --build {build}")
    casedir = os.path.join(workdir, "cases")
    os.makedirs(casedir, exist_ok=True)
    command = [program, casedir]
    if quick:
        command += ["--size2", "128", "--size3", "64"]
    output = run_checked(command, "TSurfacesPhantoms")
    names = json.loads(output.strip().splitlines()[-1])
    cases = []
    for name in names:
        with open(os.path.join(casedir, name + ".json")) as handle:
            sidecar = json.load(handle)
        intensity = sidecar["intensity"]
        cases.append(
            {
                "name": name,
                "kind": "phantom",
                "image": os.path.join(casedir, sidecar["image"]),
                "truth": os.path.join(casedir, sidecar["truth"]),
                "seeds": sidecar["seeds"],
                "seed_radius": sidecar["seed_radius"],
                "mean": intensity["mean"],
                "stddev": intensity["stddev"],
                "k": intensity["k"],
                "lower": intensity["lower"],
                "upper": intensity["upper"],
                "true_components": sidecar["components"],
                "true_holes": sidecar["holes"],
                "gac": {
                    "sigma": 1.0,
                    "edge_contrast": intensity["inside"] - intensity["outside"],
                    "blur": sidecar["blur_sigma"],
                    "propagation": 2.0,
                },
                "note": f"phantom {sidecar['phantom']}, noise {sidecar['noise_stddev']}, "
                f"blur {sidecar['blur_sigma']}",
            }
        )
    return cases


# Topology-preserving runs of ours on phantoms whose truth has a hole: the peers, which have no such mode, run
# the same free problem, so the Dice says what the preserved topology costs (a wall where the model meets itself).
PRESERVING_CASES = {"Annulus2D": "Annulus2DPreserve", "Torus3D": "Torus3DPreserve"}


def preserving_cases(phantoms):
    cases = []
    for case in phantoms:
        if case["name"] in PRESERVING_CASES:
            copy = dict(case, gac=dict(case["gac"]))
            copy["name"] = PRESERVING_CASES[case["name"]]
            copy["ours_arguments"] = ["--topology", "preserve"]
            copy["note"] = case["note"] + "; ours with --topology preserve"
            cases.append(copy)
    return cases


def complete_case(case, peers_program):
    """Adds geometry, physical seeds / seed indices and the intensity model to a case."""
    info_command = [peers_program, "info", case["image"]]
    for seed in case.get("seeds", []):
        info_command += ["--seed", ",".join(repr(float(c)) for c in seed)]
    info = json.loads(run_checked(info_command, "TSurfacesPeers info").strip().splitlines()[-1])
    dimension = info["dimension"]
    spacing = np.array(info["spacing"], dtype=float)
    origin = np.array(info["origin"], dtype=float)
    direction = np.array(info["direction"], dtype=float).reshape(dimension, dimension)
    if "seeds" not in case:
        indices = np.array(case["seed_indices"], dtype=float)
        case["seeds"] = [list(origin + direction @ (spacing * index)) for index in indices]
    else:
        case["seed_indices"] = info["seed_indices"]
    case["dimension"] = dimension
    case["size"] = info["size"]
    case["spacing"] = info["spacing"]
    case["origin"] = info["origin"]
    case["direction"] = info["direction"]
    if "mean" not in case:
        # The two-sided range [lower, upper] as the tool's statistics model, with k = 2.5.
        case["k"] = 2.5
        case["mean"] = 0.5 * (case["lower"] + case["upper"])
        case["stddev"] = (case["upper"] - case["lower"]) / (2.0 * case["k"])
    gac = case["gac"]
    if "edge_contrast" in gac:
        # A third of the peak gradient of a step of this contrast blurred by blur and by sigma.
        total = math.hypot(gac["blur"], gac["sigma"])
        gac["edge_gradient"] = gac["edge_contrast"] / (math.sqrt(2.0 * math.pi) * total) / 3.0
    return case


# --------------------------------------------------------------------------------------------------
# Images and metrics
# --------------------------------------------------------------------------------------------------


def read_array(path, dimension):
    """The voxel array in ITK index order (x fastest: array[i, j(, k)])."""
    if path.lower().endswith((".png", ".jpg", ".tif", ".tiff", ".bmp")):
        data = skimage.io.imread(path)
        if data.ndim == 3:  # a colour image: its luminance, as ITK reads it into a scalar image
            data = skimage.color.rgb2gray(data[..., :3]) * 255.0
        return np.ascontiguousarray(np.asarray(data).T)
    data = np.asarray(nib.load(path).dataobj)
    while data.ndim > dimension and data.shape[-1] == 1:
        data = data[..., 0]
    return data


def dice(a, b):
    total = int(a.sum()) + int(b.sum())
    return 1.0 if total == 0 else 2.0 * int(np.logical_and(a, b).sum()) / total


def topology(mask):
    """Connected components and holes (2D) or components, cavities, Euler characteristic, genus (3D)."""
    mask = mask.astype(bool)
    dimension = mask.ndim
    full = np.ones((3,) * dimension, dtype=bool)
    face = ndi.generate_binary_structure(dimension, 1)
    _, components = ndi.label(mask, structure=full)
    # Background components of the padded image; the one touching the padding is the outside.
    _, background = ndi.label(~np.pad(mask, 1), structure=face)
    enclosed = background - 1
    if dimension == 2:
        return {"components": int(components), "holes": int(enclosed)}
    euler = int(skimage.measure.euler_number(mask, connectivity=3))
    return {
        "components": int(components),
        "cavities": int(enclosed),
        "euler": euler,
        "genus": int(components + enclosed - euler),
    }


def seed_balls(shape, seed_indices, spacing, radius):
    """The union of the seed balls on the voxel grid (physical radius, per-axis spacing)."""
    grids = np.meshgrid(*[np.arange(n, dtype=float) for n in shape], indexing="ij")
    inside = np.zeros(shape, dtype=bool)
    for index in seed_indices:
        squared = sum(((g - c) * s) ** 2 for g, c, s in zip(grids, index, spacing))
        inside |= squared <= radius * radius
    return inside


# --------------------------------------------------------------------------------------------------
# Methods
# --------------------------------------------------------------------------------------------------


def seed_arguments(case):
    arguments = []
    for seed in case["seeds"]:
        arguments += ["--seed", ",".join(f"{c:.6f}" for c in seed)]
    return arguments + ["--seed-radius", f"{case['seed_radius']:.6f}"]


def iteration_cap(case, method):
    if method == "skimage-mgac":
        return 3000 if case["dimension"] == 2 else 250
    return 10000 if case["dimension"] == 2 else 2000


def run_ours(case, tool, rundir, threads):
    if not os.path.exists(tool):
        return {"status": "skipped", "reason": f"{tool} not built yet"}
    label = os.path.join(rundir, "ours_label.nii.gz")
    report = os.path.join(rundir, "ours_report.json")
    mesh = os.path.join(rundir, "ours_mesh.vtk")
    command = [tool, "segment", case["image"], "-o", mesh, "--label", label, "--report", report]
    command += seed_arguments(case)
    command += ["--mean", f"{case['mean']:g}", "--stddev", f"{case['stddev']:g}", "--k", f"{case['k']:g}"]
    command += case.get("ours_arguments", [])
    if threads:
        command += ["--threads", str(threads)]
    command += ["--quiet"]
    start = time.perf_counter()
    run_checked(command, "tsurfaces segment")
    wall = time.perf_counter() - start
    with open(report) as handle:
        data = json.load(handle)
    seconds = data.get("seconds", {})
    total = seconds.get("total")
    if total is None:
        raise CaseError("tsurfaces segment: the report has no seconds.total")
    # The peers' seconds leave file I/O out; the report's total has reading and writing in it.
    segmentation = total - seconds.get("reading", 0.0) - seconds.get("outputs", 0.0)
    return {
        "status": "ok",
        "command": " ".join(shlex.quote(c) for c in command),
        "label": label,
        "seconds": segmentation,
        "seconds_total": total,
        "seconds_breakdown": seconds,
        "seconds_evolution": seconds.get("evolution"),
        "seconds_process": wall,
        "iterations": data.get("deformation_steps"),
        "converged": data.get("converged"),
        "report": {k: data.get(k) for k in ("components", "contours", "euler_characteristic", "cell_size")},
    }


def run_itk(case, method, program, rundir, threads):
    label = os.path.join(rundir, method + "_label.nii.gz")
    subcommands = {"itk-threshold": "threshold-levelset", "itk-shi": "shi-levelset", "itk-flood": "connected-threshold"}
    if method in subcommands:
        command = [program, subcommands[method], case["image"], label]
        command += seed_arguments(case)
        command += ["--lower", f"{case['lower']:g}", "--upper", f"{case['upper']:g}"]
    else:
        gac = case["gac"]
        command = [program, "geodesic-levelset", case["image"], label]
        command += seed_arguments(case)
        command += ["--sigma", f"{gac['sigma']:g}", "--propagation", f"{gac['propagation']:g}"]
        if "edge_gradient" in gac:
            command += ["--edge-gradient", f"{gac['edge_gradient']:.6g}"]
        else:
            command += ["--alpha", f"{gac['alpha']:g}", "--beta", f"{gac['beta']:g}"]
    if method != "itk-flood":
        command += ["--iterations", str(iteration_cap(case, method))]
    if method in ("itk-threshold", "itk-gac"):
        command += ["--max-rms", "0.002"]
    if threads:
        command += ["--threads", str(threads)]
    data = json.loads(run_checked(command, method).strip().splitlines()[-1])
    record = {
        "status": "ok",
        "command": " ".join(shlex.quote(c) for c in command),
        "label": label,
        "seconds": data["seconds"],
        "seconds_evolution": data["seconds_evolution"],
        "iterations": int(data["iterations"]),
        "converged": bool(data["converged"]),
        "stopped_by": data.get("stopped_by"),
    }
    for key in ("alpha", "beta", "inside_gradient", "rms_change"):
        if key in data:
            record[key] = data[key]
    return record


def run_skimage(case, rundir):
    dimension = case["dimension"]
    image = read_array(case["image"], dimension).astype(np.float64) / 255.0
    spacing = np.array(case["spacing"], dtype=float)
    gac = case["gac"]
    cap = iteration_cap(case, "skimage-mgac")
    alpha = 100.0

    class Stop(Exception):
        pass

    # The evolution has stopped when the level set comes back to a state of the last PERIOD
    # iterations: a fixed point, or a short cycle (balloon, attachment and the alternating SI.IS /
    # IS.SI smoothing make a stopped front flicker with a period of 2 or 4). States are compared by
    # a hash of their packed bits, confirmed by an exact comparison.
    period = 16
    history = {"iterations": -1, "recent": [], "final": None, "period": None}

    def watch(level_set):
        history["iterations"] += 1
        current = np.packbits(level_set.astype(bool))
        key = hash(current.tobytes())
        for age, (old_key, old) in enumerate(reversed(history["recent"]), start=1):
            if old_key == key and np.array_equal(old, current):
                history["final"] = level_set.astype(bool)
                history["period"] = age
                raise Stop()
        history["recent"].append((key, current))
        del history["recent"][:-period]
        history["final"] = level_set.astype(bool)

    start = time.perf_counter()
    sigma = gac["sigma"] / spacing
    gimage = inverse_gaussian_gradient(image, alpha=alpha, sigma=sigma)
    init = seed_balls(image.shape, case["seed_indices"], spacing, case["seed_radius"])
    # The balloon pushes where the gradient is below beta_sk, placed by the Guide's rule on skimage's
    # own gradient (per voxel, no diffusion): beta_sk = (K1 + K2) / 2, K2 the mean gradient in the
    # seed balls, K1 the case's edge gradient (physical units, converted with the smallest spacing)
    # or, on the brain slice, beta_sk = the Guide's beta.
    gradient = 255.0 * (1.0 / np.square(gimage) - 1.0) / alpha
    inside_gradient = float(gradient[init].mean())
    if "skimage_edge_gradient" in gac:
        beta = 0.5 * (gac["skimage_edge_gradient"] + inside_gradient)
    elif "edge_gradient" in gac:
        beta = 0.5 * (gac["edge_gradient"] * float(spacing.min()) + inside_gradient)
    else:
        beta = gac["beta"] * float(spacing.min())
    threshold = 1.0 / math.sqrt(1.0 + alpha * beta / 255.0)
    converged = False
    try:
        morphological_geodesic_active_contour(
            gimage, cap, init_level_set=init, smoothing=1, threshold=threshold, balloon=1, iter_callback=watch
        )
    except Stop:
        converged = True
    seconds = time.perf_counter() - start
    label = history["final"]
    path = os.path.join(rundir, "skimage-mgac_label.npy")
    np.save(path, label)
    return {
        "status": "ok",
        "label": path,
        "seconds": seconds,
        "iterations": history["iterations"],
        "converged": converged,
        "stopped_by": (f"cycle of period {history['period']}" if history["period"] > 1 else "fixed point")
        if converged
        else "iterations",
        "threshold": threshold,
        "beta_voxel": beta,
        "inside_gradient": inside_gradient,
        "alpha": alpha,
        "sigma_voxels": [float(s) for s in sigma],
    }


# --------------------------------------------------------------------------------------------------
# One case
# --------------------------------------------------------------------------------------------------


def run_case(case, args, paths):
    rundir = os.path.join(paths["workdir"], "runs", case["name"])
    os.makedirs(rundir, exist_ok=True)
    results = {}
    for method in METHODS:
        if method not in args.methods:
            results[method] = {"status": "skipped", "reason": "not selected"}
            continue
        try:
            if method == "ours":
                run = lambda: run_ours(case, paths["tool"], rundir, args.threads)
            elif method.startswith("itk-"):
                run = lambda: run_itk(case, method, paths["peers"], rundir, args.threads)
            else:
                run = lambda: run_skimage(case, rundir)
            # The fastest of --repeat runs: the one least disturbed by the machine (the result is the same).
            # scikit-image, the slowest by far, runs once.
            repeats = 1 if method == "skimage-mgac" else args.repeat
            results[method] = min((run() for _ in range(repeats)), key=lambda record: record["seconds"])
            results[method]["runs"] = repeats
        except CaseError as error:
            results[method] = {"status": "failed", "reason": str(error)}
        report_progress(case, method, results[method])

    dimension = case["dimension"]
    truth = None
    if case.get("truth"):
        truth = read_array(case["truth"], dimension) > 0
        case["truth_topology"] = topology(truth)
        case["truth_voxels"] = int(truth.sum())
    labels = {}
    for method, record in results.items():
        if record.get("status") != "ok":
            continue
        path = record["label"]
        labels[method] = (np.load(path) if path.endswith(".npy") else read_array(path, dimension)) > 0
        if labels[method].shape != tuple(case["size"]):
            record["status"] = "failed"
            record["reason"] = f"label shape {labels[method].shape} != image size {tuple(case['size'])}"
            del labels[method]
    for method, mask in labels.items():
        record = results[method]
        record["voxels"] = int(mask.sum())
        record["topology"] = topology(mask)
        if truth is not None:
            record["dice_truth"] = dice(mask, truth)
        if "ours" in labels and method != "ours":
            record["dice_ours"] = dice(mask, labels["ours"])
        ours_seconds = results.get("ours", {}).get("seconds")
        if method != "ours" and ours_seconds:
            record["ratio"] = record["seconds"] / ours_seconds
    case["results"] = results
    if args.pictures:
        picture = os.path.join(paths["workdir"], "pictures", case["name"] + ".png")
        os.makedirs(os.path.dirname(picture), exist_ok=True)
        save_picture(case, labels, truth, picture)
    return case


def report_progress(case, method, record):
    if record.get("status") == "ok":
        text = f"{record['seconds']:.3f} s, {record.get('iterations')} it, converged={record.get('converged')}"
    else:
        text = f"{record.get('status')}: {record.get('reason')}"
    print(f"  {case['name']:<22} {method:<14} {text}", flush=True)


def save_picture(case, labels, truth, path):
    """The image with each method's contour, for a visual check. 3D: the slice through the first seed
    across the last axis, and below it the projections along that axis (mean image, union of masks)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    image = read_array(case["image"], case["dimension"]).astype(float)
    panels = [("truth", truth)] if truth is not None else []
    panels += [(m, labels[m]) for m in METHODS if m in labels]
    if not panels:
        return
    if case["dimension"] == 3:
        k = int(round(case["seed_indices"][0][2]))
        rows = [
            (f"slice k={k}", image[:, :, k], [(n, m[:, :, k]) for n, m in panels]),
            ("projection", image.mean(axis=2), [(n, m.any(axis=2)) for n, m in panels]),
        ]
    else:
        rows = [("", image, panels)]
    # Pixels are shown square: the aspect follows the spacing of the two axes shown.
    aspect = case["spacing"][1] / case["spacing"][0]
    figure, axes = plt.subplots(len(rows), len(panels), figsize=(3.2 * len(panels), 3.4 * len(rows)), squeeze=False)
    for row, (title, background, masks) in zip(axes, rows):
        for axis, (name, mask) in zip(row, masks):
            axis.imshow(background.T, cmap="gray", origin="lower", aspect=aspect)
            if mask.any():
                axis.contour(mask.T.astype(float), levels=[0.5], colors="r", linewidths=0.8)
            axis.set_title(f"{name} {title}".strip(), fontsize=9)
            axis.set_axis_off()
    figure.suptitle(case["name"], fontsize=10)
    figure.tight_layout()
    figure.savefig(path, dpi=80)
    plt.close(figure)


# --------------------------------------------------------------------------------------------------
# Output
# --------------------------------------------------------------------------------------------------


def fmt(value, digits=3):
    if value is None:
        return "–"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.{digits}f}"
    return str(value)


def topology_text(top, dimension):
    if not top:
        return "–"
    if dimension == 2:
        return f"{top['components']} / {top['holes']}"
    return f"{top['components']} / {top['genus']} (χ {top['euler']}, cav {top['cavities']})"


def markdown(cases, meta):
    lines = [
        "# TSurfaces side by side with its peers",
        "",
        f"Machine: {meta['machine']}; {meta['cpus']} CPUs; ITK threads: {meta['threads'] or 'default'}; "
        f"scikit-image {meta['skimage']}; run {meta['date']}{' (quick)' if meta['quick'] else ''}; "
        f"fastest of {meta.get('repeat', 1)} run(s) for ours and the ITK peers, one for scikit-image.",
        "",
        "Seconds: the segmentation alone (no file I/O). ratio = peer seconds / ours. "
        "Topology: 2D components / holes (8/4-connected); 3D components / genus "
        "(26/6-connected, genus = components + cavities − χ).",
        "",
        "| case | method | seconds | ratio | iterations | converged | Dice vs ours | Dice vs truth | topology | voxels |",
        "|---|---|---:|---:|---:|---|---:|---:|---|---:|",
    ]
    for case in cases:
        dimension = case["dimension"]
        if case.get("truth_topology"):
            lines.append(
                f"| {case['name']} | *truth* | | | | | | | "
                f"{topology_text(case['truth_topology'], dimension)} | {case['truth_voxels']} |"
            )
        for method in METHODS:
            record = case["results"].get(method, {})
            if record.get("status") != "ok":
                lines.append(f"| {case['name']} | {method} | {record.get('status', '–')}: {record.get('reason', '')} |||||||")
                continue
            lines.append(
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |".format(
                    case["name"],
                    method,
                    fmt(record["seconds"]),
                    fmt(record.get("ratio"), 1),
                    fmt(record.get("iterations")),
                    fmt(record.get("converged")) + (f" ({record['stopped_by']})" if record.get("stopped_by") else ""),
                    fmt(record.get("dice_ours")),
                    fmt(record.get("dice_truth")),
                    topology_text(record.get("topology"), dimension),
                    record.get("voxels", "–"),
                )
            )
    lines += ["", "## Summary", ""]
    lines += summary_lines(cases)
    lines += ["", "## Invocations", ""]
    for case in cases:
        lines.append(f"- **{case['name']}** ({case.get('note', '')}):")
        for method in METHODS:
            command = case["results"].get(method, {}).get("command")
            if command:
                lines.append(f"  - {method}: `{command.replace(REPO + '/', '')}`")
        sk = case["results"].get("skimage-mgac", {})
        if sk.get("status") == "ok":
            lines.append(
                f"  - skimage-mgac: inverse_gaussian_gradient(I/255, alpha={sk['alpha']:g}, sigma={sk['sigma_voxels']}), "
                f"morphological_geodesic_active_contour(smoothing=1, balloon=1, threshold={sk['threshold']:.4f})"
            )
    return "\n".join(lines) + "\n"


def summary_lines(cases):
    lines = ["| dimension | method | cases | total seconds | geometric mean ratio | mean Dice vs truth |", "|---|---|---:|---:|---:|---:|"]
    for dimension in (2, 3):
        for method in METHODS:
            records = [c["results"][method] for c in cases if c["dimension"] == dimension and c["results"].get(method, {}).get("status") == "ok"]
            if not records:
                continue
            ratios = [r["ratio"] for r in records if r.get("ratio")]
            dices = [r["dice_truth"] for r in records if "dice_truth" in r]
            geo = math.exp(sum(math.log(r) for r in ratios) / len(ratios)) if ratios else None
            lines.append(
                f"| {dimension}D | {method} | {len(records)} | {sum(r['seconds'] for r in records):.2f} | "
                f"{fmt(geo, 1)} | {fmt(sum(dices) / len(dices)) if dices else '–'} |"
            )
    lines += ["", "Against the fastest deformable-model peer of each case (the flood fill excluded); the targets of issues 13 "
              "and 14 are 3x in 2D and 10x in 3D, at Dice within 0.01 of the best peer's:", ""]
    lines += fastest_peer_lines(cases)
    return lines


def fastest_peer_lines(cases):
    lines = ["| case | ours s | fastest peer | its s | ratio | ours Dice | best peer Dice | target |",
             "|---|---:|---|---:|---:|---:|---:|---|"]
    for case in cases:
        results = case["results"]
        ours = results.get("ours", {})
        peers = [(m, results[m]) for m in MODEL_PEERS if results.get(m, {}).get("status") == "ok"]
        if ours.get("status") != "ok" or not peers:
            continue
        name, fastest = min(peers, key=lambda item: item[1]["seconds"])
        dices = [r["dice_truth"] for _, r in peers if "dice_truth" in r]
        best = max(dices) if dices else None
        ratio = fastest["seconds"] / ours["seconds"]
        wanted = 3.0 if case["dimension"] == 2 else 10.0
        met = ratio >= wanted and (best is None or ours.get("dice_truth", 0.0) >= best - 0.01)
        lines.append(f"| {case['name']} | {fmt(ours['seconds'])} | {name} | {fmt(fastest['seconds'])} | {fmt(ratio, 1)} | "
                     f"{fmt(ours.get('dice_truth'))} | {fmt(best)} | {'met' if met else 'not met'} |")
    return lines


def print_table(cases):
    header = f"{'case':<22} {'method':<14} {'seconds':>8} {'ratio':>6} {'iter':>6} {'conv':>4} {'Dice/ours':>9} {'Dice/truth':>10}  topology"
    print("\n" + header + "\n" + "-" * len(header))
    for case in cases:
        dimension = case["dimension"]
        if case.get("truth_topology"):
            print(f"{case['name']:<22} {'truth':<14} {'':>8} {'':>6} {'':>6} {'':>4} {'':>9} {'':>10}  {topology_text(case['truth_topology'], dimension)}")
        for method in METHODS:
            record = case["results"].get(method, {})
            if record.get("status") != "ok":
                print(f"{case['name']:<22} {method:<14} {record.get('status', '-')}: {record.get('reason', '')}")
                continue
            print(
                f"{case['name']:<22} {method:<14} {fmt(record['seconds']):>8} {fmt(record.get('ratio'), 1):>6} "
                f"{fmt(record.get('iterations')):>6} {fmt(record.get('converged')):>4} {fmt(record.get('dice_ours')):>9} "
                f"{fmt(record.get('dice_truth')):>10}  {topology_text(record.get('topology'), dimension)}"
            )


# --------------------------------------------------------------------------------------------------
# Main
# --------------------------------------------------------------------------------------------------


def resolve_build(build):
    if os.path.isabs(build):
        return build
    for base in (os.getcwd(), REPO):
        candidate = os.path.abspath(os.path.join(base, build))
        if os.path.isdir(candidate):
            return candidate
    return os.path.abspath(os.path.join(REPO, build))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", default="build", help="the CMake build tree (default: build)")
    parser.add_argument("--cases", default="", help="comma-separated case names (default: all)")
    parser.add_argument("--quick", action="store_true", help="a few small cases, for a smoke run")
    parser.add_argument("--methods", default=",".join(METHODS), help="comma-separated subset of " + ",".join(METHODS))
    parser.add_argument("--pictures", action="store_true", help="save a contour picture per case (matplotlib)")
    parser.add_argument("--threads", type=int, default=0, help="threads for ours and ITK (default: their default)")
    parser.add_argument("--repeat", type=int, default=1,
                        help="runs of ours and the ITK peers per case, the fastest kept (default: 1)")
    args = parser.parse_args()
    args.methods = [m for m in args.methods.split(",") if m]
    if args.repeat < 1:
        parser.error("--repeat must be at least 1")
    unknown = [m for m in args.methods if m not in METHODS]
    if unknown:
        parser.error(f"unknown methods: {', '.join(unknown)}")

    build = resolve_build(args.build)
    outdir = os.path.join(build, "benchmarks")
    paths = {
        "workdir": os.path.join(outdir, "comparison"),
        "tool": os.path.join(build, "tools", "tsurfaces", "tsurfaces"),
        "peers": os.path.join(outdir, "TSurfacesPeers"),
    }
    if not os.path.exists(paths["peers"]):
        sys.exit(f"compare_peers.py: {paths['peers']} is missing; build it with cmake --build {build}")
    runs = os.path.join(paths["workdir"], "runs")
    if os.path.isdir(runs):
        shutil.rmtree(runs)

    wanted = [c for c in args.cases.split(",") if c] or (QUICK_CASES if args.quick else [])
    phantoms = make_phantoms(build, paths["workdir"], args.quick)
    cases = phantoms + preserving_cases(phantoms) + real_cases()
    if wanted:
        known = {c["name"] for c in cases}
        missing = [w for w in wanted if w not in known]
        if missing:
            sys.exit(f"compare_peers.py: unknown cases {', '.join(missing)}; known: {', '.join(sorted(known))}")
        cases = [c for c in cases if c["name"] in wanted]
    if not os.path.exists(paths["tool"]):
        print(f"note: {paths['tool']} is missing; 'ours' is skipped (ratios and Dice vs ours need it)")

    start = time.perf_counter()
    done = []
    for case in cases:
        try:
            complete_case(case, paths["peers"])
        except CaseError as error:
            print(f"  {case['name']}: skipped: {error}")
            continue
        done.append(run_case(case, args, paths))
    elapsed = time.perf_counter() - start

    meta = {
        "machine": f"{platform.node()} {platform.machine()} {platform.processor() or ''}".strip(),
        "cpus": os.cpu_count(),
        "threads": args.threads,
        "skimage": skimage.__version__,
        "numpy": np.__version__,
        "date": time.strftime("%Y-%m-%d %H:%M:%S"),
        "quick": args.quick,
        "repeat": args.repeat,
        "wall_seconds": elapsed,
    }
    print_table(done)
    print("\n" + "\n".join(summary_lines(done)))
    document = {"meta": meta, "methods": METHODS, "cases": done}
    with open(os.path.join(outdir, "comparison.json"), "w") as handle:
        json.dump(document, handle, indent=2, default=float)
    with open(os.path.join(outdir, "comparison.md"), "w") as handle:
        handle.write(markdown(done, meta))
    print(f"\nwrote {os.path.join(outdir, 'comparison.json')} and comparison.md ({elapsed:.0f} s)")


if __name__ == "__main__":
    main()
