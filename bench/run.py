#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Benchmark runner: times whole rmiq commands and their stages over the built-in meshes
and ../shared/meshes (skipped when absent). Median of several runs, peak memory per run
(from wait4's rusage), written as JSON and a Markdown table.

  python3 bench/run.py [--runs 5] [--rmiq build/cli/rmiq] [--only NAME ...] [--jobs JOB ...]

A job is a command template (JOBS below); the remesh jobs run only when named, e.g.
  python3 bench/run.py --runs 3 --only rocker-arm botijo igea --jobs remesh-0.05 remesh-0.2 In a template
{mesh} is the input mesh, {work} a scratch folder, {rmiq} the binary. Each job that writes a
--report gets its per-stage times from the report's `stages` list.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared" / "meshes"
BUILTIN = ["sphere", "torus", "genus3", "cube", "disk", "cylinder", "random-sphere"]

# name -> (setup commands run once, timed command). Setup output is not timed.
JOBS = {
    "read+validate": ([], "{rmiq} info {mesh} --report {work}/report.json -q"),
    "check-quads": (["{rmiq} tri2quad {mesh} -o {work}/quads.obj"],
                    "{rmiq} check {work}/quads.obj --ref {mesh} --report {work}/report.json -q --samples 20000"),
    # Stage 3 alone (issue: the relaxed solve of the ROCKERARM-size mesh under 1 s).
    "param-relaxed": ([], "{rmiq} param {mesh} -o {work}/map.obj --edge-rel 0.05 --report {work}/report.json -q"),
}
# End to end at every size of the reliability table (issue 7: rocker-arm, botijo, igea).
for _size in ("0.01", "0.025", "0.05", "0.1", "0.2"):
    JOBS[f"remesh-{_size}"] = ([], "{rmiq} remesh {mesh} -o {work}/out.obj --edge-rel " + _size +
                               " --time-limit 10 --report {work}/report.json -q")
JOBS["remesh-layout"] = ([], "{rmiq} remesh {mesh} -o {work}/out.obj --layout --time-limit 10 "
                         "--report {work}/report.json -q")
DEFAULT_JOBS = ["read+validate", "check-quads"]


def run_once(cmd):
    """Runs cmd, returns (seconds, peak_rss_mb, returncode)."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, shell=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    seconds = time.perf_counter() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)
    return seconds, usage.ru_maxrss / 1024.0, proc.returncode


def mesh_size(path):
    vertices = faces = 0
    try:
        out = subprocess.run([str(ARGS.rmiq), "info", str(path), "--json"], capture_output=True, text=True)
        info = json.loads(out.stdout)["input"]
        vertices, faces = info["vertices"], info["faces"]
    except (ValueError, KeyError):
        pass
    return vertices, faces


def main():
    rows = []
    with tempfile.TemporaryDirectory(prefix="rmiq-bench-") as tmp:
        work = Path(tmp)
        meshes = []
        for name in BUILTIN:
            path = work / f"{name}.obj"
            subprocess.run([str(ARGS.rmiq), "example", name, "-o", str(path), "-q"], check=True)
            meshes.append((name, path))
        if SHARED.is_dir():
            meshes += [(p.stem, p) for p in sorted(SHARED.iterdir()) if p.suffix in (".obj", ".off")]
        else:
            print(f"[bench] {SHARED} absent: built-in meshes only", file=sys.stderr)
        if ARGS.only:
            meshes = [m for m in meshes if m[0] in ARGS.only]
        for name, path in meshes:
            vertices, faces = mesh_size(path)
            for job in ARGS.jobs:
                setup, timed = JOBS[job]
                fmt = dict(rmiq=ARGS.rmiq, mesh=path, work=work)
                for s in setup:
                    subprocess.run(s.format(**fmt), shell=True, check=True, stdout=subprocess.DEVNULL)
                times, mems, stages, rc = [], [], {}, 0
                for _ in range(ARGS.runs):
                    report = work / "report.json"
                    report.unlink(missing_ok=True)
                    s, mb, rc = run_once(timed.format(**fmt))
                    times.append(s)
                    mems.append(mb)
                    if report.exists():
                        for st in json.loads(report.read_text()).get("stages", []):
                            stages.setdefault(st["name"], []).append(st["seconds"])
                row = {"mesh": name, "vertices": vertices, "faces": faces, "job": job, "runs": ARGS.runs,
                       "exit_code": rc, "median_s": statistics.median(times), "min_s": min(times),
                       "peak_rss_mb": max(mems),
                       "stages": {k: statistics.median(v) for k, v in stages.items()}}
                rows.append(row)
                print(f"[bench] {name:16s} {job:14s} {row['median_s']:8.3f} s {row['peak_rss_mb']:7.0f} MB"
                      f"  rc={rc}", file=sys.stderr)
    out = Path(ARGS.out)
    out.mkdir(parents=True, exist_ok=True)
    meta = {"date": time.strftime("%Y-%m-%d %H:%M:%S"), "cpus": os.cpu_count(), "runs": ARGS.runs,
            "rmiq": str(ARGS.rmiq)}
    (out / "bench.json").write_text(json.dumps({"meta": meta, "results": rows}, indent=2) + "\n")
    lines = [f"# rmiq benchmark ({meta['date']}, {meta['cpus']} cpus, median of {ARGS.runs})", "",
             "| mesh | #V | #F | job | median s | peak MB | rc | stages (median s) |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        st = ", ".join(f"{k} {v:.3f}" for k, v in r["stages"].items())
        lines.append(f"| {r['mesh']} | {r['vertices']} | {r['faces']} | {r['job']} | {r['median_s']:.3f} | "
                     f"{r['peak_rss_mb']:.0f} | {r['exit_code']} | {st} |")
    (out / "bench.md").write_text("\n".join(lines) + "\n")
    print(f"[bench] wrote {out}/bench.json and {out}/bench.md", file=sys.stderr)
    return 0 if all(r["exit_code"] == 0 for r in rows) else 1


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--rmiq", type=Path, default=ROOT / "build" / "cli" / "rmiq")
    parser.add_argument("--out", default=str(ROOT / "bench" / "results"))
    parser.add_argument("--only", nargs="*", help="mesh names to run (default: all)")
    parser.add_argument("--jobs", nargs="*", default=DEFAULT_JOBS, choices=list(JOBS),
                        help="default: " + " ".join(DEFAULT_JOBS) + "; also param-relaxed, remesh-SIZE, remesh-layout")
    ARGS = parser.parse_args()
    sys.exit(main())
