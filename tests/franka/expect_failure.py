#!/usr/bin/python3
"""Runs one command and checks that it fails the documented way: its exit status and a pattern
in its stderr (a clear error naming the option).

usage: expect_failure.py --rc N --expect REGEX [--expect REGEX ...] -- COMMAND ARGS...
"""
import argparse
import re
import subprocess
import sys


def main():
    if "--" not in sys.argv:
        sys.exit("usage: expect_failure.py --rc N --expect REGEX -- COMMAND ARGS...")
    split = sys.argv.index("--")
    p = argparse.ArgumentParser()
    p.add_argument("--rc", type=int, required=True)
    p.add_argument("--expect", action="append", default=[])
    a = p.parse_args(sys.argv[1:split])
    run = subprocess.run(sys.argv[split + 1:], capture_output=True, text=True, timeout=60)
    print("exit %d\nstdout: %s\nstderr: %s" % (run.returncode, run.stdout, run.stderr))
    failures = []
    if run.returncode != a.rc:
        failures.append("exit status %d, expected %d" % (run.returncode, a.rc))
    for pattern in a.expect:
        if not re.search(pattern, run.stderr):
            failures.append("stderr lacks /%s/" % pattern)
    if failures:
        sys.exit("FAIL: " + "; ".join(failures))
    print("PASS")


if __name__ == "__main__":
    main()
