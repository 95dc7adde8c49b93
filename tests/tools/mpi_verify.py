#!/usr/bin/env python3
"""Checks `mpirun -n P finemotion verify ...` against one process (docs/scaling.md).

    mpi_verify.py compare --finemotion BIN [--mpiexec MPIRUN] --ranks P -- VERIFY_ARGS...
    mpi_verify.py bad-input --finemotion BIN [--mpiexec MPIRUN] --ranks P --expect TEXT \\
        -- VERIFY_ARGS...

compare: runs `finemotion verify VERIFY_ARGS --json` as one plain process and under
`mpirun -n P` (with -o FILE as well), then checks that the two reports are the same once
their "timing" objects are removed (same keys in the same order, same values: Python reads
and prints a double exactly), and that the -o file holds what rank 0 printed.

bad-input: runs it under `mpirun -n P` and checks exit code 2 and exactly one line on
stderr, containing TEXT (mpirun's own notice of a non-zero exit is turned off with --quiet).

--lsan-suppressions FILE (the sanitizer build): LeakSanitizer options for the ranks alone,
with FILE's suppressions of Open MPI's own leaks and the slow unwinder they need to match
(tests/tools/openmpi.lsan.supp says why).

Exit status 0 when the check holds; 1 when it does not (saying where the reports differ);
2 for bad usage. ctest runs it (tests/cli/CMakeLists.txt), and so does .ci/run.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

# A tiny campaign takes seconds; a hung rank must fail the check, not stall CI.
TIMEOUT_S = 600
# Root in CI needs --allow-run-as-root; more ranks than cores need --oversubscribe.
MPIRUN_FLAGS = ["--allow-run-as-root", "--oversubscribe"]


def run(command, env=None):
    try:
        return subprocess.run(command, capture_output=True, text=True, timeout=TIMEOUT_S,
                              env=env)
    except subprocess.TimeoutExpired:
        sys.exit(f"mpi_verify: timed out after {TIMEOUT_S} s: {' '.join(command)}")


def mpi_env(args):
    """The environment of the ranks: this one, with LeakSanitizer's options when asked."""
    if not args.lsan_suppressions:
        return None
    env = dict(os.environ)
    options = [env["LSAN_OPTIONS"]] if env.get("LSAN_OPTIONS") else []
    # print_suppressions=0: the table of matched suppressions would add lines to stderr.
    options.append(f"suppressions={args.lsan_suppressions}:fast_unwind_on_malloc=0:"
                   "print_suppressions=0")
    env["LSAN_OPTIONS"] = ":".join(options)
    return env


def report(command, env=None):
    """The JSON report `command` prints, or exit 1 with its stderr."""
    result = run(command, env)
    if result.returncode != 0:
        sys.stderr.write(result.stderr)
        print(f"mpi_verify: exit code {result.returncode}: {' '.join(command)}", file=sys.stderr)
        sys.exit(1)
    return result.stdout


def without_timing(text, what):
    document = json.loads(text)
    if "timing" not in document:
        sys.exit(f"mpi_verify: {what} has no timing object")
    del document["timing"]
    return document


def first_difference(a, b, path="$"):
    """Where two JSON values first differ, as a JSON path, or None."""
    if type(a) is not type(b):
        return path
    if isinstance(a, dict):
        if list(a) != list(b):
            return path + " (keys)"
        for key in a:
            where = first_difference(a[key], b[key], f"{path}.{key}")
            if where:
                return where
        return None
    if isinstance(a, list):
        if len(a) != len(b):
            return path + " (length)"
        for i, (x, y) in enumerate(zip(a, b)):
            where = first_difference(x, y, f"{path}[{i}]")
            if where:
                return where
        return None
    return None if a == b else path


def compare(args):
    verify = [args.finemotion, "verify", *args.verify_args, "--json"]
    one = report(verify)
    with tempfile.TemporaryDirectory() as scratch:
        written = os.path.join(scratch, "report.json")
        many = report([args.mpiexec, *MPIRUN_FLAGS, "-n", str(args.ranks), *verify, "-o", written],
                      mpi_env(args))
        with open(written, encoding="utf-8") as f:
            if f.read() != many:
                print("mpi_verify: the -o file differs from what rank 0 printed", file=sys.stderr)
                return 1
    a = without_timing(one, "the one-process report")
    b = without_timing(many, f"the {args.ranks}-rank report")
    if json.dumps(a) != json.dumps(b):
        where = first_difference(a, b) or "(number formatting)"
        print(f"mpi_verify: {args.ranks} ranks and one process differ at {where}", file=sys.stderr)
        return 1
    trials = b["shard"]["end_trial"] - b["shard"]["first_trial"]
    plans = len(b["strategies"])
    print(f"mpi_verify: {args.ranks} ranks give the one-process report ({trials} trials, "
          f"{plans} {'strategy' if plans == 1 else 'strategies'}), timing aside")
    return 0


def bad_input(args):
    command = [args.mpiexec, *MPIRUN_FLAGS, "--quiet", "-n", str(args.ranks), args.finemotion,
               "verify", *args.verify_args]
    result = run(command, mpi_env(args))
    lines = result.stderr.splitlines()
    if result.returncode != 2 or len(lines) != 1 or args.expect not in lines[0]:
        sys.stderr.write(result.stderr)
        print(f"mpi_verify: wanted exit code 2 and one line with '{args.expect}', got exit code "
              f"{result.returncode} and {len(lines)} lines: {' '.join(command)}", file=sys.stderr)
        return 1
    if result.stdout:
        print("mpi_verify: a refused campaign printed a report", file=sys.stderr)
        return 1
    print(f"mpi_verify: {args.ranks} ranks refuse it with one line: {lines[0]}")
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mode", choices=["compare", "bad-input"])
    parser.add_argument("--finemotion", required=True, help="the finemotion binary")
    parser.add_argument("--mpiexec", default="mpirun", help="the MPI launcher")
    parser.add_argument("--ranks", type=int, required=True, help="mpirun -n")
    parser.add_argument("--expect", help="bad-input: text the error line must contain")
    parser.add_argument("--lsan-suppressions", help="LeakSanitizer suppressions for the ranks")
    parser.add_argument("verify_args", nargs="+", help="the arguments of finemotion verify")
    args = parser.parse_args()
    if args.mode == "bad-input" and not args.expect:
        parser.error("bad-input needs --expect")
    return compare(args) if args.mode == "compare" else bad_input(args)


if __name__ == "__main__":
    sys.exit(main())
