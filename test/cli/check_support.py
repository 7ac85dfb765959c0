"""What the tool's Python checks (test/cli/check_*.py) share: recording a failed check and going on."""

FAILURES = []


def check(condition, message):
    """Records `message` as a failure unless `condition` holds; returns the condition."""
    if not condition:
        FAILURES.append(message)
        print("FAIL: " + message)
    return condition
