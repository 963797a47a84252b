#!/usr/bin/env python3
"""Prints the README's benchmark table (markdown) from the JSON of `min_of_runs.py`.

Usage: python3 benches/min_of_runs.py 3 > medians.json && python3 benches/table.py medians.json
"""
import json
import sys

med = json.load(open(sys.argv[1]))
cols = [
    ("corners (float)", "corners_float"),
    ("setup", "setup"),
    ("fast path, no report", "fastpath_nodiag"),
    ("both, no diagnostic", "certify_both_nodiag_1e-6"),
    ("both", "certify_both_1e-6"),
    ("branch and bound 1e-6", "certify_bnb_1e-6"),
    ("branch and bound 1e-9", "certify_bnb_1e-9"),
]
ratios = [
    ("fast path / corners", "fastpath_nodiag"),
    ("no diagnostic / corners", "certify_both_nodiag_1e-6"),
    ("both / corners", "certify_both_1e-6"),
    ("bnb 1e-9 / corners", "certify_bnb_1e-9"),
]
# Cases in the benchmark's order (robot, then pose as first listed there).
cases = []
for key in med:
    group, robot, pose = key.split("/")
    if group == "corners_float" and (robot, pose) not in cases:
        cases.append((robot, pose))
order = {"3rpr": 0, "3prr": 1, "agile-eye": 2}
first = ["0.05,0.02,0deg", "-0.1,-0.1,10deg", "0.2,0.05,0deg", "0.1,0,0deg",
         "-0.05,0.15,10deg", "0,0,0deg", "60,25,45deg", "200,45,110deg", "0,0,60deg"]
cases.sort(key=lambda c: (order.get(c[0], 9), first.index(c[1]) if c[1] in first else 99))


def us(ns):
    v = ns / 1000.0
    return f"{v:.2f}" if v < 10 else f"{v:.1f}"


def ratio(x):
    return f"{x:.1f}×" if x < 10 else f"{x:.0f}×"


head = ["robot", "pose"] + [c[0] for c in cols] + [r[0] for r in ratios]
print("| " + " | ".join(head) + " |")
print("|---|---|" + "--:|" * (len(head) - 2))
for robot, pose in cases:
    p = pose.replace("deg", "°").split(",")
    p = "(" + ", ".join(p) + ")"
    row = [robot, p]
    base = med[f"corners_float/{robot}/{pose}"]
    row += [us(med[f"{g}/{robot}/{pose}"]) for _, g in cols]
    row += [ratio(med[f"{g}/{robot}/{pose}"] / base) for _, g in ratios]
    print("| " + " | ".join(row) + " |")
