#!/usr/bin/env python3
"""Writes tests/data/runs/tiny_run/: a small hand-made run directory in the layout `rtr run` writes
(the run-directory contract), so that `rtr report` can be tested without running the closed loop.

The world is 16 m x 16 m of grass with a gravel ring; the route is a circle of radius 3 m driven
counter-clockwise at 1.5 m/s (yaw rate 0.5 rad/s, the MPC's limit), taught once and repeated twice:
  repeat 1: a small wavy lateral error, all autonomous;
  repeat 2: a 0.3 m bulge that a pilot takes over (one intervention), and an RTK outage.
Every number is a closed-form function of time (no randomness), and metrics.json is computed from the
values as written to the CSVs, so the files agree with each other.

Not included: map.sqlite (a binary teach map), table.md (the report builds its table from
metrics.json) and scenario.yaml (its world key must be an absolute path).
Usage (Debian's python3 with python3-matplotlib):
  python3 tests/data/runs/make_tiny_run.py        # rewrites tests/data/runs/tiny_run/
"""
import json
import math
import shutil
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

OUT = Path(__file__).resolve().parent / "tiny_run"
RADIUS_M, SPEED_MPS, RATE_HZ, SCAN_HZ = 3.0, 1.5, 10.0, 4.0
LOOP_S = 2 * math.pi * RADIUS_M / SPEED_MPS  # 12.57 s: 126 truth rows per phase
TREES = [(5.0, 1.0), (-1.5, 5.5), (-4.5, -4.0)]  # what the radar "sees" (points.csv)
# world_map.png georeference: 16 m x 16 m at 20 px/m, centred on the route.
GEOREF = {"x_min_m": -8.0, "y_max_m": 8.0, "px_per_m": 20.0, "width_px": 320, "height_px": 320}


def lateral_1(t):
    """Repeat 1: signed lateral error (left positive, i.e. towards the centre), metres."""
    return 0.02 + 0.06 * math.sin(4 * math.pi * t / LOOP_S)


def lateral_2(t):
    """Repeat 2: a Gaussian bulge outwards peaking at -0.3 m half-way round."""
    return 0.03 - 0.33 * math.exp(-(((t - 0.5 * LOOP_S) / 1.0) ** 2))


def pose(t, lateral):
    """Robot pose at time t with the given lateral offset from the taught circle."""
    theta = SPEED_MPS * t / RADIUS_M
    r = RADIUS_M - lateral  # the left normal of a counter-clockwise circle points inwards
    yaw = theta + math.pi / 2
    return r * math.cos(theta), r * math.sin(theta), math.atan2(math.sin(yaw), math.cos(yaw))


def write_csv(path, header, rows):
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for row in rows:
            f.write(",".join(row) + "\n")


def f3(v):
    return f"{v:.3f}"


def phase_times():
    n = int(LOOP_S * RATE_HZ) + 1
    return [k / RATE_HZ for k in range(n)]


def write_world_map():
    """Grass, a gravel ring under the route, three trees: a tiny stand-in for `rtr world show`."""
    g = GEOREF
    u = (np.arange(g["width_px"]) + 0.5) / g["px_per_m"] + g["x_min_m"]
    v = g["y_max_m"] - (np.arange(g["height_px"]) + 0.5) / g["px_per_m"]
    x, y = np.meshgrid(u, v)
    img = np.empty(x.shape + (3,), dtype=np.uint8)
    img[:] = (118, 158, 84)  # short_grass
    img[np.abs(np.hypot(x, y) - RADIUS_M) < 0.7] = (168, 152, 128)  # gravel
    for tx, ty in TREES:
        img[np.hypot(x - tx, y - ty) < 0.6] = (34, 110, 44)  # foliage
    plt.imsave(OUT / "world_map.png", img, metadata={"Software": None})
    with open(OUT / "world_map.json", "w") as f:
        json.dump(GEOREF, f, indent=2)
        f.write("\n")


def write_phase(d, lateral, pilot_window, rtk_outage):
    """One repeat: truth, gps, estimate, commands and points; returns its metrics, counted as
    sim/session.cpp counts them: samples while the Navigator drove, GPS with an RTK fix, estimates
    that localized."""
    def driver_at(t):  # who drove at t: the truth row at or before it
        row_t = math.floor(t * RATE_HZ + 1e-9) / RATE_HZ
        return "pilot" if pilot_window[0] <= row_t < pilot_window[1] else "navigator"

    truth, gps, est, cmds, pts = [], [], [], [], []
    gt, gps_lat, est_lat = [], [], []
    dist = {"navigator": 0.0, "pilot": 0.0}
    prev = None
    for t in phase_times():
        e = lateral(t)
        x, y, yaw = pose(t, e)
        driver = driver_at(t)
        truth.append([f3(t), f3(x), f3(y), "0.000", f3(yaw), f3(SPEED_MPS), f3(e), driver])
        if driver == "navigator":
            gt.append(float(f3(e)))
        if prev is not None:
            dist[driver] += math.hypot(float(f3(x)) - prev[0], float(f3(y)) - prev[1])
        prev = (float(f3(x)), float(f3(y)))
        # GPS: the antenna is 0.3 m ahead of base_link; its lateral error is off by a small wobble.
        gx, gy = x + 0.3 * math.cos(yaw), y + 0.3 * math.sin(yaw)
        if rtk_outage[0] <= t < rtk_outage[1]:
            gps.append([f3(t), "", "", "", "0", ""])
        else:
            ge = e + 0.015 * math.sin(7.0 * t)
            gps.append([f3(t), f3(gx), f3(gy), "1.200", "1", f3(ge)])
            if driver == "navigator":
                gps_lat.append(float(f3(ge)))
        cmds.append([f3(t), f3(SPEED_MPS), f3(SPEED_MPS / RADIUS_M), driver])
    # Radar scans at 4 Hz: the Navigator believes a third of the true error (as in the field).
    scans = int(LOOP_S * SCAN_HZ)
    for k in range(scans):
        t = (k + 0.5) / SCAN_HZ
        e_est = lateral(t) / 3.0
        x, y, yaw = pose(t, e_est)
        state = "poor_match" if k % 10 == 9 else "localized"
        est.append([f3(t), f3(x), f3(y), f3(yaw), f3(e_est), state])
        if state == "localized" and driver_at(t) == "navigator":
            est_lat.append(float(f3(e_est)))
        rx, ry, ryaw = pose(t, lateral(t))
        for tx, ty in TREES:  # the trees in the robot frame at the scan's stamp
            dx, dy = tx - rx, ty - ry
            c, s = math.cos(ryaw), math.sin(ryaw)
            pts.append([f3(t), f3(c * dx + s * dy), f3(-s * dx + c * dy)])
    write_csv(d / "truth.csv", "t_s,x_m,y_m,z_m,yaw_rad,v_mps,gt_lateral_m,driver".split(","), truth)
    write_csv(d / "gps.csv", "t_s,x_m,y_m,z_m,rtk_fixed,gps_lateral_m".split(","), gps)
    write_csv(d / "estimate.csv", "t_s,x_m,y_m,yaw_rad,est_lateral_m,localization".split(","), est)
    write_csv(d / "commands.csv", "t_s,v_mps,w_radps,driver".split(","), cmds)
    write_csv(d / "points.csv", "t_s,x_m,y_m".split(","), pts)
    counters = {"collisions": 0, "fault_gps_blocked": sum(r[4] == "0" for r in gps), "halts": 0,
                "localization_failures": 0, "scans_received": scans}
    interventions = 1 if pilot_window[1] > pilot_window[0] else 0
    return samples_metrics(gt, gps_lat, est_lat, dist, float(truth[-1][0]), interventions, counters)


def samples_metrics(gt, gps, est, dist, sim_time_s, interventions, counters):
    """The metrics of metrics.json (sim/scoring.cpp: metres to 0.1 mm, rates to 1e-6)."""
    def rmse(v):
        return round(math.sqrt(sum(e * e for e in v) / len(v)), 4) if v else None

    def emax(v):
        return round(max(abs(e) for e in v), 4) if v else None

    total = dist["navigator"] + dist["pilot"]
    return {"gt_lateral_rmse_m": rmse(gt), "gt_lateral_max_m": emax(gt),
            "gps_lateral_rmse_m": rmse(gps), "gps_lateral_max_m": emax(gps),
            "est_lateral_rmse_m": rmse(est), "est_lateral_max_m": emax(est),
            "gt_samples": len(gt), "gps_samples": len(gps), "est_samples": len(est),
            "autonomy_rate": round(dist["navigator"] / total, 6), "interventions": interventions,
            "distance_m": round(total, 4), "sim_time_s": round(sim_time_s, 4), "completed": True,
            "outcome": "completed", "corridor_breaches": 0, "counters": counters,
            "_samples": (gt, gps, est, dist)}


def timing(teach_wall_s, teach_sim_s, wall_s, sim_s):
    """Made-up wall-clock times (the one non-deterministic part of a real metrics.json)."""
    def entry(w, s):
        return {"wall_time_s": w, "real_time_factor": round(s / w, 3)}
    summary = {**entry(sum(wall_s), sum(sim_s)), "teach_wall_time_s": teach_wall_s,
               "teach_real_time_factor": round(teach_sim_s / teach_wall_s, 3)}
    return {"summary": summary,
            "repeats": [{"index": k + 1, **entry(w, s)} for k, (w, s) in enumerate(zip(wall_s, sim_s))]}


def main():
    if OUT.exists():
        shutil.rmtree(OUT)
    OUT.mkdir(parents=True)
    write_world_map()
    # Teach: the circle itself (GPS always fixed).
    times = phase_times()
    teach = [pose(t, 0.0) for t in times]
    write_csv(OUT / "teach/truth.csv", "t_s,x_m,y_m,z_m,yaw_rad,v_mps".split(","),
              [[f3(t), f3(x), f3(y), "0.000", f3(yaw), f3(SPEED_MPS)]
               for t, (x, y, yaw) in zip(times, teach)])
    write_csv(OUT / "teach/gps.csv", "t_s,x_m,y_m,z_m,rtk_fixed".split(","),
              [[f3(t), f3(x + 0.3 * math.cos(yaw)), f3(y + 0.3 * math.sin(yaw)), "1.200", "1"]
               for t, (x, y, yaw) in zip(times, teach)])
    teach_dist = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(teach, teach[1:]))

    repeats = [write_phase(OUT / "repeat_1", lateral_1, (0.0, 0.0), (0.0, 0.0)),
               write_phase(OUT / "repeat_2", lateral_2, (5.6, 7.2), (2.0, 3.0))]
    # "all": the samples of every repeat pooled (not the mean of the per-repeat values).
    pooled = [sum((r["_samples"][i] for r in repeats), []) for i in range(3)]
    dist = {k: sum(r["_samples"][3][k] for r in repeats) for k in ("navigator", "pilot")}
    counters = {k: sum(r["counters"][k] for r in repeats) for k in repeats[0]["counters"]}
    summary = samples_metrics(*pooled, dist, sum(r["sim_time_s"] for r in repeats),
                              sum(r["interventions"] for r in repeats), counters)
    summary["repeats"] = len(repeats)
    for r in repeats + [summary]:
        del r["_samples"]
    repeats[1] = {"label": "bulge", **repeats[1]}
    metrics = {
        "scenario": "tiny_loop", "world": "tiny_world", "route_length_m": round(teach_dist, 3),
        "seed": 7, "software_version": "0.1.0 (test fixture)",
        "teach": {"distance_m": round(teach_dist, 3), "sim_time_s": times[-1], "vertices": 38,
                  "map_bytes": 123456},
        "summary": summary,
        "repeats": [{"index": k + 1, **r} for k, r in enumerate(repeats)],
        "timing": timing(4.0, times[-1], [4.5, 5.0], [r["sim_time_s"] for r in repeats]),
    }
    with open(OUT / "metrics.json", "w") as f:
        json.dump(metrics, f, indent=2)
        f.write("\n")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
