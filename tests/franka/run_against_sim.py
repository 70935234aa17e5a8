#!/usr/bin/python3
"""Runs a libfranka client (one of libfranka's example programs, or `ahqp run --robot`) against
`ahqp franka-sim` on 127.0.0.1 and checks what both report.

usage: run_against_sim.py --ahqp AHQP --scenario FILE --out DIR [--sim-arg ARG ...]
           [--client-rc N] [--expect REGEX ...] [--reject REGEX ...] [--sim-expect REGEX ...]
           [--metric KEY=OP:VALUE ...] [--q-end Q1,...,Q7] -- CLIENT ARGS...

The client's stdin gets one newline (the examples wait for Enter). The client's arguments may use
{host} for 127.0.0.1. Fails when the simulator does not listen within 60 s, when either process
does not end within --timeout s, when the client's exit status differs from --client-rc, when an
--expect pattern is missing from (or a --reject pattern present in) the client's output, when the
simulator does not exit 0 after the client disconnects, or when a metric of the simulator's
metrics.json fails its comparison (OP: lt, le, eq, ge, gt).
"""
import argparse
import csv
import json
import os
import re
import shutil
import subprocess
import sys
import threading

CHILDREN = []


def compare_tool(reference_log, robot_log, tolerance_mm):
    """The largest distance between the two logs' tool positions at the same t (mm)."""
    def rows(path):
        with open(path) as f:
            return {round(float(r["t"]), 6): (float(r["x_a_x"]), float(r["x_a_y"]),
                                               float(r["x_a_z"]), r["status"])
                    for r in csv.DictReader(f)}
    ref, rob = rows(reference_log), rows(robot_log)
    common = sorted(set(ref) & set(rob))
    if len(common) < 0.99 * len(ref):
        return ["the logs share %d of %d ticks" % (len(common), len(ref))]
    worst, at = 0.0, 0.0
    for t in common:
        d = 1e3 * sum((x - y) ** 2 for x, y in zip(ref[t][:3], rob[t][:3])) ** 0.5
        if d > worst:
            worst, at = d, t
    no_step = sum(1 for t in common if "no_step" in rob[t][3])
    print("tool position: largest difference %.4f mm at t = %.3f s over %d ticks (%d without a "
          "step through libfranka)" % (worst, at, len(common), no_step))
    if not worst <= tolerance_mm:
        return ["the tool positions differ by %.4f mm > %g mm at t = %.3f s" %
                (worst, tolerance_mm, at)]
    return []


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--ahqp", required=True)
    p.add_argument("--scenario", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--sim-arg", action="append", default=[])
    p.add_argument("--client-rc", type=int, default=0)
    p.add_argument("--expect", action="append", default=[])
    p.add_argument("--reject", action="append", default=[])
    p.add_argument("--sim-expect", action="append", default=[])
    p.add_argument("--metric", action="append", default=[])
    p.add_argument("--timeout", type=float, default=120.0)
    p.add_argument("--preload", default="")
    p.add_argument("--q-end", default="", help="7 comma-separated joint positions (rad) the "
                   "simulated arm must end at, within --q-tol")
    p.add_argument("--q-tol", type=float, default=0.01)
    p.add_argument("--inprocess", action="store_true",
                   help="first run `ahqp run SCENARIO --out OUT/inproc` (the simulator in-process) "
                   "and compare its metrics.json with the client's OUT/robot/metrics.json")
    p.add_argument("--tolerance", action="append", default=[],
                   help="KEY=ABS: |in-process - robot| of metric KEY at most ABS")
    p.add_argument("--tool-tolerance", type=float, default=-1.0,
                   help="the tool position (log.csv x_a) of the two runs at every common tick "
                   "within this many mm")
    p.add_argument("--switch-tolerance", type=float, default=-1.0,
                   help="the same switches (count and direction), each within this many s")
    if "--" not in sys.argv:
        sys.exit("usage: run_against_sim.py ... -- CLIENT ARGS...")
    split = sys.argv.index("--")
    a = p.parse_args(sys.argv[1:split])
    client = [c.replace("{host}", "127.0.0.1").replace("{out}", a.out)
              for c in sys.argv[split + 1:]]
    # The test's own output folder, fresh each run (`ahqp run` refuses a folder holding files an
    # earlier run did not list in its manifest, e.g. from an older build).
    if os.path.isdir(a.out):
        shutil.rmtree(a.out)
    os.makedirs(a.out, exist_ok=True)
    if a.inprocess:
        inproc = subprocess.run([a.ahqp, "run", a.scenario, "--out", os.path.join(a.out, "inproc")],
                                capture_output=True, text=True, timeout=a.timeout)
        print("--- in-process (exit %d) ---\n%s%s" % (inproc.returncode, inproc.stdout,
                                                     inproc.stderr))
        if inproc.returncode != 0:
            sys.exit("FAIL: the in-process run failed")
    sim_dir = os.path.join(a.out, "sim")
    sim = subprocess.Popen([a.ahqp, "franka-sim", "--scenario", a.scenario, "--address",
                            "127.0.0.1", "--out", sim_dir] + a.sim_arg,
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    CHILDREN.append(sim)
    ready = threading.Event()
    sim_lines = []

    def read_sim():
        for line in sim.stdout:
            sim_lines.append(line)
            if line.startswith("franka-sim: listening on 127.0.0.1"):
                ready.set()
    reader = threading.Thread(target=read_sim, daemon=True)
    reader.start()
    if not ready.wait(60.0):
        sim.kill()
        print("".join(sim_lines))
        sys.exit("FAIL: franka-sim did not print 'franka-sim: listening on 127.0.0.1'")
    env = dict(os.environ)
    if a.preload:
        env["LD_PRELOAD"] = a.preload
    try:
        run = subprocess.run(client, input="\n", capture_output=True, text=True,
                             timeout=a.timeout, env=env)
    except subprocess.TimeoutExpired:
        sim.kill()
        sys.exit("FAIL: the client did not finish within %g s" % a.timeout)
    out = run.stdout + run.stderr
    print("--- client (exit %d) ---" % run.returncode)
    print(out[-6000:])
    try:
        sim_rc = sim.wait(timeout=30.0)
    except subprocess.TimeoutExpired:
        sim.kill()
        sys.exit("FAIL: franka-sim did not exit after the client disconnected")
    reader.join(5.0)
    print("--- franka-sim (exit %d) ---" % sim_rc)
    print("".join(sim_lines)[-4000:])
    failures = []
    if run.returncode != a.client_rc:
        failures.append("client exit status %d, expected %d" % (run.returncode, a.client_rc))
    for pattern in a.expect:
        if not re.search(pattern, out):
            failures.append("client output lacks /%s/" % pattern)
    for pattern in a.reject:
        if re.search(pattern, out):
            failures.append("client output has /%s/" % pattern)
    sim_out = "".join(sim_lines)
    for pattern in a.sim_expect:
        if not re.search(pattern, sim_out):
            failures.append("franka-sim output lacks /%s/" % pattern)
    if sim_rc != 0:
        failures.append("franka-sim exit status %d" % sim_rc)
    metrics_file = os.path.join(sim_dir, "metrics.json")
    if a.q_end:
        with open(metrics_file) as f:
            q_end = json.load(f)["q_end"]
        goal = [float(v) for v in a.q_end.split(",")]
        error = max(abs(x - y) for x, y in zip(q_end, goal))
        print("q_end %s, goal %s, max error %.5f rad" % (q_end, goal, error))
        if error > a.q_tol:
            failures.append("the arm ended %.4f rad from %s" % (error, a.q_end))
    if a.metric:
        with open(metrics_file) as f:
            metrics = json.load(f)
        ops = {"lt": lambda x, y: x < y, "le": lambda x, y: x <= y, "eq": lambda x, y: x == y,
               "ge": lambda x, y: x >= y, "gt": lambda x, y: x > y}
        for m in a.metric:
            key, rest = m.split("=", 1)
            op, value = rest.split(":", 1)
            got = metrics
            for part in key.split("."):
                got = got[int(part)] if isinstance(got, list) else got[part]
            if isinstance(got, list):
                got = len(got)
            if not ops[op](float(got), float(value)):
                failures.append("metrics.json %s = %s, expected %s %s" % (key, got, op, value))
    if a.inprocess:
        with open(os.path.join(a.out, "inproc", "metrics.json")) as f:
            reference = json.load(f)
        with open(os.path.join(a.out, "robot", "metrics.json")) as f:
            robot = json.load(f)
        for t in a.tolerance:
            key, tol = t.split("=")
            difference = abs(float(reference[key]) - float(robot[key]))
            print("%s: in-process %s, through libfranka %s (|difference| %.6g, at most %s)" %
                  (key, reference[key], robot[key], difference, tol))
            if not difference <= float(tol):
                failures.append("%s differs by %.6g > %s" % (key, difference, tol))
        if a.tool_tolerance >= 0:
            failures += compare_tool(os.path.join(a.out, "inproc", "log.csv"),
                                     os.path.join(a.out, "robot", "log.csv"), a.tool_tolerance)
        if a.switch_tolerance >= 0:
            s_ref, s_rob = reference["switches"], robot["switches"]
            print("switches in-process %s\nswitches through libfranka %s" % (s_ref, s_rob))
            if len(s_ref) != len(s_rob) or len(s_ref) == 0:
                failures.append("%d switch(es) through libfranka, %d in-process" %
                                (len(s_rob), len(s_ref)))
            else:
                for x, y in zip(s_ref, s_rob):
                    if x["to"] != y["to"] or abs(x["t"] - y["t"]) > a.switch_tolerance:
                        failures.append("switch to %s at %.3f s vs %s at %.3f s" %
                                        (x["to"], x["t"], y["to"], y["t"]))
    if failures:
        sys.exit("FAIL: " + "; ".join(failures))
    print("PASS")


if __name__ == "__main__":
    try:
        main()
    finally:
        # Never leave a simulator holding the FCI port behind.
        for child in CHILDREN:
            if child.poll() is None:
                child.kill()
