#!/usr/bin/env python3
"""Turns run folders' summary.json files into the markdown tables of docs/results.md and the
README, and writes them between their marker comments. Driven by bench/results.sh, which runs
the experiments; this file only reads what the runs wrote, so every number it prints is one a
run produced.

usage: results_tables.py TABLE HEADER RUN_DIR... [--doc FILE] [--readme FILE]
  TABLE   paper | swarm | seeds | anchorless | comms | mrclam | sweep | correction
  HEADER  the one provenance line put above the table (date, commit, machine, wall time)
  RUN_DIR the run folders the table reads, in the order results.sh made them (for
          `correction`: a Google Benchmark JSON file; for `sweep`: the sweep folder)
A table's place in a file is `<!-- results:NAME begin -->` ... `<!-- results:NAME end -->`;
the README's excerpt of TABLE is NAME = TABLE-readme. A missing marker pair is an error.
"""
import json
import math
import os
import re
import sys


def fail(message):
    sys.exit(f"results_tables: {message}")


def load_summary(run_dir):
    path = os.path.join(run_dir, "summary.json")
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as error:
        fail(f"{path}: {error}")


def num(value, digits):
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "-"
    return f"{value:.{digits}f}"


def sig(value, figures=3):
    """`figures` significant figures, no exponent (RMSEs span metres to millimetres)."""
    if value is None or not math.isfinite(value):
        return "-"
    if value == 0:
        return "0"
    digits = max(0, figures - 1 - int(math.floor(math.log10(abs(value)))))
    return f"{value:.{digits}f}"


def non_anchor(entry):
    return [r for r in entry["robots"].values() if not r.get("anchor")]


def mean_of(robots, key):
    values = [r[key] for r in robots if r.get(key) is not None]
    return sum(values) / len(values) if values else None


def band(entry):
    b = entry.get("nees_band")
    return f"[{b[0]:.2f}, {b[1]:.2f}]" if b else "-"


def row(cells):
    return "| " + " | ".join(cells) + " |"


def table(header, rows):
    lines = [row(header), row(["---"] * len(header))]
    lines += [row(r) for r in rows]
    return "\n".join(lines)


def mode_wall(summary):
    parts = [f"{m} {num(e.get('wall_s'), 1)} s" for m, e in summary["modes"].items()]
    return "wall per mode: " + ", ".join(parts)


def command_of(summary, extra=""):
    return (f"`swarm run --scenario {summary['scenario']} --seed {summary['seed']} "
            f"--duration {summary['duration_s']:g}{extra} --no-record`")


# ---------------------------------------------------------------------------------------------
# paper: the paper's three modes, per robot.

# What the paper reports for its 600 s trial (one robot), quoted for the side-by-side table.
PAPER_FIGURES = {
    "odometry": "peaks above 8.5 m",
    "imu": "drifts to about 0.85 m at 600 s",
    "greedy": "bounded below 0.05 m; 99.4 % peak reduction",
}


def paper_tables(runs):
    summary = load_summary(runs[0])
    rows = []
    for mode, entry in summary["modes"].items():
        robots = entry["robots"]
        ids = list(robots)

        def each(key, digits):
            return " / ".join(num(robots[i].get(key), digits) for i in ids)

        rows.append([mode, " / ".join(ids), each("peak_m", 3), each("rmse_m", 3),
                     each("final_m", 3), each("heading_rmse_rad", 4),
                     num(entry.get("eta_percent"), 1)])
    full = table(["mode", "robot", "peak [m]", "RMSE [m]", "final [m]", "heading RMSE [rad]",
                  "eta [%]"], rows)
    beside = []
    for mode, entry in summary["modes"].items():
        robots = list(entry["robots"].values())
        worst_final = max((r["final_m"] for r in robots if r.get("final_m") is not None),
                          default=None)
        worst_rmse = max((r["rmse_m"] for r in robots if r.get("rmse_m") is not None),
                         default=None)
        ours = (f"peak {num(entry.get('peak_m'), 3)} m, RMSE {num(worst_rmse, 3)} m, "
                f"final {num(worst_final, 3)} m")
        if entry.get("eta_percent") is not None:
            ours += f"; eta {num(entry['eta_percent'], 1)} %"
        beside.append([mode, PAPER_FIGURES.get(mode, "-"), ours])
    beside_table = table(["mode", "the paper (600 s, one robot)", "ours (worst of the robots)"],
                         beside)
    doc = (f"{command_of(summary)}; {mode_wall(summary)}.\n\n{full}\n\n"
           f"Beside the paper's figures:\n\n{beside_table}")
    small = []
    for mode, entry in summary["modes"].items():
        robots = list(entry["robots"].values())
        small.append([mode, num(entry.get("peak_m"), 3), sig(mean_of(robots, "rmse_m")),
                      num(entry.get("eta_percent"), 1)])
    readme = (f"{command_of(summary)}:\n\n" +
              table(["mode", "worst peak [m]", "mean RMSE [m]", "eta [%]"], small))
    return doc, readme


# ---------------------------------------------------------------------------------------------
# swarm and anchorless: means over the non-anchor robots.

def swarm_rows(summary, relative_first=False):
    rows = []
    for mode, entry in summary["modes"].items():
        robots = non_anchor(entry)
        peak = max((r["peak_m"] for r in robots if r.get("peak_m") is not None), default=None)
        rows.append({
            "mode": mode,
            "rmse": mean_of(robots, "rmse_m"),
            "relative": mean_of(robots, "relative_rmse_m"),
            "peak": peak,
            "heading": mean_of(robots, "heading_rmse_rad"),
            "nees": entry.get("nees_mean"),
            "band": band(entry),
            "position_nees": entry.get("position_nees_mean"),
            "heading_nees": entry.get("heading_nees_mean"),
            "robots": len(robots),
        })
    return rows


def swarm_tables(runs):
    summary = load_summary(runs[0])
    rows = swarm_rows(summary)
    full = table(["mode", "position RMSE [m]", "relative RMSE [m]", "worst peak [m]",
                  "heading RMSE [rad]", "mean NEES", "95 % band", "position NEES (2 dof)",
                  "heading NEES (1 dof)"],
                 [[r["mode"], sig(r["rmse"]), sig(r["relative"]), num(r["peak"], 3),
                   num(r["heading"], 4), num(r["nees"], 2), r["band"],
                   num(r["position_nees"], 2), num(r["heading_nees"], 2)] for r in rows])
    n = rows[0]["robots"] if rows else 0
    doc = (f"{command_of(summary)}; means over the {n} non-anchor robots; "
           f"{mode_wall(summary)}.\n\n{full}")
    readme = (f"{command_of(summary)}, mean over the {n} non-anchor robots:\n\n" +
              table(["mode", "position RMSE [m]", "mean NEES", "95 % band for it"],
                    [[r["mode"], sig(r["rmse"]), num(r["nees"], 2), r["band"]] for r in rows]))
    return doc, readme


def anchorless_tables(runs):
    summary = load_summary(runs[0])
    rows = swarm_rows(summary)
    full = table(["mode", "absolute RMSE [m]", "relative RMSE [m]", "mean NEES (absolute)",
                  "95 % band"],
                 [[r["mode"], sig(r["rmse"]), sig(r["relative"]), num(r["nees"], 2), r["band"]]
                  for r in rows])
    doc = f"{command_of(summary)}; means over all {rows[0]['robots']} robots; " \
          f"{mode_wall(summary)}.\n\n{full}"
    readme = (f"{command_of(summary)}, mean over the robots:\n\n" +
              table(["mode", "absolute RMSE [m]", "relative RMSE [m]"],
                    [[r["mode"], sig(r["rmse"]), sig(r["relative"])] for r in rows
                     if r["mode"] != "odometry"]))
    return doc, readme


def seeds_tables(runs):
    wanted = ["imu", "greedy-naive", "greedy-ci", "centralized"]
    rows = []
    sums = {m: [] for m in wanted}
    command = None
    for run in runs:
        summary = load_summary(run)
        command = command or summary
        by_mode = {r["mode"]: r for r in swarm_rows(summary)}
        # The swarm table's own run (results.sh passes it first) is marked as such.
        from_swarm_table = os.path.basename(os.path.normpath(run)) == "swarm"
        cells = [f"{summary['seed']} (the swarm table's run)" if from_swarm_table
                 else str(summary["seed"])]
        for mode in wanted:
            r = by_mode.get(mode)
            if r is None:
                cells.append("-")
                continue
            sums[mode].append((r["rmse"], r["nees"]))
            verdict = ""
            b = summary["modes"][mode].get("nees_band")
            if b and r["nees"] is not None:
                verdict = " (below)" if r["nees"] < b[0] else " (above)" if r["nees"] > b[1] else ""
            cells.append(f"{sig(r['rmse'])} / {num(r['nees'], 2)}{verdict}")
        ci, imu, central = (by_mode.get(m) for m in ("greedy-ci", "imu", "centralized"))
        cells.append(num(ci["rmse"] / imu["rmse"], 2) if ci and imu else "-")
        cells.append(num(ci["rmse"] / central["rmse"], 2) if ci and central else "-")
        rows.append(cells)
    mean_cells = ["mean"]
    for mode in wanted:
        pairs = sums[mode]
        mean_cells.append(
            f"{sig(sum(p[0] for p in pairs) / len(pairs))} / "
            f"{num(sum(p[1] for p in pairs) / len(pairs), 2)}" if pairs else "-")
    rows.append(mean_cells + ["", ""])
    full = table(["seed"] + wanted + ["ci / imu", "ci / centralized"], rows)
    doc = (f"`swarm run --scenario {command['scenario']} --seed N --duration "
           f"{command['duration_s']:g} --no-record` for each seed; mean non-anchor RMSE [m] / "
           f"mean NEES, \"below\" / \"above\" its own 95 % band.\n\n{full}")
    return doc, None


# ---------------------------------------------------------------------------------------------
# comms: the cases of tests/integration/comms_trial_test, one run each.

def comms_label(run_dir):
    label_file = os.path.join(run_dir, "label.txt")
    try:
        with open(label_file) as f:
            return f.read().strip()
    except OSError:
        return os.path.basename(run_dir)


def comms_tables(runs):
    rows, small = [], []
    first = None
    for run in runs:
        summary = load_summary(run)
        first = first or summary
        label = comms_label(run)
        for mode, entry in summary["modes"].items():
            r = {x["mode"]: x for x in swarm_rows(summary)}[mode]
            c = entry.get("comms", {})
            rows.append([label, mode, sig(r["rmse"]), num(r["nees"], 2),
                         str(c.get("sent", 0)), str(c.get("dropped", 0)),
                         str(c.get("late_fused", 0)), str(c.get("too_old", 0)),
                         str(c.get("replays", 0))])
            small.append([label, mode, sig(r["rmse"]), num(r["nees"], 2)])
    full = table(["case", "mode", "mean RMSE [m]", "mean NEES", "sent", "dropped", "late fused",
                  "too old", "replays"], rows)
    what = (f"`swarm run --scenario {first['scenario']} --seed {first['seed']} --duration "
            f"{first['duration_s']:g} --no-record --mode M` plus each case's flags")
    doc = f"{what}; means over the non-anchor robots.\n\n{full}"
    readme = f"{what}:\n\n" + table(["case", "mode", "mean RMSE [m]", "mean NEES"], small)
    return doc, readme


# ---------------------------------------------------------------------------------------------
# mrclam: the replay of a MR.CLAM dataset, every mode, beside CoLo's published figures.

# CoLo's published average position RMSE over the five robots of MR.CLAM (its own setting: the
# true heading given to every filter), quoted as they print them, not measured here.
COLO_FIGURES = [
    ("LS-Cen", "0.258"),
    ("LS-BDA", "0.270"),
    ("LS-CI", "0.282"),
    ("GS-CI", "0.306"),
    ("GS-SCI", "0.447"),
]


def dataset_of(run_dir):
    """The dataset folder's name, from the resolved scenario the run folder keeps."""
    path = os.path.join(run_dir, "scenario.pbtxt")
    try:
        with open(path) as f:
            found = re.search(r'dataset_path:\s*"([^"]*)"', f.read())
    except OSError as error:
        fail(f"{path}: {error}")
    return os.path.basename(os.path.normpath(found.group(1))) if found else "DIR"


def mrclam_tables(runs):
    summary = load_summary(runs[0])
    rows = []
    for mode, entry in summary["modes"].items():
        robots = list(entry["robots"].values())
        unscored = sum(r.get("unscored_samples", 0) for r in robots)
        scored = sum(r.get("samples", 0) for r in robots)
        rows.append([mode, sig(mean_of(robots, "rmse_m")), num(mean_of(robots, "heading_rmse_rad"), 4),
                     num(entry.get("nees_mean"), 2), band(entry), f"{scored} / {unscored}"])
    n = len(next(iter(summary["modes"].values()))["robots"]) if summary["modes"] else 0
    what = (f"`swarm run --scenario {summary['scenario']} --dataset {dataset_of(runs[0])} "
            f"--no-record`")
    ours = table(["mode", "position RMSE [m]", "heading RMSE [rad]", "mean NEES",
                  "95 % band", "samples scored / unscored"], rows)
    colo = table(["CoLo algorithm", "position RMSE [m], as published"],
                 [[name, value] for name, value in COLO_FIGURES])
    doc = (f"{what} ({summary['duration_s']:g} s of data); means over the {n} robots; "
           f"{mode_wall(summary)}.\n\n{ours}\n\nCoLo's published figures on MR.CLAM, "
           f"quoted, not run here (their setting: every filter is given the true heading; "
           f"ours estimate it, with noise fitted on the dataset's first half):\n\n{colo}")
    small = table(["mode", "position RMSE [m]", "mean NEES", "95 % band for it"],
                  [[r[0], r[1], r[3], r[4]] for r in rows])
    colo_line = ", ".join(f"{name} {value}" for name, value in COLO_FIGURES)
    readme = (f"{what}, mean over the {n} robots:\n\n{small}\n\n"
              f"CoLo's published figures (true heading given): {colo_line} m.")
    return doc, readme


# ---------------------------------------------------------------------------------------------
# sweep: the launcher's own sweep.md, as it wrote it.

def sweep_tables(runs):
    path = os.path.join(runs[0], "sweep.md")
    try:
        with open(path) as f:
            text = f.read().strip()
    except OSError as error:
        fail(f"{path}: {error}")
    return ("`swarm sweep --jobs 2` (the swarm scenario, 6 robots, 600 s per cell, seed 1), its "
            "sweep.md as written:\n\n" + text), None


# ---------------------------------------------------------------------------------------------
# correction: fused_correction_bench's Google Benchmark JSON.

def correction_tables(runs):
    path = runs[0]
    try:
        with open(path) as f:
            data = json.load(f)
    except (OSError, ValueError) as error:
        fail(f"{path}: {error}")
    cells = {}
    columns = []
    for bench in data.get("benchmarks", []):
        if bench.get("run_type") == "aggregate":
            continue
        name, _, peers = bench["name"].rpartition("/")
        if name not in columns:
            columns.append(name)
        unit = bench.get("time_unit", "ns")
        scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3}.get(unit, 1.0)
        cells[(peers, name)] = bench["cpu_time"] * scale
    peers_list = sorted({p for p, _ in cells}, key=lambda p: int(p) if p.isdigit() else 0)
    rows = [[p] + [f"{sig(cells[(p, c)])} us" if (p, c) in cells else "-" for c in columns]
            for p in peers_list]
    full = table(["peers k"] + [f"`{c}`" for c in columns], rows)
    return ("`fused_correction_bench --benchmark_min_time=0.2`, CPU time per step, IMU heading "
            "included.\n\n" + full), None


TABLES = {
    "paper": paper_tables,
    "swarm": swarm_tables,
    "seeds": seeds_tables,
    "anchorless": anchorless_tables,
    "comms": comms_tables,
    "mrclam": mrclam_tables,
    "sweep": sweep_tables,
    "correction": correction_tables,
}


def splice(path, name, body):
    begin = f"<!-- results:{name} begin -->"
    end = f"<!-- results:{name} end -->"
    with open(path) as f:
        text = f.read()
    pattern = re.compile(re.escape(begin) + r".*?" + re.escape(end), re.S)
    if not pattern.search(text):
        fail(f"{path}: no marker pair '{begin}' ... '{end}'")
    text = pattern.sub(lambda _: f"{begin}\n{body}\n{end}", text, count=1)
    with open(path, "w") as f:
        f.write(text)


def main(argv):
    doc_path, readme_path, positional = None, None, []
    i = 0
    while i < len(argv):
        if argv[i] in ("--doc", "--readme"):
            if i + 1 >= len(argv):
                fail(f"{argv[i]} needs a file")
            if argv[i] == "--doc":
                doc_path = argv[i + 1]
            else:
                readme_path = argv[i + 1]
            i += 2
            continue
        positional.append(argv[i])
        i += 1
    if len(positional) < 3 or positional[0] not in TABLES:
        fail("usage: results_tables.py TABLE HEADER RUN_DIR... [--doc FILE] [--readme FILE]; "
             f"TABLE one of {', '.join(TABLES)}")
    name, header, runs = positional[0], positional[1], positional[2:]
    doc, readme = TABLES[name](runs)
    stamp = f"_{header}_"
    if doc_path:
        splice(doc_path, name, f"{stamp}\n\n{doc}")
    else:
        print(f"{stamp}\n\n{doc}\n")
    if readme is not None:
        if readme_path:
            splice(readme_path, f"{name}-readme", f"{stamp}\n\n{readme}")
        elif not doc_path:
            print(f"{stamp}\n\n{readme}\n")


if __name__ == "__main__":
    main(sys.argv[1:])
