"""The contract every run of `tsurfaces` on a damaged input keeps (issue 20), shared by the fuzzing scripts.

A run ends with exit code 0, 1 or 2: never a signal, never a timeout. On 1 or 2 exactly one line of stderr starts
with `tsurfaces: ` (libraries' warnings may come before it; the usage text may follow it on 2), and on 1 it is the
last line. A run that fails leaves nothing in its output folder.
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
    if code == 0:
        return "exit0", ""
    lines = [line for line in stderr.splitlines() if line.strip()]
    ours = [line for line in lines if line.startswith("tsurfaces: ")]
    if len(ours) != 1 or (code == 1 and lines[-1] != ours[0]):
        return "error-lines", "exit {} with {} 'tsurfaces: ' lines; stderr: {}".format(code, len(ours), stderr[-300:])
    left = os.listdir(out_dir)
    if left:
        return "left-output", "exit {} left {}".format(code, left)
    return "exit{}".format(code), ours[0]
