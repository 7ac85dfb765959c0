"""The contract every run of `tsurfaces` on a damaged input keeps (issue 20), shared by the fuzzing scripts.

A run ends with exit code 0, 1 or 2: never a signal, never a timeout. What the libraries under the readers print is
the tool's to capture, so stderr holds only the tool's own lines: on 1 exactly one line, `tsurfaces: ...`; on 2
that line and then the usage text; on 0 only lines starting with `tsurfaces: ` (notes, the summary). A run that
fails leaves nothing in its output folder.
"""

import os
import shutil
import signal
import subprocess


def run_and_check(command, out_dir, timeout):
    """Runs `command` (which writes only into `out_dir`, emptied first); returns (outcome, detail): outcome is
    'exit0', 'exit1' or 'exit2' when the contract holds, else the violation ('signal', 'timeout', 'exit-code',
    'error-lines', 'left-output')."""
    shutil.rmtree(out_dir, ignore_errors=True)
    os.makedirs(out_dir)
    try:
        result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=timeout)
    except subprocess.TimeoutExpired:
        return "timeout", "no end after {} s".format(timeout)
    stderr = result.stderr.decode("utf-8", "replace")
    code = result.returncode
    if code < 0:
        return "signal", "killed by {}; stderr: {}".format(signal.Signals(-code).name, stderr.strip()[-300:])
    if code not in (0, 1, 2):
        return "exit-code", "exit {}; stderr: {}".format(code, stderr.strip()[-300:])
    lines = [line for line in stderr.splitlines() if line.strip()]
    if code == 0:
        foreign = [line for line in lines if not line.startswith("tsurfaces: ")]
        if foreign:
            return "foreign-lines", "exit 0 with lines not the tool's: {}".format(foreign[:3])
        return "exit0", ""
    usage = next((i for i, line in enumerate(lines) if line.startswith("usage: ")), len(lines))
    own = lines[:usage] if code == 2 else lines
    if len(own) != 1 or not own[0].startswith("tsurfaces: "):
        return "error-lines", "exit {} with {} lines before the usage; stderr: {}".format(code, len(own), stderr[-300:])
    ours = own
    left = os.listdir(out_dir)
    if left:
        return "left-output", "exit {} left {}".format(code, left)
    return "exit{}".format(code), ours[0]
