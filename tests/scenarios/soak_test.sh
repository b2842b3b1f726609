#!/usr/bin/env bash
# Soak (label soak): `rtr run SCENARIO --repeats N` in one process; the resident memory at the end
# of the last repeat is within 5% of the one after repeat 2 (the first repeat still grows caches:
# the map's submap targets, Embree's and Ipopt's allocators), and the CPU time per repeat does not
# trend upwards: the least-squares line through repeats 2..N rises by less than 20% of their mean
# over the run (CPU time, not wall time, and a trend, not one sample: the machines are shared and
# one repeat's CPU time varies by +/-10% with the load; wall times are printed).
set -u
rtr=$1 scenario=$2 repeats=${3:-10}
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
"$rtr" run "$scenario" --repeats "$repeats" -o "$out/run" --quiet --no-report ||
  { echo "FAIL: rtr run exited $?"; exit 1; }
python3 - "$out/run/metrics.json" "$repeats" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
n = int(sys.argv[2])
rows = m["timing"]["repeats"]
done = [r for r in m["repeats"] if r["completed"]]
print("repeat  resident_mib  cpu_time_s  wall_time_s")
for r in rows:
    print(f"{r['index']:6d}  {r['resident_mib']:12.1f}  {r['cpu_time_s']:10.2f}  {r['wall_time_s']:11.2f}")
fail = []
if len(rows) != n: fail.append(f"{len(rows)} repeats recorded, {n} expected")
if len(done) != n: fail.append(f"{n - len(done)} repeats did not complete")
if len(rows) >= 2:
    base, last = rows[1], rows[-1]
    growth = last["resident_mib"] / base["resident_mib"] - 1.0
    print(f"resident growth repeat 2 -> {last['index']}: {100 * growth:.2f}%")
    if not growth < 0.05: fail.append(f"resident memory grew {100 * growth:.1f}% (limit 5%)")
    xs = [r["index"] for r in rows[1:]]
    ys = [r["cpu_time_s"] for r in rows[1:]]
    if len(xs) >= 3:
        mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
        slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
        rise = slope * (xs[-1] - xs[0]) / my
        print(f"CPU time per repeat: mean {my:.2f} s, trend over repeats 2..{xs[-1]}: {100 * rise:+.1f}%")
        if not rise < 0.20: fail.append(f"CPU time per repeat rises {100 * rise:.0f}% (limit 20%)")
print("FAIL: " + "; ".join(fail) if fail else "ok")
sys.exit(1 if fail else 0)
PY
