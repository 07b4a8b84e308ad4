#!/usr/bin/env python3
"""Reads cableloop's recordings back with the Rerun SDK (rerun-sdk, the version pinned in the
README) and checks them against the CSV files written by the same run.

    python tests/rrd_roundtrip.py OUT_DIR DELTA_T
    python tests/rrd_roundtrip.py --spatial-dynamic OUT_DIR

OUT_DIR holds results.csv, recording.rrd (from `cableloop run`) and dynamic.csv, dynamic.rrd
(from `cableloop simulate`); DELTA_T is the δt the recording draws (the README's "Viewing
results"). With `--spatial-dynamic`, OUT_DIR holds dynamic.csv and dynamic.rrd of `simulate` on
a spatial scene with one loop named `loop`. Exits non-zero, naming the series, on any mismatch.
"""
import csv
import math
import sys
from pathlib import Path

from rerun.experimental import RrdReader


def series(rrd: Path, entity: str, timeline: str) -> dict:
    """{time: value} of the Scalars logged at `entity` on `timeline`."""
    out = {}
    for chunk in RrdReader(str(rrd)).stream().collect().stream():
        if str(chunk.entity_path) != entity or chunk.is_static:
            continue
        batch = chunk.to_record_batch()
        names = batch.schema.names
        if timeline not in names or "Scalars:scalars" not in names:
            continue
        times = batch.column(names.index(timeline))
        values = batch.column(names.index("Scalars:scalars")).to_pylist()
        for k in range(batch.num_rows):
            t = times[k].value if hasattr(times[k], "value") else times[k].as_py()
            if values[k]:
                out[t] = values[k][0]
    return out


def series_name(rrd: Path, entity: str, timeline: str) -> str:
    """The name Rerun's time-series view gives the series at `entity`: the SeriesLines name
    logged at the entity's first time (its rows carry it there, and latest-at holds it at every
    later time). Exits when it is missing or logged later than the first value."""
    first = None
    for chunk in RrdReader(str(rrd)).stream().collect().stream():
        if str(chunk.entity_path) != entity or chunk.is_static:
            continue
        batch = chunk.to_record_batch()
        cols = batch.schema.names
        if timeline not in cols:
            continue
        times = batch.column(cols.index(timeline))
        names = (batch.column(cols.index("SeriesLines:names")).to_pylist()
                 if "SeriesLines:names" in cols else [None] * batch.num_rows)
        for k in range(batch.num_rows):
            t = times[k].value if hasattr(times[k], "value") else times[k].as_py()
            if first is None or t < first[0]:
                first = (t, names[k])
    if first is None or not first[1]:
        sys.exit(f"{rrd} {entity}: no series name at its first time {first and first[0]}")
    name = first[1][0]
    print(f"ok {entity}: named {name!r} from its first time on")
    return name


def check(name: str, logged: dict, expected: dict, tol: float = 1e-12) -> None:
    if set(logged) != set(expected):
        missing = sorted(set(expected) - set(logged))[:5]
        extra = sorted(set(logged) - set(expected))[:5]
        sys.exit(f"{name}: {len(logged)} values logged, {len(expected)} expected "
                 f"(missing {missing}, extra {extra})")
    worst = max((abs(logged[k] - expected[k]) for k in expected), default=0.0)
    if not worst <= tol * max(1.0, max(abs(v) for v in expected.values())):
        sys.exit(f"{name}: differs from the CSV by up to {worst}")
    print(f"ok {name}: {len(expected)} values, max |difference| {worst:.3g}")


def by_row(rrd: Path, entity: str, rows: list) -> dict:
    """{row: value} of `entity` on sim_time (a duration in nanoseconds), its times matched to
    the rows' time_s in order."""
    logged = series(rrd, entity, "sim_time")
    times = sorted(logged)
    if len(times) != len(rows):
        sys.exit(f"{rrd} {entity}: {len(times)} values for {len(rows)} rows of dynamic.csv")
    for t, r in zip(times, rows):
        if abs(t * 1e-9 - float(r["time_s"])) > 1e-6:
            sys.exit(f"{rrd} {entity}: time {t * 1e-9} s against dynamic.csv {r['time_s']}")
    return {k: logged[t] for k, t in enumerate(times)}


def spatial_dynamic(out: Path) -> None:
    rrd = out / "dynamic.rrd"
    if not RrdReader(str(rrd)).blueprints():
        sys.exit(f"{rrd}: no blueprint")
    rows = list(csv.DictReader(open(out / "dynamic.csv")))
    suffix = "_wrap" if "from_statics_wrap_deg" in rows[0] else ""
    for entity, key in [
        ("/plots/orientation/from_statics", f"from_statics{suffix}_deg"),
        ("/plots/orientation/parasitic_sim", f"parasitic_sim{suffix}_deg"),
        ("/plots/ee/loop/psi", "loop_psi_deg"),
        ("/plots/ee/loop/psi_cmd", "loop_psi_cmd_deg"),
        ("/plots/tension/C1", "t1"),
    ]:
        check(f"spatial dynamic {entity}", by_row(rrd, entity, rows),
              {k: float(r[key]) for k, r in enumerate(rows)})


def main() -> None:
    if sys.argv[1] == "--spatial-dynamic":
        spatial_dynamic(Path(sys.argv[2]))
        return
    out, shown = Path(sys.argv[1]), float(sys.argv[2])
    rows = list(csv.DictReader(open(out / "results.csv")))
    rrd = out / "recording.rrd"
    if not RrdReader(str(rrd)).blueprints():
        sys.exit(f"{rrd}: no blueprint")
    at = [r for r in rows if float(r["delta_t"]) == shown]
    def column(rs, key):
        return {k: float(r[key]) for k, r in enumerate(rs) if r[key] != ""}
    check("plots/theta/sim", series(rrd, "/plots/theta/sim", "path"), column(at, "theta_sim_deg"))
    check("plots/theta/approach1", series(rrd, "/plots/theta/approach1", "path"),
          column(at, "theta1_deg"))
    check("plots/theta/approach2", series(rrd, "/plots/theta/approach2", "path"),
          column(at, "theta2_deg"))
    check("plots/theta/approach1_wrap", series(rrd, "/plots/theta/approach1_wrap", "path"),
          column(at, "theta1_wrap_deg"))
    for entity, label in [
        ("/plots/theta/sim", "θ simulated [°]"),
        ("/plots/theta/approach1", "θ Approach 1 [°]"),
        ("/plots/theta/approach2", "θ Approach 2 [°]"),
        ("/plots/theta/approach1_wrap", "θ drum model (wrap) [°]"),
    ]:
        if series_name(rrd, entity, "path") != label:
            sys.exit(f"{rrd} {entity}: named {series_name(rrd, entity, 'path')!r}, not {label!r}")
    for d in sorted({float(r["delta_t"]) for r in rows} - {0.0}):
        name = ("dt%g" % d).replace(".", "_")
        label = "θp1, δt = %g N [°]" % d
        if series_name(rrd, f"/plots/thetap/approach1/{name}", "path") != label:
            sys.exit(f"{rrd} /plots/thetap/approach1/{name}: not named {label!r}")
        at_d = [r for r in rows if float(r["delta_t"]) == d]
        check(f"plots/thetap/approach1/{name}",
              series(rrd, f"/plots/thetap/approach1/{name}", "path"), column(at_d, "thetap1_deg"))
        check(f"plots/thetap/approach1_wrap/{name}",
              series(rrd, f"/plots/thetap/approach1_wrap/{name}", "path"),
              column(at_d, "thetap1_wrap_deg"))
    dyn = out / "dynamic.rrd"
    drows = list(csv.DictReader(open(out / "dynamic.csv")))
    check("dynamic plots/theta/sim", by_row(dyn, "/plots/theta/sim", drows),
          {k: float(r["theta_deg"]) for k, r in enumerate(drows)})


if __name__ == "__main__":
    main()
