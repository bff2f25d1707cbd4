#!/usr/bin/env python3
"""Prints each mode's mean position RMSE over the non-anchor robots of a run's summary.json."""
import json
import sys

if len(sys.argv) != 2:
    sys.exit("usage: scripts/mean-rmse.py RUN_DIR/summary.json")
with open(sys.argv[1]) as f:
    summary = json.load(f)
for mode, entry in summary["modes"].items():
    rmses = [r["rmse_m"] for r in entry["robots"].values()
             if not r.get("anchor") and r.get("rmse_m") is not None]
    mean = sum(rmses) / len(rmses) if rmses else float("nan")
    print(f"{mode:14s} mean_rmse_m {mean:.4f} nees {entry.get('nees_mean')} comms {entry.get('comms', {})}")
