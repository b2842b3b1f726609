#!/usr/bin/env python3
"""The report of one or more rtr runs: figures and an HTML page built from run directories.

    report.py RUN_DIR [RUN_DIR ...] [-o OUT_DIR]

Reads each run directory (the layout `rtr run` writes: metrics.json, world_map.png/.json,
teach/truth.csv, repeat_<k>/{truth,gps,estimate}.csv) and writes into OUT_DIR (default: the run
directory, when there is only one):
  figures/lateral_error_map_<scenario>.png  the world map, the teach path and each repeat coloured by
                                            its ground-truth |lateral error|, pilot segments marked
  figures/lateral_error_box.png             |lateral error| per route: ground truth, GPS-measured and
                                            T&R-estimated side by side
  figures/error_budget_<scenario>.png       the error budget along the route, one panel per repeat:
                                            localization, control and measurement error
  figures/weather_scans_<scenario>.png      when the run's drives had weather: its weather_scans.png
                                            (the LiDAR and the radar at one pose, clear and in each
                                            weather of the run), copied as it is
  report.html                               metrics table (one row per repeat and "all"), event
                                            counters, teach, timing, the figures
A missing or incomplete run directory is an error naming the file and what is missing (exit 1).
The same inputs give the same bytes: no dates, no software stamp in the PNGs.
"""
import argparse
import csv
import html
import json
import math
import os
import re
import shutil
import sys
from pathlib import Path

try:
    import matplotlib

    matplotlib.use("Agg")  # files only, no display
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Patch
except ImportError as error:
    sys.exit(f"report.py: the Python module '{error.name}' is missing for {sys.executable}: install the "
             "Debian package python3-matplotlib (apt-get install python3-matplotlib)")

# The per-repeat and summary metrics of metrics.json (the run-directory contract).
METRIC_KEYS = ("gt_lateral_rmse_m", "gt_lateral_max_m", "gps_lateral_rmse_m", "gps_lateral_max_m",
               "est_lateral_rmse_m", "est_lateral_max_m", "autonomy_rate", "interventions",
               "distance_m", "sim_time_s", "completed")
GEOREF_KEYS = ("x_min_m", "y_max_m", "px_per_m", "width_px", "height_px")
# The three views of the lateral error: (key, label in the table and box plot, box colour).
ERROR_KINDS = (("gt", "Ground truth", "#4c72b0"), ("gps", "GPS-measured", "#dd8452"),
               ("est", "T&R-estimated", "#55a868"))
PNG_METADATA = {"Software": None}  # matplotlib would stamp its version; leave it out


class ReportError(Exception):
    """An input problem a user can act on: the message names the file."""


# ---------------------------------------------------------------------------------------------
# Reading a run directory


def incomplete_hint(run_dir):
    if ".partial-" in run_dir.name:
        return " (the directory is still named .partial-<pid>: the run was interrupted or is running)"
    return " (the run directory is incomplete)"


def require_file(run_dir, relative):
    path = run_dir / relative
    if not path.is_file():
        raise ReportError(f"{path}: missing{incomplete_hint(run_dir)}")
    return path


def read_json(run_dir, relative):
    path = require_file(run_dir, relative)
    try:
        with open(path) as f:
            return json.load(f)
    except json.JSONDecodeError as e:
        raise ReportError(f"{path}:{e.lineno}:{e.colno}: not valid JSON: {e.msg}") from None


def require_keys(path, obj, keys, where):
    if not isinstance(obj, dict):
        raise ReportError(f"{path}: {where} is not an object")
    missing = [k for k in keys if k not in obj]
    if missing:
        raise ReportError(f"{path}: {where} lacks {', '.join(missing)}")


def read_csv(run_dir, relative, numeric, text=()):
    """Columns of a CSV file: numeric ones as float arrays (an empty cell is NaN), text as lists."""
    path = require_file(run_dir, relative)
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in (*numeric, *text) if c not in (reader.fieldnames or [])]
        if missing:
            raise ReportError(f"{path}: the header lacks the column(s) {', '.join(missing)}")
        columns = {c: [] for c in (*numeric, *text)}
        for row in reader:
            for c in numeric:
                try:
                    columns[c].append(float(row[c]) if row[c] else math.nan)
                except (TypeError, ValueError):
                    raise ReportError(f"{path}:{reader.line_num}: {c}: not a number: {row[c]!r}") from None
            for c in text:
                columns[c].append(row[c])
    return {c: (np.array(v) if c in numeric else v) for c, v in columns.items()}


def load_run(run_dir):
    """Everything the report needs from one run directory, checked against the contract."""
    if not run_dir.is_dir():
        raise ReportError(f"{run_dir}: no such run directory")
    metrics = read_json(run_dir, "metrics.json")
    path = run_dir / "metrics.json"
    require_keys(path, metrics, ("scenario", "route_length_m", "teach", "summary", "repeats", "timing"),
                 "the top level")
    require_keys(path, metrics["summary"], METRIC_KEYS, "summary")
    require_keys(path, metrics["teach"], ("distance_m", "sim_time_s", "vertices", "map_bytes"), "teach")
    require_keys(path, metrics["timing"], ("summary", "repeats"), "timing")
    for k, rep in enumerate(metrics["repeats"]):
        require_keys(path, rep, ("index", *METRIC_KEYS), f"repeats[{k}]")
    georef = read_json(run_dir, "world_map.json")
    require_keys(run_dir / "world_map.json", georef, GEOREF_KEYS, "the georeference")
    run = {"dir": run_dir, "metrics": metrics, "georef": georef,
           "map_png": require_file(run_dir, "world_map.png"),
           "teach": read_csv(run_dir, "teach/truth.csv", ("x_m", "y_m")), "repeats": []}
    weather_png = run_dir / "weather_scans.png"
    run["weather_png"] = weather_png if weather_png.is_file() else None
    if len(run["teach"]["x_m"]) < 2:
        raise ReportError(f"{run_dir / 'teach/truth.csv'}: fewer than 2 rows: no teach path to draw")
    for rep in metrics["repeats"]:
        d = f"repeat_{rep['index']}"
        run["repeats"].append({
            "index": rep["index"],
            "truth": read_csv(run_dir, f"{d}/truth.csv", ("t_s", "x_m", "y_m", "gt_lateral_m"), ("driver",)),
            "gps": read_csv(run_dir, f"{d}/gps.csv", ("t_s", "gps_lateral_m")),
            "est": read_csv(run_dir, f"{d}/estimate.csv", ("t_s", "est_lateral_m"), ("localization",)),
        })
    return run


def scored_errors(run, kind):
    """|lateral error| samples of every repeat as the metrics count them (sim/session.cpp): rows the
    Navigator drove (every row of a pilot-driven repeat phase, which has no Navigator row), GPS rows
    with an RTK fix, estimates that localized."""
    samples = []
    for rep in run["repeats"]:
        truth = rep["truth"]
        driver = np.array(truth["driver"], dtype=str)
        counted = driver == "navigator" if (driver == "navigator").any() else np.ones(len(driver), bool)
        if kind == "gt":
            values, keep = truth["gt_lateral_m"], counted
        else:
            rows = rep[kind]
            values = rows[f"{kind}_lateral_m"]
            # Who drove at each row's time: the truth row at or before it.
            at = np.clip(np.searchsorted(truth["t_s"], rows["t_s"], side="right") - 1, 0, None)
            keep = counted[at] if len(counted) else np.zeros(len(values), bool)
            if kind == "est":
                keep &= np.array(rows["localization"], dtype=str) == "localized"
        samples.append(np.abs(values[keep]))
    samples = np.concatenate(samples) if samples else np.array([])
    return samples[~np.isnan(samples)]


def counted_rows(rep, kind):
    """Which rows of a repeat's truth, gps or est file the metrics count (see scored_errors)."""
    truth = rep["truth"]
    driver = np.array(truth["driver"], dtype=str)
    counted = driver == "navigator" if (driver == "navigator").any() else np.ones(len(driver), bool)
    if kind == "truth":
        return counted
    rows = rep[kind]
    at = np.clip(np.searchsorted(truth["t_s"], rows["t_s"], side="right") - 1, 0, None)
    keep = counted[at] if len(counted) else np.zeros(len(rows["t_s"]), bool)
    if kind == "est":
        keep &= np.array(rows["localization"], dtype=str) == "localized"
    return keep & ~np.isnan(rows[f"{kind}_lateral_m"])


def budget_series(rep):
    """The error budget of one repeat along its route (sim/scoring.hpp): distance driven (m) and
    the signed error (m) of each term at its samples. The true lateral error is interpolated to the
    sample times from truth.csv."""
    truth = rep["truth"]
    t = truth["t_s"]
    if len(t) < 2:
        return {}
    driven = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(truth["x_m"]), np.diff(truth["y_m"])))])

    def at(times, values):
        return np.interp(times, t, values, left=np.nan, right=np.nan)

    est, gps = rep["est"], rep["gps"]
    ke, kg = counted_rows(rep, "est"), counted_rows(rep, "gps")
    te, tg = est["t_s"][ke], gps["t_s"][kg]
    e_est, e_gps = est["est_lateral_m"][ke], gps["gps_lateral_m"][kg]
    return {"localization": (at(te, driven), e_est - at(te, truth["gt_lateral_m"])),
            "control": (at(te, driven), e_est),
            "measurement": (at(tg, driven), e_gps - at(tg, truth["gt_lateral_m"]))}


# ---------------------------------------------------------------------------------------------
# Figures


def save_png(fig, path):
    """Writes the figure next to its final name first, so a failed run never leaves a valid-looking file."""
    partial = path.with_name(path.name + ".partial")
    fig.savefig(partial, format="png", dpi=100, bbox_inches="tight", pad_inches=0.1, metadata=PNG_METADATA)
    plt.close(fig)
    os.replace(partial, path)


def plot_error_map(run, vmax, path):
    g = run["georef"]
    x0, y1, s = g["x_min_m"], g["y_max_m"], g["px_per_m"]
    extent = (x0, x0 + g["width_px"] / s, y1 - g["height_px"] / s, y1)
    fig, ax = plt.subplots(figsize=(8, 7.5))
    ax.imshow(plt.imread(run["map_png"]), extent=extent, alpha=0.7, interpolation="antialiased")
    teach = run["teach"]
    # The teach path on top of the repeats (thin), so the reference stays visible everywhere.
    ax.plot(teach["x_m"], teach["y_m"], color="0.3", lw=0.7, label="teach path", zorder=6)

    cmap, norm = plt.get_cmap("RdYlGn_r"), plt.Normalize(0.0, vmax)
    labelled = set()
    for rep in run["repeats"]:
        t = rep["truth"]
        xy = np.column_stack([t["x_m"], t["y_m"]])
        if len(xy) < 2:
            continue
        err = np.abs(t["gt_lateral_m"])
        ax.plot(xy[:, 0], xy[:, 1], color="black", lw=3.6, zorder=3)  # an outline against the terrain
        segments = LineCollection(np.stack([xy[:-1], xy[1:]], axis=1), cmap=cmap, norm=norm, lw=2.4, zorder=4)
        segments.set_array(0.5 * (err[:-1] + err[1:]))  # each segment: the mean of its two ends
        ax.add_collection(segments)
        # Who drove: a wide band under the path where the pilot intervened, squares where halted.
        driver = np.array(t["driver"])
        pilot_band = dict(color="magenta", lw=10, alpha=0.45, solid_capstyle="butt")
        halted_marks = dict(ls="none", marker="s", ms=6, mfc="black", mec="white")
        for name, label, style in (("pilot", "pilot (intervention)", pilot_band),
                                   ("halted", "halted", halted_marks)):
            rows = np.where(driver == name, 1.0, np.nan)  # NaN breaks the line between segments
            if np.isnan(rows).all():
                continue
            ax.plot(xy[:, 0] * rows, xy[:, 1] * rows, zorder=2 if name == "pilot" else 5,
                    label=None if name in labelled else label, **style)
            labelled.add(name)

    # A square view of the taught route with a margin (a straight teach still shows its
    # surroundings), kept inside the world picture.
    tx, ty = teach["x_m"], teach["y_m"]
    half = 0.5 * max(np.ptp(tx), np.ptp(ty)) + max(5.0, 0.05 * max(np.ptp(tx), np.ptp(ty)))
    for centre, lo, hi, set_lim in ((0.5 * (tx.min() + tx.max()), extent[0], extent[1], ax.set_xlim),
                                    (0.5 * (ty.min() + ty.max()), extent[2], extent[3], ax.set_ylim)):
        a, b = max(lo, centre - half), min(hi, centre + half)
        set_lim(a, b)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m, east)")
    ax.set_ylabel("y (m, north)")
    m = run["metrics"]
    ax.set_title(f"{m['scenario']}: ground-truth lateral error of {len(run['repeats'])} repeat(s)")
    ax.legend(loc="upper right", framealpha=0.9, fontsize=9)
    fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=cmap), ax=ax, shrink=0.8,
                 label="|lateral error| (m)")
    fig.tight_layout()
    save_png(fig, path)


# The terms of the error budget: (key, label, colour).
BUDGET_TERMS = (("localization", "localization (estimated - true)", "#c44e52"),
                ("control", "control (estimated)", "#55a868"),
                ("measurement", "measurement (GPS - true)", "#dd8452"))


def plot_error_budget(run, path):
    """One panel per repeat: the three terms of the error budget against the distance driven."""
    reps = run["repeats"]
    fig, axes = plt.subplots(max(1, len(reps)), 1, figsize=(9, 1.0 + 2.2 * max(1, len(reps))),
                             sharex=True, squeeze=False)
    budgets = {rep["index"]: rep.get("budget", {}) for rep in run["metrics"]["repeats"]}
    for ax, rep in zip(axes[:, 0], reps):
        series = budget_series(rep)
        for key, label, colour in BUDGET_TERMS:
            if key not in series or len(series[key][0]) == 0:
                continue
            stats = budgets.get(rep["index"], {}).get(key, {})
            rmse = stats.get("rmse_m")
            if rmse is not None:
                label = f"{label}, RMSE {rmse:.3f} m"
            ax.plot(*series[key], color=colour, lw=1.0, label=label)
        ax.axhline(0.0, color="0.5", lw=0.6)
        lo, hi = ax.get_ylim()
        ax.set_ylim(lo, hi + 0.4 * (hi - lo))  # headroom for the legend
        ax.set_ylabel("lateral (m)")
        ax.set_title(f"repeat {rep['index']}", fontsize=10, loc="left")
        ax.grid(color="0.9")
        ax.legend(loc="upper right", fontsize=8, ncol=3, framealpha=0.9)
    axes[-1, 0].set_xlabel("distance driven (m)")
    fig.suptitle(f"{run['metrics']['scenario']}: error budget along the route "
                 "(left of the path +; true = control - localization)", fontsize=11)
    fig.tight_layout()
    save_png(fig, path)


def plot_error_box(runs, path):
    """One group of three boxes per route, as in the field paper's lateral-error figure."""
    fig, ax = plt.subplots(figsize=(max(6.0, 1.0 + 2.2 * len(runs)), 5))
    for i, run in enumerate(runs):
        for j, (kind, _, colour) in enumerate(ERROR_KINDS):
            position, data = 4 * i + j, scored_errors(run, kind)
            if len(data) == 0:  # e.g. GPS on a route without any RTK fix
                ax.text(position, 0.0, "no data", rotation=90, ha="center", va="bottom", fontsize=8)
                continue
            ax.boxplot(data, positions=[position], widths=0.7, patch_artist=True,
                       boxprops=dict(facecolor=colour), medianprops=dict(color="black"),
                       flierprops=dict(marker=".", markersize=3, markeredgecolor=colour))
    ax.set_xticks([4 * i + 1 for i in range(len(runs))],
                  [f"{r['label']}\n{sensor_modality(r)}, {r['metrics']['route_length_m']:.0f} m"
                   for r in runs])
    ax.set_xlim(-1, 4 * len(runs) - 1)
    ax.set_ylim(0.0, 1.15 * ax.get_ylim()[1])  # headroom for the legend
    ax.set_ylabel("|lateral error| (m)")
    ax.grid(axis="y", color="0.85")
    ax.legend(handles=[Patch(facecolor=c, edgecolor="black", label=n) for _, n, c in ERROR_KINDS],
              loc="upper center", ncol=3, fontsize=9)
    ax.set_title("Lateral path-tracking error per route (all repeats)")
    fig.tight_layout()
    save_png(fig, path)


# ---------------------------------------------------------------------------------------------
# The HTML page


def fmt(value, spec, unit=""):
    """A table cell: n/a for null (e.g. GPS on a route without RTK), otherwise the formatted number."""
    if value is None:
        return "n/a"
    if isinstance(value, bool):
        return "yes" if value else "no"
    return f"{value:{spec}}{unit}"


def metric_cells(m):
    cells = []
    for kind, _, _ in ERROR_KINDS:
        cells += [fmt(m[f"{kind}_lateral_rmse_m"], ".3f"), fmt(m[f"{kind}_lateral_max_m"], ".3f")]
    rate = None if m["autonomy_rate"] is None else 100.0 * m["autonomy_rate"]
    completed = fmt(m["completed"], "")
    if m["completed"] is False and m.get("outcome"):
        completed += f" ({m['outcome']})"  # stuck, time_limit, ...
    return cells + [fmt(rate, ".1f", " %"), fmt(m["interventions"], "d"),
                    fmt(m.get("corridor_breaches"), "d"), fmt(m["distance_m"], ".1f"),
                    fmt(m["sim_time_s"], ".1f"), completed]


def row(cells, first_text=1, css="", lead=""):
    """A table row; the first first_text cells are left-aligned text, the rest numbers. lead: raw
    cells in front (a route cell spanning several rows)."""
    tds = "".join(f'<td class="t">{html.escape(str(c))}</td>' if k < first_text
                  else f"<td>{html.escape(c)}</td>" for k, c in enumerate(cells))
    return f"<tr{css}>{lead}{tds}</tr>"


def sensor_modality(run):
    """The stack's sensor of a run (runs written before the LiDAR pipeline existed are radar)."""
    return "LiDAR" if run["metrics"].get("sensor", "radar") == "lidar" else "Radar"


def route_rows(label, rows, sensor=None):
    """The rows of one route, its name (and, given, its sensor) in cells spanning them; the last
    row is the "all" row."""
    lead = f'<td class="t" rowspan="{len(rows)}">{html.escape(label)}</td>'
    if sensor is not None:
        lead += f'<td class="t" rowspan="{len(rows)}">{html.escape(sensor)}</td>'
    return [row(cells, css=' class="all"' if k == len(rows) - 1 else "", lead=lead if k == 0 else "")
            for k, cells in enumerate(rows)]


def table(name, head, body):
    return f'<table id="{name}">\n' + head + "\n" + "\n".join(body) + "\n</table>"


def metrics_table(runs):
    head = ('<tr><th rowspan="2">Route</th><th rowspan="2">Sensor Modality</th>'
            '<th rowspan="2">Repeat</th>'
            + "".join(f'<th colspan="2">{html.escape(n)} (m)</th>' for _, n, _ in ERROR_KINDS)
            + "".join(f'<th rowspan="2">{name}</th>' for name in (
                "Autonomy", "Interventions", "Corridor breaches", "Distance (m)", "Sim time (s)",
                "Completed"))
            + "</tr>"
            + "\n<tr>" + "<th>RMSE</th><th>max</th>" * len(ERROR_KINDS) + "</tr>")
    body = []
    for run in runs:
        m = run["metrics"]
        rows = [[f"{rep['index']} ({rep['label']})" if rep.get("label") else rep["index"]] + metric_cells(rep)
                for rep in m["repeats"]]
        body += route_rows(run["label"], rows + [["all"] + metric_cells(m["summary"])],
                           sensor_modality(run))
    return table("metrics", head, body)


def budget_table(runs):
    """The error budget of metrics.json (runs written before it existed have none: left out)."""
    head = ('<tr><th rowspan="2">Route</th><th rowspan="2">Repeat</th>'
            + "".join(f'<th colspan="3">{html.escape(n)} (m)</th>' for _, n, _ in BUDGET_TERMS)
            + "</tr>\n<tr>" + "<th>RMSE</th><th>max</th><th>mean</th>" * len(BUDGET_TERMS) + "</tr>")

    def cells(m):
        out = []
        for key, _, _ in BUDGET_TERMS:
            term = m.get("budget", {}).get(key, {})
            out += [fmt(term.get(k), ".3f") for k in ("rmse_m", "max_m", "mean_m")]
        return out

    body = []
    for run in runs:
        m = run["metrics"]
        if "budget" not in m["summary"]:
            continue
        rows = [[rep["index"]] + cells(rep) for rep in m["repeats"]]
        body += route_rows(run["label"], rows + [["all"] + cells(m["summary"])])
    if not body:
        return "<p>No error budget in these runs (written by an older rtr).</p>"
    return table("budget", head, body)


def teach_table(runs):
    head = ("<tr><th>Route</th><th>Route length (m)</th><th>Taught distance (m)</th>"
            "<th>Sim time (s)</th><th>Map vertices</th><th>Map size (KiB)</th></tr>")
    body = [row([r["label"], fmt(r["metrics"]["route_length_m"], ".1f"), fmt(t["distance_m"], ".1f"),
                 fmt(t["sim_time_s"], ".1f"), fmt(t["vertices"], "d"), fmt(t["map_bytes"] / 1024, ".1f")])
            for r in runs for t in [r["metrics"]["teach"]]]
    return table("teach", head, body)


def timing_table(runs):
    head = "<tr><th>Route</th><th>Phase</th><th>Wall time (s)</th><th>Real-time factor</th></tr>"
    body = []
    for run in runs:
        timing = run["metrics"]["timing"]
        s = timing["summary"]
        rows = []
        if "teach_wall_time_s" in s:
            rows.append(["teach", fmt(s["teach_wall_time_s"], ".1f"),
                         fmt(s.get("teach_real_time_factor"), ".2f")])
        rows += [[f"repeat {t.get('index', '?')}", fmt(t.get("wall_time_s"), ".1f"),
                  fmt(t.get("real_time_factor"), ".2f")] for t in timing["repeats"]]
        rows.append(["all repeats", fmt(s.get("wall_time_s"), ".1f"), fmt(s.get("real_time_factor"), ".2f")])
        body += route_rows(run["label"], rows)
    return table("timing", head, body)


def events_table(runs):
    """The event counters of metrics.json (halts, failures, injected faults...), non-zero ones only."""
    n = max(len(r["metrics"]["repeats"]) for r in runs)
    head = ("<tr><th>Route</th><th>Event</th>" + "".join(f"<th>repeat {k}</th>" for k in range(1, n + 1))
            + "<th>all</th></tr>")
    body = []
    for run in runs:
        per_repeat = [rep.get("counters", {}) for rep in run["metrics"]["repeats"]]
        total = run["metrics"]["summary"].get("counters", {})
        for name in sorted(k for k, v in total.items() if v):
            cells = [fmt(c.get(name), "d") for c in per_repeat] + [""] * (n - len(per_repeat))
            body.append(row([run["label"], name] + cells + [fmt(total[name], "d")], first_text=2))
    return table("events", head, body) if body else "<p>No event counters recorded.</p>"


def runs_list(runs, out_dir):
    items = []
    for r in runs:
        m = r["metrics"]
        where = os.path.relpath(r["dir"], out_dir)
        where = "this directory" if where == "." else f"<code>{html.escape(where)}</code>"
        items.append(f"<li><b>{html.escape(r['label'])}</b>: world {html.escape(str(m.get('world', '?')))}, "
                     f"seed {html.escape(str(m.get('seed', '?')))}, "
                     f"rtr {html.escape(str(m.get('software_version', '?')))}, "
                     f"run directory {where}</li>")
    return "<ul>" + "".join(items) + "</ul>"


STYLE = """body { font-family: sans-serif; margin: 24px; color: #222; max-width: 1150px; }
table { border-collapse: collapse; margin: 8px 0 8px; font-size: 90%; }
th, td { border: 1px solid #999; padding: 3px 8px; text-align: right; }
th { background: #dde6f0; text-align: center; }
td.t { text-align: left; }
tr.all td { font-weight: bold; background: #eef0f2; }
p.note { color: #555; font-size: 90%; margin-top: 0; }
figure { margin: 16px 0 24px; }
img { max-width: 100%; display: block; }"""


def write_html(runs, figures, out_dir):
    title = "rtr-sim report: " + ", ".join(r["label"] for r in runs)
    figs = "\n".join(f'<figure><img src="figures/{html.escape(name)}" alt="{html.escape(caption)}">'
                   f"<figcaption>{html.escape(caption)}</figcaption></figure>" for name, caption in figures)
    page = f"""<!DOCTYPE html>
<html lang="en">
<head><meta charset="utf-8"><title>{html.escape(title)}</title>
<style>
{STYLE}
</style></head>
<body>
<h1>{html.escape(title)}</h1>
{runs_list(runs, out_dir)}
<h2>Lateral path-tracking error</h2>
{metrics_table(runs)}
<p class="note">Lateral error: distance from the robot to the closest teach-path segment, counted while
the Navigator drove. Ground truth: the simulator's true pose against the teach truth path.
GPS-measured: RTK positions of the repeat against the teach (only with an RTK fix; n/a without any).
T&amp;R-estimated: the stack's own localization (scans that localized). "all" pools the samples of
every repeat. Autonomy: share of the distance the Navigator
drove (the rest: the pilot's interventions). Corridor breaches: ground-truth samples beyond the
MPC corridor + 0.1 m while the Navigator drove.</p>
<h2>Error budget</h2>
{budget_table(runs)}
<p class="note">The lateral error split at the same times (the truth interpolated to them):
localization = the stack's estimated lateral error minus the true one (at each localization),
control = the estimated lateral error the controller leaves, measurement = the GPS-measured
minus the true lateral error (at each RTK fix). Ground truth = control - localization; mean: the
signed mean (a one-sided bias).</p>
<h2>Events</h2>
{events_table(runs)}
<h2>Teach</h2>
{teach_table(runs)}
<h2>Timing</h2>
{timing_table(runs)}
<p class="note">Wall-clock figures of the machine that ran the simulation (the only part of a run that
is not deterministic). Real-time factor: simulated time over wall time.</p>
<h2>Figures</h2>
{figs}
</body>
</html>
"""
    path = out_dir / "report.html"
    partial = path.with_name(path.name + ".partial")
    partial.write_text(page, encoding="utf-8")
    os.replace(partial, path)
    return path


# ---------------------------------------------------------------------------------------------


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run_dirs", nargs="+", type=Path, metavar="RUN_DIR")
    parser.add_argument("-o", "--output", type=Path, metavar="OUT_DIR",
                        help="where report.html and figures/ go (default: the run directory, if only one)")
    args = parser.parse_args()
    if args.output is None and len(args.run_dirs) > 1:
        parser.error("with several run directories, -o OUT_DIR is required")
    out_dir = args.output or args.run_dirs[0]

    try:
        runs = [load_run(d) for d in args.run_dirs]
    except ReportError as e:
        sys.exit(f"report.py: {e}")
    # File-name labels: the scenario name, numbered when the same scenario comes twice.
    seen = {}
    for run in runs:
        name = re.sub(r"[^A-Za-z0-9_.-]", "_", str(run["metrics"]["scenario"]))
        seen[name] = seen.get(name, 0) + 1
        run["label"] = name if seen[name] == 1 else f"{name}-{seen[name]}"

    figures_dir = out_dir / "figures"
    figures_dir.mkdir(parents=True, exist_ok=True)
    # One colour scale for every map of the report, so that routes compare; at least 0.1 m, in
    # 0.05 m steps.
    worst = max((float(np.nanmax(np.abs(rep["truth"]["gt_lateral_m"]), initial=0.0))
                 for r in runs for rep in r["repeats"]), default=0.0)
    vmax = max(0.1, math.ceil(worst / 0.05) * 0.05)
    figures = []
    for run in runs:
        name = f"lateral_error_map_{run['label']}.png"
        plot_error_map(run, vmax, figures_dir / name)
        figures.append((name, f"{run['label']}: the repeats' true paths coloured by |lateral error| "
                              "(ground truth) over the teach path; magenta bands mark the pilot's "
                              "interventions."))
    for run in runs:
        name = f"error_budget_{run['label']}.png"
        plot_error_budget(run, figures_dir / name)
        figures.append((name, f"{run['label']}: the error budget of each repeat along the route: "
                              "localization error (the stack's estimated lateral error minus the "
                              "true one), control error (the estimated lateral error the controller "
                              "leaves) and measurement error (GPS-measured minus true lateral error), "
                              "at the samples the metrics count."))
    for run in runs:
        if run["weather_png"] is None:
            continue
        name = f"weather_scans_{run['label']}.png"
        shutil.copyfile(run["weather_png"], figures_dir / name)
        figures.append((name, f"{run['label']}: the LiDAR (left: from above and, below, from the "
                              "side; points coloured by range) and the radar (right) standing at one "
                              "pose of the teach path, in clear weather and in each weather of the "
                              "run's drives (rtr weather scans draws the same for any pose)."))
    plot_error_box(runs, figures_dir / "lateral_error_box.png")
    figures.append(("lateral_error_box.png",
                    "|lateral error| per route, the samples the metrics count (the Navigator driving; "
                    "GPS with an RTK fix; estimates that localized): ground truth, GPS-measured and "
                    "T&R-estimated (box: quartiles, whiskers: 1.5 IQR)."))
    path = write_html(runs, figures, out_dir)
    print(f"wrote {path} and {len(figures)} figure(s) in {figures_dir}", file=sys.stderr)


if __name__ == "__main__":
    main()
