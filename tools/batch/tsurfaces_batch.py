#!/usr/bin/python3
"""tsurfaces-batch: a cohort of `tsurfaces segment` runs from a manifest, on Dask.

    tsurfaces-batch MANIFEST.csv|MANIFEST.json [--output-dir DIR] [--summary SUMMARY.csv]
        [--scheduler ADDRESS | --workers N] [--threads-per-case T] [--tool TSURFACES]
        [--timeout SECONDS] [--force] [--quiet]

Every case of the manifest (an image, its seeds, an intensity model, any other `segment` option by its long
name, and where its mesh, label image and report go) becomes one Dask task that runs the `tsurfaces segment`
command. Without --scheduler the program starts a LocalCluster (worker processes, one thread each) and closes
it at the end; with --scheduler it sends the tasks to that cluster, whose workers must see the same files.

A case is skipped when its report exists and parses and the fingerprint stored beside it (REPORT's name with
`.batch.json`) matches the case's command line, the tool's version and the size and time of its input files;
--force runs every case again. A case that fails is recorded with its exit code and the last line of its
stderr (the whole stderr goes to `.stderr.txt` beside the report); the others go on, and the program exits
with 1. A manifest that cannot be read or holds a bad case is one line on stderr and exit 2, before anything
runs. The summary (CSV, and a Markdown table on stdout) has one row per case with its topology from the report.

docs/command-line.md, "Cohorts: tsurfaces-batch", describes the manifest.
"""

import argparse
import csv
import datetime
import hashlib
import json
import logging
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import uuid

PROGRAM = "tsurfaces-batch"

# The manifest's own fields (after normalising a key: lower case, "_" as "-"). Every other key is a long option
# of `tsurfaces segment`.
FIELD_ALIASES = {
    "id": "id",
    "case": "id",
    "image": "image",
    "input": "image",
    "seeds": "seeds",
    "seeds-file": "seeds-file",
    "seed-file": "seeds-file",
    "mean": "mean",
    "stddev": "stddev",
    "k": "k",
    "threshold": "threshold",
    "estimate": "estimate",
    "estimate-statistics": "estimate",
    "mesh": "mesh",
    "output": "mesh",
    "label": "label",
    "report": "report",
    "overlay": "overlay",
}
OUTPUT_FIELDS = ("mesh", "label", "report", "overlay")
INTENSITY_FIELDS = ("mean", "stddev", "k", "threshold", "estimate")

# Options the program sets itself, or that are not `segment` options, with what to use instead.
RESERVED_OPTIONS = {
    "o": "the mesh field",
    "seed": "the seeds field",
    "quiet": "nothing (the program always passes --quiet)",
    "help": "nothing",
    "version": "nothing",
    "xml": "nothing",
    "list": "nothing",
    "markdown": "nothing",
    "markdown-flags": "nothing",
}
# Options whose values are files the case reads, or writes: relative paths resolve against the manifest's folder.
INPUT_PATH_OPTIONS = ("seed-mask", "forbid-mask")
OUTPUT_PATH_OPTIONS = ("cells-out",)

SUMMARY_COLUMNS = [
    "id", "status", "exit_code", "seconds", "dimension", "components", "holes", "genus", "euler_characteristic",
    "area", "volume", "converged", "deformation_steps", "tool_seconds", "mesh", "label", "report", "overlay",
    "message",
]
TABLE_COLUMNS = [
    "id", "status", "exit_code", "seconds", "dimension", "components", "holes", "genus", "euler_characteristic",
    "area", "volume", "converged", "deformation_steps", "mesh", "message",
]

TRUE_WORDS = ("true", "yes", "on", "1")
FALSE_WORDS = ("false", "no", "off", "0")
SWITCH_WORDS = ("true", "false", "yes", "no")


class ManifestError(Exception):
    """A manifest that cannot be run: reported as one line, exit 2."""


class UsageError(Exception):
    """A command line or a tool that cannot be used: one line, exit 2."""


# ----------------------------------------------------------------------------------------------------------------
# The task a Dask worker runs. It uses only the standard library and what it is given, so that it pickles by
# value to any worker that sees the same files.
# ----------------------------------------------------------------------------------------------------------------


def run_case(spec):
    """Runs one `tsurfaces segment` command; returns the case's id, exit code, wall seconds and message. On
    success writes the fingerprint file beside the report; on failure the tool's stderr beside it."""
    started = time.monotonic()
    result = {"id": spec["id"], "exit_code": None, "seconds": 0.0, "message": "", "worker_host": os.uname()[1]}
    for stale in (spec["sidecar"], spec["stderr_file"]):
        try:
            os.remove(stale)
        except FileNotFoundError:
            pass
    for path in spec["outputs"].values():
        os.makedirs(os.path.dirname(path), exist_ok=True)
    command = [spec["tool"]] + spec["arguments"]
    try:
        process = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                   stderr=subprocess.PIPE)
    except OSError as error:
        result["exit_code"] = 127
        result["message"] = "cannot run {}: {}".format(spec["tool"], error.strerror)
        result["seconds"] = time.monotonic() - started
        return result
    # The worker keeps its running tools where stop_cases finds them when the batch is interrupted.
    running = running_processes()
    running[spec["id"]] = process
    timed_out = False
    try:
        stdout, stderr = process.communicate(timeout=spec["timeout"])
    except subprocess.TimeoutExpired:
        # SIGTERM first: the tool removes the files it was writing when it is terminated.
        timed_out = True
        process.terminate()
        try:
            stdout, stderr = process.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            process.kill()
            stdout, stderr = process.communicate()
    finally:
        running.pop(spec["id"], None)
    result["seconds"] = time.monotonic() - started
    result["exit_code"] = process.returncode
    stderr_text = stderr.decode("utf-8", "replace")
    lines = [line.strip() for line in stderr_text.splitlines() if line.strip()]
    if timed_out:
        result["message"] = "timed out after {:g} s".format(spec["timeout"])
    elif process.returncode < 0:
        result["message"] = "killed by signal {}".format(-process.returncode)
        if lines:
            result["message"] += ": " + lines[-1]
    elif lines:
        result["message"] = lines[-1]
    if process.returncode == 0 and not timed_out:
        try:
            with open(spec["outputs"]["report"], encoding="utf-8") as stream:
                if not isinstance(json.load(stream), dict):
                    raise ValueError("not a JSON object")
        except (OSError, ValueError) as error:
            result["exit_code"] = 1
            result["message"] = "the tool exited with 0 but its report cannot be read: {}".format(error)
    if result["exit_code"] == 0:
        record = {
            "fingerprint": spec["fingerprint"],
            "id": spec["id"],
            "command": command,
            "inputs": spec["inputs"],
            "tool_version": spec["tool_version"],
            "exit_code": 0,
            "seconds": result["seconds"],
            "finished": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
            "host": result["worker_host"],
        }
        temporary = spec["sidecar"] + ".tmp-" + uuid.uuid4().hex[:8]
        with open(temporary, "w", encoding="utf-8") as stream:
            json.dump(record, stream, indent=1)
            stream.write("\n")
        os.replace(temporary, spec["sidecar"])
    else:
        with open(spec["stderr_file"], "wb") as stream:
            stream.write(stderr + (b"" if not stdout else b"\n--- stdout ---\n" + stdout))
    return result


def running_processes():
    """The tool processes this Dask worker runs now, by case id (an attribute of the worker; a plain dict outside
    a worker)."""
    try:
        from distributed import get_worker
        worker = get_worker()
    except (ImportError, ValueError):
        return {}
    if not hasattr(worker, "tsurfaces_batch_processes"):
        worker.tsurfaces_batch_processes = {}
    return worker.tsurfaces_batch_processes


def stop_cases(dask_worker):
    """Run on every worker by Client.run when the batch is interrupted: terminates this batch's running tools
    (SIGTERM: each removes the files it was writing); their cases count as unfinished."""
    stopped = []
    for case_id, process in list(getattr(dask_worker, "tsurfaces_batch_processes", {}).items()):
        if process.poll() is None:
            process.terminate()
            stopped.append(case_id)
    return stopped


# ----------------------------------------------------------------------------------------------------------------
# The manifest.
# ----------------------------------------------------------------------------------------------------------------


def normalise_key(key):
    return str(key).strip().lower().replace("_", "-")


def read_manifest(path):
    """The manifest's cases as (where, {normalised key: value}) pairs; `where` names the line or the entry."""
    try:
        with open(path, encoding="utf-8-sig", newline="") as stream:
            text = stream.read()
    except OSError as error:
        raise ManifestError("cannot read the manifest {}: {}".format(path, error.strerror))
    except UnicodeDecodeError:
        raise ManifestError("the manifest {} is not UTF-8 text".format(path))
    if path.lower().endswith(".json") or text.lstrip().startswith(("[", "{")):
        return read_json_manifest(path, text)
    return read_csv_manifest(path, text)


def read_csv_manifest(path, text):
    rows = [row for row in csv.reader(text.splitlines())]
    # Blank lines and lines whose first cell starts with '#' are comments, as is everything before the header.
    numbered = [(number, row) for number, row in enumerate(rows, 1)
                if any(cell.strip() for cell in row) and not row[0].lstrip().startswith("#")]
    if not numbered:
        raise ManifestError("the manifest {} has no header and no case".format(path))
    header_line, header = numbered[0]
    keys = [normalise_key(cell) for cell in header]
    for index, key in enumerate(keys):
        if not key:
            raise ManifestError("{} line {}: column {} has no name".format(path, header_line, index + 1))
        if keys.index(key) != index:
            raise ManifestError("{} line {}: two columns are named '{}'".format(path, header_line, key))
    if "id" not in [FIELD_ALIASES.get(key) for key in keys]:
        raise ManifestError("{} line {}: the header has no 'id' column (the header is the first line that is "
                            "not a comment)".format(path, header_line))
    cases = []
    for number, row in numbered[1:]:
        if len(row) > len(keys):
            raise ManifestError("{} line {}: {} cells, the header has {} columns".format(
                path, number, len(row), len(keys)))
        values = {}
        for key, cell in zip(keys, row):
            cell = cell.strip()
            if cell:
                values[key] = cell
        cases.append(("{} line {}".format(path, number), values, "csv"))
    if not cases:
        raise ManifestError("the manifest {} has a header but no case".format(path))
    return cases


def flatten_json_case(where, entry):
    if not isinstance(entry, dict):
        raise ManifestError("{}: a case is a JSON object, not {}".format(where, type(entry).__name__))
    values = {}

    def put(key, value):
        key = normalise_key(key)
        if key in values:
            raise ManifestError("{}: '{}' is given twice".format(where, key))
        values[key] = value

    for key, value in entry.items():
        group = normalise_key(key)
        if group == "intensity" and isinstance(value, str):
            if normalise_key(value) not in ("estimate", "estimate-statistics"):
                raise ManifestError("{}: intensity \"{}\": a string may only be \"estimate\"; give {{\"mean\", "
                                    "\"stddev\", \"k\"}} or {{\"threshold\"}}".format(where, value))
            put("estimate", True)
        elif group in ("intensity", "parameters", "outputs"):
            if not isinstance(value, dict):
                raise ManifestError("{}: '{}' must be a JSON object".format(where, key))
            for inner_key, inner_value in value.items():
                if group == "outputs" and FIELD_ALIASES.get(normalise_key(inner_key)) not in OUTPUT_FIELDS:
                    raise ManifestError("{}: outputs holds '{}'; outputs are mesh, label, report and overlay"
                                        .format(where, inner_key))
                put(inner_key, inner_value)
        else:
            put(key, value)
    return values


def read_json_manifest(path, text):
    try:
        document = json.loads(text)
    except ValueError as error:
        raise ManifestError("the manifest {} is not valid JSON: {}".format(path, error))
    defaults = {}
    if isinstance(document, dict):
        unknown = set(document) - {"cases", "defaults"}
        if unknown:
            raise ManifestError("the manifest {} has '{}' at the top; it holds \"cases\" and \"defaults\""
                                .format(path, sorted(unknown)[0]))
        if "defaults" in document:
            defaults = flatten_json_case(path + " defaults", document["defaults"])
        document = document.get("cases")
    if not isinstance(document, list):
        raise ManifestError("the manifest {} must be a list of cases or {{\"cases\": [...], \"defaults\": {{...}}}}"
                            .format(path))
    if not document:
        raise ManifestError("the manifest {} has no case".format(path))
    cases = []
    for index, entry in enumerate(document):
        where = "{} case {}".format(path, index + 1)
        own = flatten_json_case(where, entry)
        values = dict(defaults)
        # A case's intensity model replaces the defaults' whole (their k too), not field by field.
        if any(FIELD_ALIASES.get(key) in ("mean", "stddev", "threshold", "estimate") for key in own):
            values = {key: value for key, value in values.items()
                      if FIELD_ALIASES.get(key) not in INTENSITY_FIELDS}
        for key, value in own.items():
            values[key] = value
        # null means "not given", also to take a default back.
        cases.append((where, {key: value for key, value in values.items() if value is not None}, "json"))
    return cases


def as_list(where, key, value, style):
    """A repeatable value: a JSON list, or a CSV cell whose items are separated by ';'."""
    if isinstance(value, list):
        items = value
    elif style == "csv" or isinstance(value, str):
        items = [item.strip() for item in str(value).split(";")]
    else:
        items = [value]
    for item in items:
        if isinstance(item, (dict, bool)) or item is None or item == "":
            raise ManifestError("{}: '{}' has an empty or malformed item".format(where, key))
    return items


def as_number(where, key, value):
    if isinstance(value, bool):
        raise ManifestError("{}: {} is {}, not a number".format(where, key, value))
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ManifestError("{}: {} \"{}\" is not a number".format(where, key, value))
    if not math.isfinite(number):
        raise ManifestError("{}: {} \"{}\" is not a finite number".format(where, key, value))
    return format_number(value)


def format_number(value):
    if isinstance(value, float):
        return repr(value)
    return str(value).strip()


def as_bool(where, key, value):
    if isinstance(value, bool):
        return value
    word = str(value).strip().lower()
    if word in TRUE_WORDS:
        return True
    if word in FALSE_WORDS:
        return False
    raise ManifestError("{}: {} \"{}\" is neither true nor false".format(where, key, value))


def parse_point(where, text):
    if isinstance(text, list):
        coordinates = text
    else:
        coordinates = [item.strip() for item in str(text).split(",")]
    if len(coordinates) not in (2, 3):
        raise ManifestError("{}: the seed \"{}\" needs 2 or 3 coordinates".format(where, text))
    numbers = []
    for coordinate in coordinates:
        if isinstance(coordinate, bool):
            coordinate = "bad"
        try:
            number = float(coordinate)
        except (TypeError, ValueError):
            raise ManifestError("{}: the seed \"{}\" is not x,y[,z] in numbers".format(where, text))
        if not math.isfinite(number):
            raise ManifestError("{}: the seed \"{}\" is not finite".format(where, text))
        numbers.append(coordinate)
    return ",".join(format_number(number) for number in numbers)


def parse_seeds(where, value, style):
    if isinstance(value, list):
        # A list of points, each "x,y[,z]" or [x, y(, z)]; or one point given as a list of numbers.
        if value and all(isinstance(item, (int, float)) and not isinstance(item, bool) for item in value):
            return [parse_point(where, value)]
        return [parse_point(where, item) for item in value]
    items = [item for item in re.split(r"[;\s]+", str(value).strip()) if item]
    if not items:
        raise ManifestError("{}: seeds is empty".format(where))
    return [parse_point(where, item) for item in items]


def resolve(base, path):
    path = os.path.expanduser(str(path))
    return os.path.normpath(path if os.path.isabs(path) else os.path.join(base, path))


def file_identity(path):
    status = os.stat(path)
    return {"path": path, "size": status.st_size, "mtime_ns": status.st_mtime_ns}


def build_case(where, values, style, context):
    """The case's command line, outputs and fingerprint from a manifest entry, or a ManifestError."""
    base, output_dir, options = context["manifest_dir"], context["output_dir"], context["options"]
    fields, parameters = {}, []
    for key, value in values.items():
        field = FIELD_ALIASES.get(key)
        if field is not None:
            if field in fields:
                raise ManifestError("{}: '{}' is given twice (under two names)".format(where, field))
            fields[field] = value
            continue
        option = key.lstrip("-")
        if option in RESERVED_OPTIONS:
            raise ManifestError("{}: '{}' is set by {}; use {}".format(where, key, PROGRAM, RESERVED_OPTIONS[option]))
        if options and option not in options:
            raise ManifestError("{}: '{}' is neither a manifest field nor an option of tsurfaces segment".format(
                where, key))
        parameters.append((option, value))

    case_id = str(fields.get("id", "")).strip()
    if not case_id:
        raise ManifestError("{}: the case has no id".format(where))
    if not re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9._-]*", case_id):
        raise ManifestError("{}: the id \"{}\" must be letters, digits, '.', '_' or '-' (it names files)".format(
            where, case_id))
    where = "{} (case {})".format(where, case_id)
    if "image" not in fields:
        raise ManifestError("{}: no image".format(where))
    image = resolve(base, fields["image"])
    if not os.path.exists(image):
        raise ManifestError("{}: the image {} does not exist".format(where, image))

    arguments = ["segment", image]
    inputs = [image]
    outputs = {
        "mesh": os.path.join(output_dir, case_id + ".vtk"),
        "label": os.path.join(output_dir, case_id + "-label.nii.gz"),
        "report": os.path.join(output_dir, case_id + ".json"),
    }
    for field in OUTPUT_FIELDS:
        if field in fields:
            value = fields[field]
            if isinstance(value, bool) or (isinstance(value, str) and value.strip().lower() in FALSE_WORDS):
                if field in ("mesh", "report") or value is True:
                    raise ManifestError("{}: {} must be a path".format(where, field))
                outputs.pop(field, None)  # "label": false writes no label image
            else:
                outputs[field] = resolve(base, value)
    arguments += ["-o", outputs["mesh"], "--report", outputs["report"]]
    for field in ("label", "overlay"):
        if field in outputs:
            arguments += ["--" + field, outputs[field]]

    seeded = False
    if "seeds" in fields:
        for point in parse_seeds(where, fields["seeds"], style):
            arguments += ["--seed", point]
        seeded = True
    if "seeds-file" in fields:
        for item in as_list(where, "seeds_file", fields["seeds-file"], style):
            path = resolve(base, item)
            if not os.path.isfile(path):
                raise ManifestError("{}: the seeds file {} does not exist".format(where, path))
            arguments += ["--seeds", path]
            inputs.append(path)
        seeded = True

    models = [name for name in ("mean", "threshold", "estimate") if name in fields]
    if "stddev" in fields and "mean" not in fields:
        raise ManifestError("{}: stddev without mean".format(where))
    if "estimate" in models and not as_bool(where, "estimate", fields["estimate"]):
        models.remove("estimate")
    if len(models) != 1:
        raise ManifestError("{}: needs exactly one intensity model (mean and stddev [and k], threshold, or "
                            "estimate), not {}".format(where, " and ".join(models) if models else "none"))
    if models == ["mean"]:
        if "stddev" not in fields:
            raise ManifestError("{}: mean without stddev".format(where))
        arguments += ["--mean", as_number(where, "mean", fields["mean"]),
                      "--stddev", as_number(where, "stddev", fields["stddev"])]
    elif models == ["threshold"]:
        arguments += ["--threshold", as_number(where, "threshold", fields["threshold"])]
    else:
        arguments.append("--estimate-statistics")
    if "k" in fields:
        if models == ["threshold"]:
            raise ManifestError("{}: k goes with mean and stddev or estimate, not with threshold".format(where))
        arguments += ["--k", as_number(where, "k", fields["k"])]

    threads = context["threads"]
    for option, value in parameters:
        if option == "threads":
            threads = as_number(where, "threads", value)
            continue
        if option in ("seed-mask", "seed-grid", "shrink"):
            seeded = seeded or not (option == "shrink" and not as_bool(where, option, value))
        # A switch (--shrink, --cells, ...): true or false (also yes or no in a CSV cell); numbers are values.
        if isinstance(value, bool) or (isinstance(value, str) and value.strip().lower() in SWITCH_WORDS):
            if as_bool(where, option, value):
                arguments.append("--" + option)
            continue
        for item in as_list(where, option, value, style):
            item = format_number(item) if isinstance(item, (int, float)) else str(item)
            if option in INPUT_PATH_OPTIONS:
                item = resolve(base, item)
                if not os.path.exists(item):
                    raise ManifestError("{}: the {} {} does not exist".format(where, option, item))
                inputs.append(item)
            elif option in OUTPUT_PATH_OPTIONS:
                item = resolve(base, item)
                outputs[option] = item
            arguments += ["--" + option, item]
    if not seeded:
        raise ManifestError("{}: no seed (seeds, seeds_file, seed_mask, seed_grid or shrink)".format(where))

    # What the result depends on: the arguments (not --threads: the tool's results do not depend on it), the
    # tool's version and the input files as they are now.
    identities = [file_identity(path) for path in inputs]
    fingerprint = hashlib.sha256(json.dumps(
        {"arguments": arguments, "inputs": identities, "tool_version": context["tool_version"]},
        sort_keys=True).encode("utf-8")).hexdigest()
    arguments += ["--threads", str(threads), "--quiet"]
    stem = os.path.splitext(outputs["report"])[0]
    return {
        "id": case_id,
        "where": where,
        "tool": context["tool"],
        "tool_version": context["tool_version"],
        "arguments": arguments,
        "inputs": identities,
        "outputs": outputs,
        "fingerprint": fingerprint,
        "sidecar": stem + ".batch.json",
        "stderr_file": stem + ".stderr.txt",
        "timeout": context["timeout"],
    }


def build_cases(manifest, context):
    cases = [build_case(where, values, style, context) for where, values, style in read_manifest(manifest)]
    seen_ids, seen_files = {}, {}
    for case in cases:
        if case["id"] in seen_ids:
            raise ManifestError("{}: the id is also that of {}".format(case["where"], seen_ids[case["id"]]))
        seen_ids[case["id"]] = case["where"]
        files = list(case["outputs"].values()) + [case["sidecar"], case["stderr_file"]]
        for path in files:
            real = os.path.realpath(path)
            if real in seen_files:
                raise ManifestError("{}: the output {} is also written by {}".format(
                    case["where"], path, seen_files[real]))
            seen_files[real] = case["where"]
    for case in cases:
        for identity in case["inputs"]:
            if os.path.realpath(identity["path"]) in seen_files:
                raise ManifestError("{}: the input {} is written by {}".format(
                    case["where"], identity["path"], seen_files[os.path.realpath(identity["path"])]))
    return cases


# ----------------------------------------------------------------------------------------------------------------
# The tool, resumption and the summary.
# ----------------------------------------------------------------------------------------------------------------


def find_tool(requested):
    if requested:
        candidates = [requested]
    else:
        here = os.path.dirname(os.path.realpath(sys.argv[0]))
        candidates = [os.path.join(here, "tsurfaces"),                                   # installed: bin/
                      os.path.join(here, os.pardir, "tsurfaces", "tsurfaces"),           # build/tools/batch/
                      os.path.join(here, os.pardir, os.pardir, "build", "tools", "tsurfaces", "tsurfaces")]  # source
        found = shutil.which("tsurfaces")
        if found:
            candidates.append(found)
    for candidate in candidates:
        path = shutil.which(candidate) if os.sep not in candidate else candidate
        if path and os.path.isfile(path) and os.access(path, os.X_OK):
            return os.path.realpath(path)
    if requested:
        raise UsageError("--tool {} is not an executable file".format(requested))
    raise UsageError("cannot find the tsurfaces tool (next to this program, in the build tree or on PATH); "
                     "give --tool")


def tool_facts(tool):
    """The tool's version line and the long options of `segment`, from its own --version and --help."""
    try:
        version = subprocess.run([tool, "--version"], capture_output=True, text=True, timeout=60)
        usage = subprocess.run([tool, "segment", "--help"], capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired) as error:
        raise UsageError("the tool {} does not run: {}".format(tool, error))
    if version.returncode != 0 or not version.stdout.startswith("tsurfaces"):
        raise UsageError("{} --version did not answer as tsurfaces does".format(tool))
    segment_part = usage.stdout.split("MESH by extension")[0]
    options = set(re.findall(r"(?<![\w-])--([a-z][a-z0-9-]*)", segment_part))
    return version.stdout.strip(), options


def finished_before(case):
    """True when the case's report parses and its fingerprint file matches the case as the manifest gives it."""
    try:
        with open(case["outputs"]["report"], encoding="utf-8") as stream:
            if not isinstance(json.load(stream), dict):
                return False
        with open(case["sidecar"], encoding="utf-8") as stream:
            record = json.load(stream)
    except (OSError, ValueError):
        return False
    if not isinstance(record, dict) or record.get("fingerprint") != case["fingerprint"]:
        return False
    return all(os.path.exists(path) for path in case["outputs"].values())


def recorded_seconds(case):
    try:
        with open(case["sidecar"], encoding="utf-8") as stream:
            return float(json.load(stream).get("seconds"))
    except (OSError, ValueError, TypeError, AttributeError):
        return None


def summary_row(case, status, exit_code, seconds, message):
    row = {column: "" for column in SUMMARY_COLUMNS}
    row.update(id=case["id"], status=status, message=message)
    row["exit_code"] = "" if exit_code is None else exit_code
    row["seconds"] = "" if seconds is None else "{:.3f}".format(seconds)
    for field in OUTPUT_FIELDS:
        row[field] = case["outputs"].get(field, "")
    if status == "failed":
        row["mesh"] = row["label"] = row["report"] = row["overlay"] = ""
        return row
    try:
        with open(case["outputs"]["report"], encoding="utf-8") as stream:
            report = json.load(stream)
    except (OSError, ValueError) as error:
        row["message"] = "the report cannot be read: {}".format(error)
        return row
    for key in ("dimension", "components", "holes", "genus", "euler_characteristic", "area", "volume",
                "converged", "deformation_steps"):
        value = report.get(key, "")
        row[key] = str(value).lower() if isinstance(value, bool) else value
    total = report.get("seconds", {})
    if isinstance(total, dict) and "total" in total:
        row["tool_seconds"] = total["total"]
    return row


def write_summary_csv(path, rows):
    temporary = path + ".tmp-" + uuid.uuid4().hex[:8]
    with open(temporary, "w", encoding="utf-8", newline="") as stream:
        writer = csv.DictWriter(stream, fieldnames=SUMMARY_COLUMNS, lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
    os.replace(temporary, path)


def markdown_table(rows, output_dir):
    def cell(row, column):
        value = row[column]
        if column == "mesh" and value:
            value = os.path.relpath(value, output_dir) if value.startswith(output_dir + os.sep) else value
        if isinstance(value, float):
            value = "{:.6g}".format(value)
        return str(value).replace("|", "\\|")

    lines = ["| " + " | ".join(TABLE_COLUMNS) + " |", "|" + "---|" * len(TABLE_COLUMNS)]
    lines += ["| " + " | ".join(cell(row, column) for column in TABLE_COLUMNS) + " |" for row in rows]
    return "\n".join(lines)


def topology_words(row):
    if row["dimension"] == 2:
        return "{} component(s), {} hole(s)".format(row["components"], row["holes"])
    if row["dimension"] == 3:
        return "{} component(s), genus {}".format(row["components"], row["genus"])
    return ""


# ----------------------------------------------------------------------------------------------------------------
# The run.
# ----------------------------------------------------------------------------------------------------------------


def parse_arguments(argv):
    parser = argparse.ArgumentParser(
        prog=PROGRAM, description="Runs the cases of a manifest with `tsurfaces segment` as Dask tasks; skips "
        "finished cases; writes a summary with each case's topology.")
    parser.add_argument("manifest", help="CSV (a header, one case a line) or JSON (a list of cases, or "
                        "{\"cases\": [...], \"defaults\": {...}})")
    parser.add_argument("--output-dir", help="where the default outputs go (CASE.vtk, CASE-label.nii.gz, "
                        "CASE.json) and the summary; default: MANIFEST's name without extension + '-output', "
                        "beside it")
    parser.add_argument("--summary", help="the summary CSV; default: OUTPUT_DIR/summary.csv")
    parser.add_argument("--scheduler", metavar="ADDRESS", help="a running Dask scheduler (tcp://host:8786); "
                        "default: a LocalCluster started and closed by this program")
    parser.add_argument("--workers", type=int, help="LocalCluster worker processes; default: the cores divided "
                        "by --threads-per-case, at most the cases to run")
    parser.add_argument("--threads-per-case", type=int, default=1, metavar="T",
                        help="the tool's --threads for each case (default 1; a case's own 'threads' wins)")
    parser.add_argument("--dashboard", metavar="ADDRESS", help="the LocalCluster's dashboard (e.g. :8787); "
                        "default: none")
    parser.add_argument("--tool", help="the tsurfaces executable; default: next to this program, the build "
                        "tree, or PATH")
    parser.add_argument("--timeout", type=float, help="seconds a case may run before it is stopped (failed)")
    parser.add_argument("--force", action="store_true", help="run every case, also the finished ones")
    parser.add_argument("--quiet", "-q", action="store_true", help="no progress lines")
    arguments = parser.parse_args(argv)
    if arguments.workers is not None and arguments.workers < 1:
        parser.error("--workers must be at least 1")
    if not 1 <= arguments.threads_per_case <= 1024:
        parser.error("--threads-per-case must be 1 to 1024")
    if arguments.timeout is not None and not arguments.timeout > 0:
        parser.error("--timeout must be positive")
    if arguments.scheduler and arguments.workers is not None:
        parser.error("--workers is for the LocalCluster; a cluster at --scheduler has its own workers")
    return arguments


def start_dask(arguments, cases_to_run):
    """A Client of the cluster at --scheduler, or of a new LocalCluster (returned to be closed)."""
    try:
        from distributed import Client, LocalCluster
    except ImportError as error:
        raise UsageError("Dask's distributed is not installed ({}); on Debian: apt-get install "
                         "python3-distributed".format(error))
    if arguments.scheduler:
        try:
            return Client(arguments.scheduler, timeout=15), None
        except (OSError, TimeoutError) as error:
            raise UsageError("cannot connect to the Dask scheduler at {}: {}".format(arguments.scheduler, error))
    workers = arguments.workers
    if workers is None:
        workers = max(1, (os.cpu_count() or 1) // arguments.threads_per_case)
        workers = min(workers, cases_to_run)
    # The worker processes start with SIGINT ignored (a disposition a new process inherits), so that Ctrl-C on a
    # terminal, which reaches the whole process group, interrupts this program alone; it then stops the running
    # cases and closes the cluster in order.
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=arguments.dashboard, silence_logs=logging.ERROR)
    finally:
        signal.signal(signal.SIGINT, previous)
    return Client(cluster), cluster


def main(argv):
    arguments = parse_arguments(argv)
    manifest = os.path.abspath(arguments.manifest)
    manifest_dir = os.path.dirname(manifest)
    if arguments.output_dir:
        output_dir = os.path.abspath(arguments.output_dir)
    else:
        output_dir = os.path.splitext(manifest)[0] + "-output"
    summary_path = os.path.abspath(arguments.summary) if arguments.summary else os.path.join(output_dir,
                                                                                               "summary.csv")
    tool = find_tool(arguments.tool)
    tool_version, options = tool_facts(tool)
    context = {"manifest_dir": manifest_dir, "output_dir": output_dir, "options": options, "tool": tool,
               "tool_version": tool_version, "threads": arguments.threads_per_case,
               "timeout": arguments.timeout}
    cases = build_cases(manifest, context)

    def progress(text):
        if not arguments.quiet:
            print("{}: {}".format(PROGRAM, text), file=sys.stderr, flush=True)

    os.makedirs(output_dir, exist_ok=True)
    rows, to_run = {}, []
    for case in cases:
        if not arguments.force and finished_before(case):
            rows[case["id"]] = summary_row(case, "skipped", 0, recorded_seconds(case), "")
        else:
            to_run.append(case)
    count, total = 0, len(cases)
    for case in cases:
        if case["id"] in rows:
            count += 1
            progress("[{}/{}] {} skipped (finished before: {})".format(count, total, case["id"],
                                                                        topology_words(rows[case["id"]])))
    started = time.monotonic()
    if to_run:
        client, cluster = start_dask(arguments, len(to_run))
        futures = []
        try:
            from distributed import as_completed
            where = arguments.scheduler or "a LocalCluster of {} worker(s), started in {:.1f} s".format(
                len(cluster.workers), time.monotonic() - started)
            progress("{} case(s) to run on {}".format(len(to_run), where))
            by_key = {}
            for case in to_run:
                key = "tsurfaces-segment-{}-{}".format(case["id"], uuid.uuid4().hex[:8])
                by_key[key] = case
            futures = [client.submit(run_case, case, key=key, pure=False, retries=0)
                       for key, case in by_key.items()]
            for future in as_completed(futures):
                case = by_key[future.key]
                try:
                    result = future.result()
                except Exception as error:  # the task did not run to its end: a worker died, say
                    result = {"exit_code": None, "seconds": None,
                              "message": "the Dask task failed: {}: {}".format(type(error).__name__, error)}
                status = "done" if result["exit_code"] == 0 else "failed"
                row = summary_row(case, status, result["exit_code"], result["seconds"], result["message"])
                rows[case["id"]] = row
                count += 1
                if status == "done":
                    progress("[{}/{}] {} done in {:.2f} s: {}".format(count, total, case["id"], result["seconds"],
                                                                     topology_words(row)))
                else:
                    progress("[{}/{}] {} FAILED (exit {}): {}".format(count, total, case["id"], row["exit_code"],
                                                                      row["message"]))
        except KeyboardInterrupt:
            client.cancel(futures)
            try:
                stopped = sorted(case for cases_stopped in client.run(stop_cases, wait=True).values()
                                 for case in cases_stopped)
            except Exception:  # a worker gone already: nothing of it to stop
                stopped = []
            progress("interrupted{}; the finished cases are kept, the others run again next time".format(
                " (stopped " + ", ".join(stopped) + ")" if stopped else ""))
            raise
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    ordered = [rows[case["id"]] for case in cases]
    write_summary_csv(summary_path, ordered)
    print(markdown_table(ordered, output_dir))
    failed = [row for row in ordered if row["status"] == "failed"]
    progress("{} done, {} skipped, {} failed in {:.1f} s; summary: {}".format(
        sum(row["status"] == "done" for row in ordered), sum(row["status"] == "skipped" for row in ordered),
        len(failed), time.monotonic() - started, summary_path))
    return 1 if failed else 0


def interrupted(signal_number, frame):
    raise KeyboardInterrupt


if __name__ == "__main__":
    # SIGTERM and SIGHUP end the batch as Ctrl-C does: the cluster is closed, the finished cases stay finished.
    signal.signal(signal.SIGTERM, interrupted)
    signal.signal(signal.SIGHUP, interrupted)
    try:
        sys.exit(main(sys.argv[1:]))
    except (ManifestError, UsageError) as error:
        print("{}: {}".format(PROGRAM, error), file=sys.stderr)
        sys.exit(2)
    except KeyboardInterrupt:
        sys.exit(130)
