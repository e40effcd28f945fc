"""The ok/FAIL lines of the scripted tests: check() prints one line per assertion and keeps the
failures; status() is the test's exit status (1 if any check failed)."""
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        failures.append(what)
    return cond


def status():
    return 1 if failures else 0
