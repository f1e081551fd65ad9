#!/usr/bin/env python3
"""Summarizes scripts/seed_sweep results against issue 6's targets.

  scripts/seed_summary.py [--runs] RESULT_DIR [RESULT_DIR ...]

RESULT_DIR is WORK/TAG of a sweep: RUN.eval.json (from `stripeslam
evaluate --json`) and RUN/calibration.yaml for every run, the truth in
WORK/runs/RUN.truth.yaml. Several dirs are compared on the runs they all
have. --runs adds a line per run. Standard library only.
"""
import json
import math
import re
import statistics
import sys
from pathlib import Path

SCENES = ["hallway", "curve", "loop", "rooms"]


def first_list(text, key):
    """The first `key: [a, b, ...]` of a YAML text (the estimate comes
    before its `prior:` in calibration.yaml)."""
    m = re.search(r"^\s*%s:\s*\[([^\]]*)\]" % re.escape(key), text, re.M)
    return [float(v) for v in m.group(1).split(",")] if m else None


def first_number(text, key):
    m = re.search(r"^\s*%s:\s*([-+0-9.eE]+)\s*$" % re.escape(key), text, re.M)
    return float(m.group(1)) if m else None


def calibration_errors(estimate_file, truth_file):
    """Plane offset [mm], plane tilt [deg], body pitch [deg], body height
    [mm], estimate minus truth; None where a file or key is missing."""
    try:
        est = estimate_file.read_text()
        tru = truth_file.read_text()
    except OSError:
        return None
    pe, pt = first_list(est, "plane"), first_list(tru, "plane")
    keys = ["body_pitch", "body_height"]
    ge = [first_number(est, k) for k in keys]
    gt = [first_number(tru, k) for k in keys]
    if not pe or not pt or None in ge or None in gt:
        return None
    dot = sum(a * b for a, b in zip(pe[:3], pt[:3]))
    norms = math.sqrt(sum(a * a for a in pe[:3]) * sum(b * b for b in pt[:3]))
    tilt = math.degrees(math.acos(max(-1.0, min(1.0, dot / norms))))
    return {
        "offset_mm": (pe[3] - pt[3]) * 1000,
        "tilt_deg": tilt,
        "pitch_deg": math.degrees(ge[0] - gt[0]),
        "height_mm": (ge[1] - gt[1]) * 1000,
    }


def load(result_dir):
    runs = {}
    truth_dir = result_dir.parent / "runs"
    for eval_file in sorted(result_dir.glob("*.eval.json")):
        run = eval_file.name[: -len(".eval.json")]
        try:
            g = json.loads(eval_file.read_text())["groundtruth"]
        except (OSError, ValueError, KeyError) as e:
            print(f"seed_summary: {eval_file}: unreadable ({e})", file=sys.stderr)
            continue
        runs[run] = {
            "ate": g["ate_rmse_meters"],
            "precision": g["map"]["precision"],
            "calibration": calibration_errors(
                result_dir / run / "calibration.yaml",
                truth_dir / f"{run}.truth.yaml",
            ),
        }
    return runs


def summary(name, runs, names):
    ate = [runs[r]["ate"] for r in names]
    prec = [runs[r]["precision"] for r in names]
    scene = []
    for s in SCENES:
        x = [runs[r]["ate"] for r in names if r.endswith("-" + s)]
        scene.append("%.3f" % statistics.mean(x) if x else "-")
    line = "%-16s %3d  %.4f  %.4f  %3d  %.3f  %3d  %s" % (
        name, len(names), statistics.mean(ate), statistics.median(ate),
        sum(a <= 0.03 for a in ate), statistics.mean(prec),
        sum(p >= 0.95 for p in prec), "/".join(scene))
    cal = [runs[r]["calibration"] for r in names if runs[r]["calibration"]]
    if cal:
        off = [c["offset_mm"] for c in cal]
        height = [c["height_mm"] for c in cal]
        line += "  %3d  %3d  %3d  %.2f  %+.1f/%.1f" % (
            sum(abs(o) <= 1 for o in off),
            sum(c["tilt_deg"] <= 0.3 for c in cal),
            sum(abs(c["pitch_deg"]) <= 0.2 for c in cal),
            statistics.mean(abs(c["pitch_deg"]) for c in cal),
            statistics.mean(height), statistics.pstdev(height))
    print(line)


def main(argv):
    per_run = "--runs" in argv
    dirs = [Path(a) for a in argv if a != "--runs"]
    if not dirs:
        print(__doc__.strip(), file=sys.stderr)
        return 1
    results = {d: load(d) for d in dirs}
    names = sorted(set.intersection(*(set(r) for r in results.values())))
    if not names:
        print("seed_summary: no run common to " + ", ".join(map(str, dirs)),
              file=sys.stderr)
        return 1
    print("%-16s %3s  %-6s  %-6s  %3s  %-5s  %3s  %s  %s" % (
        "result", "n", "ATE", "median", "3cm", "prec", ".95",
        "hallway/curve/loop/rooms ATE",
        "off<=1mm tilt<=.3 pitch<=.2 |pitch| height mean/SD mm"))
    for d in dirs:
        summary(d.name, results[d], names)
    if per_run:
        for r in names:
            cells = []
            for d in dirs:
                x = results[d][r]
                c = x["calibration"]
                cells.append("%.4f %.3f" % (x["ate"], x["precision"]) + (
                    " %+.2fmm %+.1fmm" % (c["offset_mm"], c["height_mm"])
                    if c else ""))
            print("%-14s " % r + " | ".join(cells))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
