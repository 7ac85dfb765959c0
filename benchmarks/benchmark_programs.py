"""What the benchmark scripts share: running one of the project's programs and turning its failure into one line."""

import subprocess


class ProgramError(Exception):
    """A program failed, timed out, or gave no usable answer; the message is one line."""


def run_checked(command, what, timeout=900):
    """The program's stdout; ProgramError with the last line it printed when it fails or times out."""
    try:
        done = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        raise ProgramError(f"{what}: timed out after {timeout} s")
    if done.returncode != 0:
        lines = (done.stderr or done.stdout).strip().splitlines()
        raise ProgramError(f"{what}: exit {done.returncode}: {lines[-1] if lines else ''}")
    return done.stdout
