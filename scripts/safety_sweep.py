#!/usr/bin/python3
"""Off-nominal sweep of issue 11 (not a CTest: a few minutes of CPU).

Runs `ahqp run` on edited copies of the shipped scenarios (single large pushes of several sizes,
directions and durations; measurement noise; stacks; start states) and prints one table row per
variation: the exit status and the metrics.json figures the issue judges (commanded-limit
violations, max_measured_speed_ratio, max_saturated_run_ticks, disturbances_not_at_rest, the
joint wander while held, the safe state). A row fails when a commanded limit is exceeded, a
measured speed is above its limit more than 0.3 s after a disturbance (ratio > 1), a torque is
held saturated for more than 50 ticks, the arm is not at rest after a disturbance, a held joint
wanders more than 0.05 rad, the run crashed or did not complete.

usage: scripts/safety_sweep.py --ahqp build/ahqp [--out /tmp/ahqp_sweep] [--only REGEX] [--jobs 1]
"""
import argparse
import concurrent.futures
import json
import os
import re
import shutil
import subprocess
import sys

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCEN = os.path.join(ROOT, "scenarios")


def load(name):
    """A shipped scenario with its file paths made absolute (the copy is written elsewhere)."""
    path = os.path.join(SCEN, name)
    with open(path) as f:
        s = yaml.safe_load(f)
    here = os.path.dirname(path)
    for section, key in (("robot", "model"), ("robot", "limits"), ("plant", "scene")):
        value = (s.get(section) or {}).get(key)
        if isinstance(value, str):
            s[section][key] = os.path.normpath(os.path.join(here, value))
    return s


def quiet(s):
    s["outputs"] = {"plots": False, "snapshots": []}
    return s


def push(base, t, duration, direction, magnitude, run_for=None):
    s = load(base)
    s["disturbances"] = [{"t": t, "duration": duration, "direction": direction,
                          "magnitude": magnitude, "profile": "half_sine"}]
    if run_for:
        s["duration"] = run_for
    s["name"] = s["name"] + "-sweep"
    return quiet(s)


def variations():
    v = []
    dirs = {"-y": [0, -1, 0], "+x": [1, 0, 0], "-z": [0, 0, -1], "+z": [0, 0, 1],
            "-x+y": [-1, 1, 0], "xyz": [1, 1, 1]}
    # disturbance.yaml, one push at 1 s, 3 s to come to rest.
    for mag in (100, 150, 200, 250, 300):
        for d in ("-y", "+x", "-z"):
            v.append(("dist %dN %s 0.15s" % (mag, d), push("disturbance.yaml", 1.0, 0.15, dirs[d], mag, 4.0)))
    for dur in (0.05, 0.3):
        for d in ("+z", "-x+y", "xyz"):
            v.append(("dist 250N %s %.2fs" % (d, dur), push("disturbance.yaml", 1.0, dur, dirs[d], 250, 4.0)))
    v.append(("dist 300N -y 0.3s", push("disturbance.yaml", 1.0, 0.3, dirs["-y"], 300, 4.0)))
    # lift.yaml: a push while the person holds the tool (t = 6) and during the reach (t = 1).
    for mag, d, t in ((200, "-y", 6.0), (300, "+x", 6.0), (150, "-z", 1.0), (250, "-x+y", 1.0)):
        s = load("lift.yaml")
        s["disturbances"] = [{"t": t, "duration": 0.15, "direction": dirs[d], "magnitude": mag,
                              "profile": "half_sine"}]
        v.append(("lift %dN %s t=%g" % (mag, d, t), quiet(s)))
    # reach-interrupted: a push in the middle of the reach.
    for mag, d in ((200, "-y"), (300, "+z")):
        s = load("reach-interrupted.yaml")
        s.setdefault("disturbances", [])
        s["disturbances"] = list(s["disturbances"] or []) + [
            {"t": 0.5, "duration": 0.15, "direction": dirs[d], "magnitude": mag,
             "profile": "half_sine"}]
        v.append(("reach-int %dN %s t=0.5" % (mag, d), quiet(s)))
    # Measurement noise (q_stddev, dq_stddev = 10 q_stddev) in several scenarios.
    for sd in (1e-4, 3e-4, 1e-3):
        for base in ("hold-noise.yaml", "disturbance.yaml", "lift.yaml", "reach-interrupted.yaml"):
            s = load(base)
            s.setdefault("plant", {})["noise"] = {"q_stddev": sd, "dq_stddev": 10 * sd}
            if base == "disturbance.yaml":
                s["duration"] = 7.0
            v.append(("noise %g %s" % (sd, base[:-5]), quiet(s)))
    # Stacks: m and every joint_limits_scale step in lift and reach-box.
    for base in ("lift.yaml", "reach-box.yaml"):
        for m in (3, 6):
            for scale in (0.01, 0.1, 0.3, 0.5, 0.8, 1.0):
                if base == "reach-box.yaml" and scale not in (0.3, 1.0):
                    continue
                s = load(base)
                s.setdefault("controller", {})["m"] = m
                s["controller"]["joint_limits_scale"] = scale
                v.append(("stack %s m=%d scale=%g" % (base[:-5], m, scale), quiet(s)))
    # Start states: outside the box, slightly outside a joint range.
    s = load("lift.yaml")
    s["controller"]["box"] = {"min": [0.2, -0.5, 0.6], "max": [0.8, 0.5, 0.9]}
    v.append(("start outside box", quiet(s)))
    s = load("disturbance.yaml")
    s["robot"]["initial_q"] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 2.95]
    s["duration"] = 3.0
    v.append(("start q7 0.05 beyond", quiet(s)))
    s = load("disturbance.yaml")
    s["robot"]["initial_q"] = [2.93, -0.785, 0.0, -0.02, 0.0, 1.571, 0.785]
    s["duration"] = 3.0
    v.append(("start q1,q4 beyond", quiet(s)))
    return v


def wide_variations():
    """The second set: rectangular pushes (the largest impulses), other robots and scenarios,
    pushes with noise and with model errors."""
    v = []
    dirs = {"-y": [0, -1, 0], "+x": [1, 0, 0], "-z": [0, 0, -1], "+z": [0, 0, 1],
            "-x+y": [-1, 1, 0], "xyz": [1, 1, 1], "-x": [-1, 0, 0], "+y": [0, 1, 0]}
    for d in ("-y", "+x", "-z", "+z", "-x", "+y", "xyz"):
        s = push("disturbance.yaml", 1.0, 0.3, dirs[d], 300, 4.0)
        s["disturbances"][0]["profile"] = "rectangle"
        v.append(("dist rect 300N %s 0.3s" % d, s))
    for d in ("+x", "-y", "-z", "+z"):
        v.append(("iiwa dist 300N %s 0.3s" % d, push("iiwa14/disturbance.yaml", 1.0, 0.3, dirs[d], 300, 4.0)))
    for d, mag in (("-y", 250), ("+x", 300), ("-z", 200)):
        s = push("disturbance.yaml", 1.0, 0.15, dirs[d], mag, 4.0)
        s.setdefault("plant", {})["noise"] = {"q_stddev": 1e-3, "dq_stddev": 1e-2}
        v.append(("dist %dN %s + noise 1e-3" % (mag, d), s))
    for scale in (0.5, 1.5):
        for d in ("-y", "-z"):
            s = push("disturbance.yaml", 1.0, 0.15, dirs[d], 250, 4.0)
            s.setdefault("plant", {})["link_mass_scale"] = [scale] * 7
            v.append(("dist 250N %s masses x%g" % (d, scale), s))
    s = push("disturbance.yaml", 1.0, 0.15, dirs["-y"], 250, 4.0)
    s.setdefault("plant", {})["frictionloss"] = [1.0] * 7
    v.append(("dist 250N -y friction 1Nm", s))
    # Two pushes close together, and one during the pull.
    s = push("disturbance.yaml", 1.0, 0.15, dirs["-y"], 300, 4.0)
    s["disturbances"].append({"t": 1.2, "duration": 0.15, "direction": [0, 1, 0],
                              "magnitude": 300, "profile": "half_sine"})
    v.append(("dist 300N -y then +y", s))
    s = quiet(load("disturbance.yaml"))
    s["disturbances"].append({"t": 8.5, "duration": 0.15, "direction": [0, 0, -1],
                              "magnitude": 250, "profile": "half_sine"})
    v.append(("dist 250N -z during the pull", s))
    for sd in (1e-4, 1e-3):
        for base in ("reach-box.yaml", "box-filling.yaml", "iiwa14/disturbance.yaml", "iiwa14/lift.yaml"):
            s = load(base)
            s.setdefault("plant", {})["noise"] = {"q_stddev": sd, "dq_stddev": 10 * sd}
            v.append(("noise %g %s" % (sd, base[:-5]), quiet(s)))
    for base in ("iiwa14/lift.yaml", "iiwa14/reach-box.yaml"):
        for m in (3, 6):
            for scale in (0.1, 1.0):
                s = load(base)
                s.setdefault("controller", {})["m"] = m
                s["controller"]["joint_limits_scale"] = scale
                v.append(("stack %s m=%d scale=%g" % (base[:-5], m, scale), quiet(s)))
    for mag, d in ((250, "-y"), (300, "+x")):
        s = load("iiwa14/lift.yaml")
        s["disturbances"] = [{"t": 6.0, "duration": 0.15, "direction": dirs[d], "magnitude": mag,
                              "profile": "half_sine"}]
        v.append(("iiwa lift %dN %s t=6" % (mag, d), quiet(s)))
    return v


def run_one(ahqp, out, label, s):
    slug = re.sub(r"[^A-Za-z0-9]+", "_", label.replace("+", "p").replace("-", "m")).strip("_")
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "%s.yaml" % slug)
    with open(path, "w") as f:
        yaml.safe_dump(s, f)
    d = os.path.join(out, slug)
    shutil.rmtree(d, ignore_errors=True)
    try:
        r = subprocess.run([ahqp, "run", path, "--out", d], capture_output=True, text=True,
                           timeout=900)
        rc, err = r.returncode, r.stderr
    except subprocess.TimeoutExpired:
        rc, err = -999, "timeout"
    m = {}
    try:
        with open(os.path.join(d, "metrics.json")) as f:
            m = json.load(f)
    except (OSError, ValueError):
        pass
    return label, rc, err, m


def judge(label, rc, m):
    bad = []
    if rc < 0 or rc == 1 or rc == 2 or not m:
        bad.append("rc %d" % rc)
        return bad
    if not m.get("completed", False):
        bad.append("not completed")
    if m.get("limit_violations", 0) > 0:
        bad.append("violations %d (%.3g)" % (m["limit_violations"], m["max_limit_violation"]))
    if m.get("max_measured_speed_ratio", 0) > 1.0:
        bad.append("speed ratio %.3f" % m["max_measured_speed_ratio"])
    if m.get("max_saturated_run_ticks", 0) > 50:
        bad.append("saturated run %d" % m["max_saturated_run_ticks"])
    if m.get("disturbances_not_at_rest", 0) > 0:
        bad.append("not at rest %d" % m["disturbances_not_at_rest"])
    w = m.get("held_joint_wander_rad")
    if label.startswith("noise") and isinstance(w, (int, float)) and w > 0.05:
        bad.append("wander %.3f" % w)
    if m.get("safe_state_ticks", 0) > 0:
        bad.append("safe state %d" % m["safe_state_ticks"])
    return bad


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--ahqp", required=True)
    p.add_argument("--out", default="/tmp/ahqp_sweep")
    p.add_argument("--only", default="")
    p.add_argument("--jobs", type=int, default=1)
    p.add_argument("--wide", action="store_true", help="the second set of variations")
    a = p.parse_args()
    ahqp = os.path.abspath(a.ahqp)
    todo = [(l, s) for l, s in (wide_variations() if a.wide else variations())
            if re.search(a.only, l)]
    print("| variation | exit | violations | speed ratio | sat. run | not at rest | wander | verdict |")
    print("|---|---|---|---|---|---|---|---|")
    failed = 0
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        for label, rc, err, m in pool.map(lambda x: run_one(ahqp, a.out, *x), todo):
            bad = judge(label, rc, m)
            failed += bool(bad)
            w = m.get("held_joint_wander_rad")
            print("| %s | %d | %s | %s | %s | %s | %s | %s |" % (
                label, rc, m.get("limit_violations", "-"),
                "%.3f" % m["max_measured_speed_ratio"] if "max_measured_speed_ratio" in m else "-",
                m.get("max_saturated_run_ticks", "-"), m.get("disturbances_not_at_rest", "-"),
                "%.3f" % w if isinstance(w, (int, float)) else "-",
                "ok" if not bad else "FAIL: " + ", ".join(bad)), flush=True)
            if rc in (1, 2, 3) or rc < 0:
                print("    stderr: " + err.strip().replace("\n", " | ")[:400], flush=True)
    print("%d of %d variations fail" % (failed, len(todo)))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
