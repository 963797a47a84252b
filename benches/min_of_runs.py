#!/usr/bin/env python3
"""Runs `cargo bench --bench certify` k times (default 3) and prints, per benchmark, the
smallest of the k criterion medians (ns), as JSON: the figure of the README's table on a
shared machine, where single runs vary by about 25 %.

Usage: python3 benches/min_of_runs.py [k] > medians.json
"""
import glob
import json
import os
import subprocess
import sys

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
k = int(sys.argv[1]) if len(sys.argv) > 1 else 3
best = {}
for _ in range(k):
    subprocess.run(["cargo", "bench", "--bench", "certify", "--", "--noplot"], cwd=root,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    for f in glob.glob(os.path.join(root, "target/criterion/*/*/*/new/estimates.json")):
        key = "/".join(f.split(os.sep)[-5:-2])
        with open(f) as fh:
            median = json.load(fh)["median"]["point_estimate"]
        best[key] = min(best.get(key, float("inf")), median)
json.dump(best, sys.stdout, indent=1, sort_keys=True)
print()
