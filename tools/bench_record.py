#!/usr/bin/env python3
"""The benchmark record (`tools/bench all`): one table of every benchmark, and a dated row per
benchmark appended to tests/bench/history.csv, so a slowdown is seen the day it lands.

Usage: tools/bench_record.py [--ref OLD_BINARY] [--no-pysph] [--reps N] [--no-history]

Each benchmark runs build/gransph (and, with --ref, an older build of it, alternately, run by
run) N times (default 3) and keeps the median; the ratio is reference time / gransph time in
this same run (above 1: gransph is faster):

  rings     the full-resolution rings, 17,592 particles, 1,000 steps, at 1 and 2 threads; the
            reference is PySPH 1.0b1's rings.py serial and --openmp (Debian's python3-pysph),
            and the old build with --ref
  plate     SS-9402, 280 particles, to 1 us (2 threads)
  cylinder  SiC 15 deg sector at 50 um, 5,955 particles, to 15 us (2 threads)
  column    the powder column (600 particles, 2,000 steps, 2 threads): the laws' share of a
            granular run (tools/bench point gives the laws' updates/s)
  loaded    the rings, 300 steps, 2 threads and the default count (chosen by timing the steps)
            beside one CPU-bound process, each against 1 thread beside it (the ratio is t1 / t:
            at least 1 means no collapse under load)

Columns: particle-steps/s, wall time, the ratio and its reference, peak memory (MB) and the
laws' share of the step (summary.json's material_update_wall_time_s / step_loop_wall_time_s).
Nothing else should run beside it: helpers' jobs and builds make the figures meaningless.
"""
import argparse
import csv
import datetime
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
HISTORY = os.path.join(ROOT, "tests", "bench", "history.csv")
PYSPH_RINGS = "/usr/lib/python3/dist-packages/pysph/examples/solid_mech/rings.py"
FIELDS = ["date", "commit", "benchmark", "threads", "particles", "steps", "wall_s", "particle_steps_per_s",
          "reference", "ratio", "peak_memory_mb", "laws_share"]


def clean_env(**extra):
    env = {k: v for k, v in os.environ.items() if k not in ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT", "OMP_NUM_THREADS")}
    env.update(extra)
    return env


def gransph_run(binary, case, sets, threads, out, env=None):
    """Run a case; (wall seconds of the command, summary.json). threads 0: the program's default
    (the count chosen by timing the steps)."""
    cmd = [binary, "run", os.path.join(ROOT, case), "--no-frames", "--force", "--out", out]
    if threads:
        cmd += ["--threads", str(threads)]
    for s in sets:
        cmd += ["--set", s]
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env or clean_env())
    wall = time.perf_counter() - t0
    with open(os.path.join(out, "summary.json")) as f:
        return wall, json.load(f)


def pysph_rings(openmp):
    args = ["/usr/bin/python3", PYSPH_RINGS, "--tf", "1e-5", "--disable-output"] + (["--openmp"] if openmp else [])
    env = clean_env(OMP_NUM_THREADS="2") if openmp else clean_env()
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        subprocess.run(args, check=True, cwd=d, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
        return time.perf_counter() - t0


def commit():
    try:
        return subprocess.run(["git", "-C", ROOT, "describe", "--always", "--dirty", "--abbrev=12"], check=True,
                              capture_output=True, text=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def row(name, threads, s, wall, reference, ratio):
    loop = s.get("step_loop_wall_time_s") or float("nan")
    return {"benchmark": name, "threads": threads, "particles": s["particles"], "steps": s["steps"],
            "wall_s": wall, "particle_steps_per_s": s["particle_steps_per_second"], "reference": reference,
            "ratio": ratio, "peak_memory_mb": s["peak_memory_bytes"] / 1e6,
            "laws_share": s["material_update_wall_time_s"] / loop}


def median_pair(reps, run_new, run_ref):
    """Alternate the two, run by run; the median of each."""
    new, ref = [], []
    for _ in range(reps):
        new.append(run_new())
        if run_ref:
            ref.append(run_ref())
    pick = lambda runs: sorted(runs, key=lambda r: r[0])[len(runs) // 2]  # noqa: E731
    return pick(new), (pick(ref) if ref else None)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ref", help="an older gransph binary to pair every benchmark with")
    ap.add_argument("--no-pysph", action="store_true", help="skip PySPH (the rings' reference)")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--no-history", action="store_true", help="do not append to tests/bench/history.csv")
    a = ap.parse_args(argv)
    new_bin = os.path.join(ROOT, "build", "gransph")
    rows = []
    tmp = tempfile.mkdtemp(prefix="gransph_bench_")

    def paired(name, case, sets, threads):
        run_new = lambda: gransph_run(new_bin, case, sets, threads, os.path.join(tmp, "new"))  # noqa: E731
        run_ref = (lambda: gransph_run(a.ref, case, sets, threads, os.path.join(tmp, "ref"))) if a.ref else None
        (w, s), ref = median_pair(a.reps, run_new, run_ref)
        return w, s, ref

    rings = ("cases/verification/rings.toml", ["simulation.end_time=1e-5"])
    for threads in (1, 2):
        w, s, ref = paired("rings", *rings, threads)
        if ref:
            rows.append(row("rings", threads, s, w, "old build " + os.path.basename(a.ref), ref[0] / w))
        if not a.no_pysph and os.path.exists(PYSPH_RINGS):
            p = statistics.median(pysph_rings(threads == 2) for _ in range(a.reps))
            rows.append(row("rings", threads, s, w, "PySPH 1.0b1 " + ("--openmp" if threads == 2 else "serial"),
                            p / w))
        if not ref and (a.no_pysph or not os.path.exists(PYSPH_RINGS)):
            rows.append(row("rings", threads, s, w, "-", float("nan")))
    for name, case, sets in (("plate", "cases/plate_impact/ss9402.toml", ["simulation.end_time=1e-6"]),
                             ("cylinder", "cases/cylinder_collapse/sic.toml", ["simulation.end_time=1.5e-5"]),
                             ("column", "cases/verification/powder_column.toml", ["simulation.max_steps=2000"])):
        w, s, ref = paired(name, case, sets, 2)
        rows.append(row(name, 2, s, w, ("old build " + os.path.basename(a.ref)) if ref else "-",
                        ref[0] / w if ref else float("nan")))
    busy = subprocess.Popen(["bash", "-c", "while :; do :; done"])
    try:
        loaded = ("cases/verification/rings.toml", ["simulation.max_steps=300"])
        w1, _, _ = paired("loaded", *loaded, 1)
        w2, s2, _ = paired("loaded", *loaded, 2)
        wd, sd, _ = paired("loaded", *loaded, 0)
    finally:
        busy.kill()
    rows.append(row("loaded", 2, s2, w2, "1 thread beside the same busy process", w1 / w2))
    rows.append(row("loaded", "default", sd, wd, "1 thread beside the same busy process", w1 / wd))

    today, rev = datetime.date.today().isoformat(), commit()
    print(f"gransph benchmark record, {today}, commit {rev}, {a.reps} runs each (medians)\n")
    print("| benchmark | threads | particles | steps | wall (s) | particle-steps/s | ratio | reference | "
          "peak memory (MB) | laws' share |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        ratio = "-" if r["ratio"] != r["ratio"] else f"{r['ratio']:.2f}x"
        print(f"| {r['benchmark']} | {r['threads']} | {r['particles']} | {r['steps']} | {r['wall_s']:.2f} | "
              f"{r['particle_steps_per_s']:.3g} | {ratio} | {r['reference']} | {r['peak_memory_mb']:.0f} | "
              f"{100 * r['laws_share']:.0f}% |")
    if not a.no_history:
        new_file = not os.path.exists(HISTORY)
        with open(HISTORY, "a", newline="") as f:
            w = csv.DictWriter(f, fieldnames=FIELDS)
            if new_file:
                w.writeheader()
            for r in rows:
                w.writerow({**r, "date": today, "commit": rev, "wall_s": f"{r['wall_s']:.3f}",
                            "particle_steps_per_s": f"{r['particle_steps_per_s']:.4g}",
                            "ratio": "" if r["ratio"] != r["ratio"] else f"{r['ratio']:.3f}",
                            "peak_memory_mb": f"{r['peak_memory_mb']:.1f}", "laws_share": f"{r['laws_share']:.3f}"})
        print(f"\nappended {len(rows)} rows to {os.path.relpath(HISTORY, ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
