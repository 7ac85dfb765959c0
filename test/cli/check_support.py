"""What the tool's Python checks (test/cli/check_*.py) share: recording a failed check and going on, and the
phantoms of TSurfacesPhantoms with the segment arguments of each."""

import argparse
import json
import os
import subprocess

FAILURES = []


def check(condition, message):
    """Records `message` as a failure unless `condition` holds; returns the condition."""
    if not condition:
        FAILURES.append(message)
        print("FAIL: " + message)
    return condition


def phantom_check_arguments():
    """The command line of a check on the phantoms: --tool, --phantoms (TSurfacesPhantoms) and --workdir."""
    parser = argparse.ArgumentParser()
    parser.add_argument("--tool", required=True)
    parser.add_argument("--phantoms", required=True)
    parser.add_argument("--workdir", required=True)
    return parser.parse_args()


def phantom_sidecars(phantoms, workdir, names=None):
    """Writes TSurfacesPhantoms' cases into `workdir`/cases and yields (that directory, name, sidecar) for each case,
    or for those of `names`."""
    cases = os.path.join(workdir, "cases")
    os.makedirs(cases, exist_ok=True)
    listing = subprocess.run([phantoms, cases], check=True, capture_output=True, text=True).stdout
    for name in names or json.loads(listing.strip().splitlines()[-1]):
        with open(os.path.join(cases, name + ".json")) as handle:
            yield cases, name, json.load(handle)


def phantom_arguments(sidecar):
    """`tsurfaces segment`'s seeds and intensity model for a phantom, from its sidecar (the case's .json)."""
    arguments = []
    for seed in sidecar["seeds"]:
        arguments += ["--seed", ",".join(f"{c:.6f}" for c in seed)]
    intensity = sidecar["intensity"]
    return arguments + ["--seed-radius", f"{sidecar['seed_radius']:.6f}", "--mean", f"{intensity['mean']:g}",
                        "--stddev", f"{intensity['stddev']:g}", "--k", f"{intensity['k']:g}"]
