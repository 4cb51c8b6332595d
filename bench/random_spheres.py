#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The paper's Fig. 7 experiment over many seeds: the 254-vertex sphere with every vertex moved
to a random point of the unit cube, remeshed by `rmiq remesh`, the quads placed on and checked
against the sphere the random positions came from (`--inspect-on`). One run per seed, one at a
time; prints a Markdown table (seed, cones, valid, quads, irregular vertices, seconds).

  python3 bench/random_spheres.py [--rmiq build/cli/rmiq] [--seeds 20] [--first 1]
                                  [--edge-rel 0.05] [--time-limit 10] [--timeout 150]
                                  [--json out.json] [--keep DIR]

Sharp edges are off (--no-features): 88-92 % of the random sphere's edges have a dihedral
angle above the 35 degree feature angle, and the paper's experiment has no features. The
field's cones are kept as they are (--dipole-edges 0): the experiment is about many cones
(paper: 194), and the remesher's default cancels the opposite pairs of a noisy field.
`seconds` is the wall clock of the remesh command (`timeout` kills it at --timeout).
"""
import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def run_seed(args, work, seed):
    rs, sphere = work / f"rs{seed}.obj", work / "sphere.obj"
    quads, report = work / f"quads{seed}.obj", work / f"report{seed}.json"
    subprocess.run([args.rmiq, "example", "random-sphere", "--seed", str(seed), "-o", str(rs),
                    "--sphere-out", str(sphere), "-q"], check=True)
    cmd = ["timeout", str(args.timeout), args.rmiq, "remesh", str(rs), "-o", str(quads),
           "--edge-rel", str(args.edge_rel), "--time-limit", str(args.time_limit),
           "--no-features", "--dipole-edges", "0", "--inspect-on", str(sphere), "--report",
           str(report), "-q"]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    seconds = time.perf_counter() - t0
    row = {"seed": seed, "seconds": round(seconds, 1), "exit": proc.returncode, "valid": False}
    if proc.returncode == 124:
        row["reason"] = f"killed after {args.timeout} s"
        return row
    if not report.exists():
        row["reason"] = (proc.stderr.strip().splitlines() or ["no report"])[-1]
        return row
    j = json.loads(report.read_text())
    q = j.get("quad_mesh", {})
    row.update({
        "valid": bool(j.get("valid")),
        "map_valid": bool(j.get("map", {}).get("valid")),
        "cones": j.get("cones"),
        "split_cones": j.get("split_cones"),
        "quads": q.get("quads"),
        "irregular": q.get("irregular_vertices"),
        "sj_min": q.get("sj_min"),
        "scale": j.get("size", {}).get("scale"),
        "attempts": j.get("extract", {}).get("attempts"),
        "folded_before_untangling": j.get("folded_before_untangling"),
        "on_sphere": bool(j.get("on_inspection_surface")),
    })
    if not row["valid"]:
        row["reason"] = j.get("reason", "")
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rmiq", default=str(ROOT / "build" / "cli" / "rmiq"))
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--first", type=int, default=1)
    ap.add_argument("--edge-rel", type=float, default=0.05)
    ap.add_argument("--time-limit", type=float, default=10)
    ap.add_argument("--timeout", type=int, default=150)
    ap.add_argument("--json", help="also write the rows as JSON")
    ap.add_argument("--keep", help="keep the meshes, quads and reports in this folder")
    args = ap.parse_args()
    if not Path(args.rmiq).exists():
        sys.exit(f"random_spheres.py: no rmiq binary at {args.rmiq} (--rmiq)")

    tmp = None
    if args.keep:
        work = Path(args.keep)
        work.mkdir(parents=True, exist_ok=True)
    else:
        tmp = tempfile.TemporaryDirectory(prefix="rmiq-random-spheres-")
        work = Path(tmp.name)
    rows = []
    print(f"rmiq remesh randomSphere(seed) --edge-rel {args.edge_rel} --time-limit {args.time_limit} "
          f"--no-features --dipole-edges 0 --inspect-on sphere (timeout {args.timeout} s)\n")
    print("| seed | cones | split | valid | quads | irregular vertices | SJ min | scale | attempts | seconds |")
    print("|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|")
    for seed in range(args.first, args.first + args.seeds):
        r = run_seed(args, work, seed)
        rows.append(r)

        def cell(key, fmt="{}"):
            return fmt.format(r[key]) if r.get(key) is not None else "-"
        valid = "yes" if r["valid"] else "NO: " + r.get("reason", "")[:60]
        print(f"| {seed} | {cell('cones')} | {cell('split_cones')} | {valid} | {cell('quads')} | "
              f"{cell('irregular')} | {cell('sj_min', '{:.3f}')} | {cell('scale', '{:.3g}')} | "
              f"{cell('attempts')} | {r['seconds']:.1f} |", flush=True)
    ok = [r for r in rows if r["valid"]]
    cones = [r["cones"] for r in rows if r.get("cones") is not None]
    secs = [r["seconds"] for r in rows]
    print(f"\n{len(ok)} of {len(rows)} valid; cones {min(cones) if cones else '-'}-"
          f"{max(cones) if cones else '-'} (mean {statistics.mean(cones):.1f}); seconds median "
          f"{statistics.median(secs):.1f}, max {max(secs):.1f}" if cones else
          f"\n{len(ok)} of {len(rows)} valid")
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=2) + "\n")
    if tmp:
        tmp.cleanup()
    return 0 if len(ok) == len(rows) else 1


if __name__ == "__main__":
    sys.exit(main())
