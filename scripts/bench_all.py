"""Regenerates every measured table of docs/ (run by ./scripts/bench-all).

Each table lives in a docs page between two markers,

    <!-- bench-all NAME: begin -->
    ...
    <!-- bench-all NAME: end -->

and is replaced whole by its section's run: a provenance line (the command,
the commit, the date, the machine's cores and its load average before and
after the run) and the table the commands wrote. Nothing between the markers
is written by hand; the prose around them is. Benchmarks (Google Benchmark)
become a table of their rows with wall and CPU time and every counter.

Usage: ./scripts/bench-all [--list] [--dry-run] [NAME ...]   (no NAME: all)
"""
import argparse
import json
import os
import re
import shlex
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.environ.get("BF_BUILD", os.path.join(ROOT, "build"))
BIN = os.path.join(BUILD, "bin")


def bench(program, *flags):
    """A Google Benchmark command writing JSON to {json}."""
    return ["OMP_WAIT_POLICY=passive", os.path.join("build", "bin", program)] + list(flags) + [
        "--benchmark_out={json}", "--benchmark_out_format=json"]


# name: (page, commands, result, what). Commands are argument lists run from
# the repository root ({out}: a scratch folder of the section; {json}: the
# benchmark's JSON); result is the Markdown file the last command wrote, or
# "json" for a benchmark, or a function of the scratch folder.
QUALITY_VARIANTS = [
    ("Region (default), Attenuation 4", []),
    ("ForceModel = Signed distance", ["--set", "ForceModel=Signed distance (Shi and Yu)"]),
    ("ForceModel = Log-gradient", ["--set", "ForceModel=Log-gradient (Fattal)", "--set", "DrivingStrength=4"]),
    ("ForceModel = Gradient, Attenuation 4", ["--set", "ForceModel=Gradient (source paper)", "--set", "Attenuation=4"]),
    ("Attenuation 0 with Region", ["--set", "Attenuation=0"]),
    ("SeedShape = Circle", ["--seed-set", "SeedShape=Circle"]),
]


def remedies_table(out):
    """One row per variant: how many targets meet every goal, which do not."""
    lines = ["| variant | `./scripts/bench-quality --presets default` plus | targets meeting every goal "
             "| the others (what they missed) |", "|---|---|---|---|"]
    for k, (label, flags) in enumerate(QUALITY_VARIANTS):
        with open(os.path.join(out, "v%d" % k, "quality.json")) as f:
            rows = json.load(f)
        met = [r for r in rows if not r.get("failed") and not r["goals_missed"]]
        others = ["%s (%s)" % (r["target"], "failed" if r.get("failed") else
                               ", ".join(r["goals_missed"])) for r in rows if r not in met]
        lines.append("| %s | %s | %d of %d | %s |" % (
            label, " ".join("`%s`" % f if f.startswith("--") else f for f in flags) or "-",
            len(met), len(rows), "; ".join(others) or "-"))
    return "\n".join(lines) + "\n"


def remedies_commands():
    return [["./scripts/bench-quality", "--presets", "default", "--out", "{out}/v%d" % k] + flags
            for k, (_, flags) in enumerate(QUALITY_VARIANTS)]


SECTIONS = {
    "quality": ("docs/validation.md",
                [["./scripts/bench-quality", "--foam", "6,12", "--text", "Hi,BUBBLE",
                  "--plot", "Data/Gallery/quality_iou.png", "--out", "{out}"]],
                "{out}/quality.md", "2D target suite: one bubble (defaults, paper preset), foams, words"),
    "foam-growth": ("docs/foams.md",
                    [["./scripts/bench-quality", "--presets", "none", "--foam", "8,12",
                      "--foam-scale", "0.6", "--out", "{out}"]],
                    "{out}/quality.md", "foams grown back from SeedScale 0.6"),
    "remedies": ("docs/validation.md", remedies_commands(), remedies_table,
                 "the remedies of the method, each a property of the flow or the seed"),
    "tracking": ("docs/moving-targets.md",
                 [["./scripts/bench-quality", "--tracking", "--foam", "6,12", "--out", "{out}"]],
                 "{out}/tracking.md", "moving targets: IoU during the motion, centroid lag"),
    "quality3d": ("docs/validation.md",
                  [["./scripts/bench-quality", "--3d", "--out", "{out}"]],
                  "{out}/quality3d.md", "3D target suite"),
    "quality3d-foam": ("docs/foams.md",
                       [["./scripts/bench-quality", "--3d", "--foam", "12", "--presets", "default",
                         "--out", "{out}"]],
                       "{out}/quality3d_foam.md", "connected 3D bubbles on the 3D target suite"),
    "unseen3d-foam": ("docs/foams.md",
                      [["./scripts/bench-quality", "--3d", "--unseen", "--foam", "12", "--presets", "default",
                        "--out", "{out}"]],
                      "{out}/quality3d_foam_unseen.md", "connected 3D bubbles on 3D shapes not in the repository"),
    "unseen3d": ("docs/validation.md",
                 [["./scripts/bench-quality", "--3d", "--unseen", "--presets", "default",
                   "--out", "{out}"]],
                 "{out}/quality3d_unseen.md", "3D shapes not in the repository"),
    "bench-field": ("docs/benchmarks.md",
                    [bench("BenchDriverField", "--benchmark_min_time=0.2",
                           "--benchmark_repetitions=3", "--benchmark_report_aggregates_only=true")],
                    "json", "2D driver field: the core, OpenCV and VTK"),
    "bench-field-filter": ("docs/benchmarks.md",
                           [bench("BenchDriverFieldFilter", "--benchmark_min_time=0.2",
                                  "--benchmark_repetitions=3",
                                  "--benchmark_report_aggregates_only=true")],
                           "json", "2D driver field: the core against the VTK filter's Update"),
    "bench-field-pvpython": ("docs/benchmarks.md",
                             [["pvpython", "scripts/bench_driver_field_pvpython.py",
                               "--json", "{out}/pvpython.json", "--markdown", "{out}/pvpython.md"]],
                             "{out}/pvpython.md", "2D driver field through a ParaView proxy"),
    "bench-flow": ("docs/benchmarks.md",
                   [bench("BenchBubbleFlow", "--benchmark_min_time=0.2")],
                   "json", "one 2D bubble"),
    "bench-foam": ("docs/benchmarks.md",
                   [bench("BenchFoam", "--benchmark_min_time=0.2")],
                   "json", "2D foams"),
    "bench-foam-moving": ("docs/benchmarks.md",
                          [bench("BenchFoamMoving", "--benchmark_min_time=2")],
                          "json", "a 2D foam on a still and on a moving target"),
    "bench-surface": ("docs/benchmarks.md",
                      [bench("BenchSurfaceFlow", "--benchmark_min_time=0.2")],
                      "json", "3D bubbles"),
    "bench-foam3d": ("docs/benchmarks.md",
                     [bench("BenchFoam3D", "--benchmark_min_time=0.2")],
                     "json", "3D foams"),
    "bench-foam3d-target": ("docs/benchmarks.md",
                            [bench("BenchFoamOnTarget3D")],
                            "json", "connected 3D bubbles taking a target"),
    "bench-field3d": ("docs/benchmarks.md",
                      [bench("BenchDriverField3D", "--benchmark_min_time=0.5")],
                      "json", "3D driver field"),
    "bench-topology": ("docs/benchmarks.md",
                       [bench("BenchMaskTopology", "--benchmark_min_time=0.2")],
                       "json", "genus of a 3D mask"),
}


def load_average():
    with open("/proc/loadavg") as f:
        return float(f.read().split()[0])


def commit():
    def git(*a):
        return subprocess.run(["git"] + list(a), cwd=ROOT, stdout=subprocess.PIPE,
                              stderr=subprocess.DEVNULL, universal_newlines=True).stdout.strip()
    rev = git("rev-parse", "--short", "HEAD") or "unknown"
    # bench-all's own outputs (the pages and the plot it writes) do not make
    # the measured code dirty: only changes elsewhere are reported
    dirty = git("status", "--porcelain", "--untracked-files=no", "--", ".", ":!docs", ":!Data/Gallery")
    return rev + (" with uncommitted changes" if dirty else "")


def fmt_time(ns, unit):
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[unit]
    ms = ns * scale
    return "%.3g" % ms if ms < 100 else "%.0f" % ms


def fmt_counter(v):
    if abs(v) >= 1e5:
        return "%.3g M" % (v / 1e6) if abs(v) >= 1e6 else "%.0f" % v
    return "%.3g" % v


def benchmark_table(path):
    """Google Benchmark's JSON as a Markdown table: one row per benchmark
    (the median of repetitions where there are several), wall and CPU time
    in ms and every user counter (rates per second where it is one)."""
    with open(path) as f:
        data = json.load(f)
    rows = data.get("benchmarks", [])
    if any(r.get("aggregate_name") == "median" for r in rows):
        rows = [r for r in rows if r.get("aggregate_name") == "median"]
    else:
        # no repetitions: the runs themselves (not a complexity fit's BigO
        # and RMS rows, which would otherwise leave the table empty)
        rows = [r for r in rows if r.get("run_type") != "aggregate"]
    skip = {"name", "run_name", "run_type", "repetitions", "repetition_index", "threads",
            "iterations", "real_time", "cpu_time", "time_unit", "family_index",
            "per_family_instance_index", "aggregate_name", "aggregate_unit", "label",
            "error_occurred", "error_message", "big_o", "rms"}
    counters = []
    for r in rows:
        for k in r:
            if k not in skip and k not in counters and isinstance(r[k], (int, float)):
                counters.append(k)
    head = ["benchmark", "wall ms", "CPU ms"] + counters
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        if r.get("error_occurred"):
            lines.append("| %s | error: %s |" % (r["name"], r.get("error_message", "")) +
                         " |" * (len(head) - 2))
            continue
        if "real_time" not in r:
            continue
        cells = [r.get("run_name", r["name"]).replace("|", "/"),
                 fmt_time(r["real_time"], r["time_unit"]), fmt_time(r["cpu_time"], r["time_unit"])]
        cells += [fmt_counter(r[c]) if c in r else "-" for c in counters]
        lines.append("| " + " | ".join(cells) + " |")
    ctx = data.get("context", {})
    note = "%s CPUs at %s MHz reported by the benchmark library" % (
        ctx.get("num_cpus", "?"), ctx.get("mhz_per_cpu", "?"))
    return "\n".join(lines) + "\n\n(" + note + ".)\n"


def run_section(name, dry_run=False):
    page, commands, result, what = SECTIONS[name]
    out = tempfile.mkdtemp(prefix="bench-all-%s-" % name, dir=os.path.join(ROOT, "out")
                           if os.path.isdir(os.path.join(ROOT, "out")) else None)
    json_path = os.path.join(out, "benchmark.json")
    shown = []
    load0 = load_average()
    start = time.time()
    for cmd in commands:
        argv = [a.format(out=out, json=json_path) for a in cmd]
        env = dict(os.environ)
        while argv and re.match(r"^[A-Z_]+=", argv[0]):
            k, v = argv.pop(0).split("=", 1)
            env[k] = v
        text = " ".join(shlex.quote(a) for a in cmd if not a.startswith("--benchmark_out"))
        shown.append(text.replace("{out}", "OUT"))
        print("[bench-all] %s: %s" % (name, text.replace("{out}", out)), flush=True)
        if dry_run:
            continue
        if argv[0].startswith("build/"):
            argv[0] = os.path.join(BUILD, argv[0][len("build/"):])
        proc = subprocess.run(argv, cwd=ROOT, env=env)
        if proc.returncode != 0:
            raise RuntimeError("%s: %s exited with status %d" % (name, argv[0], proc.returncode))
    if dry_run:
        return None
    seconds = time.time() - start
    load1 = load_average()
    if result == "json":
        table = benchmark_table(json_path)
    elif callable(result):
        table = result(out)
    else:
        with open(result.format(out=out)) as f:
            table = f.read()
    head = ("Measured by `./scripts/bench-all %s` (%s) at commit %s on %s, %d cores, "
            "load average %.2f before and %.2f after, %.0f s.\n"
            % (name, "; ".join("`%s`" % s for s in shown), commit(),
               time.strftime("%Y-%m-%d"), os.cpu_count(), load0, load1, seconds))
    splice(page, name, head + "\n" + table.rstrip() + "\n")
    return page


def splice(page, name, text):
    path = os.path.join(ROOT, page)
    with open(path) as f:
        doc = f.read()
    begin = "<!-- bench-all %s: begin -->" % name
    end = "<!-- bench-all %s: end -->" % name
    i, j = doc.find(begin), doc.find(end)
    if i < 0 or j < i:
        raise RuntimeError("%s has no %s ... %s block" % (page, begin, end))
    doc = doc[:i + len(begin)] + "\n" + text + doc[j:]
    with open(path, "w") as f:
        f.write(doc)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("names", nargs="*", help="sections to run (default: all)")
    ap.add_argument("--list", action="store_true", help="list the sections and exit")
    ap.add_argument("--dry-run", action="store_true", help="print the commands only")
    args = ap.parse_args(argv)
    if args.list:
        for name, (page, _, _, what) in SECTIONS.items():
            print("%-22s %-24s %s" % (name, page, what))
        return 0
    unknown = [n for n in args.names if n not in SECTIONS]
    if unknown:
        sys.stderr.write("bench-all: no section %s (./scripts/bench-all --list)\n"
                         % ", ".join(unknown))
        return 2
    os.makedirs(os.path.join(ROOT, "out"), exist_ok=True)
    failed = []
    for name in args.names or list(SECTIONS):
        try:
            page = run_section(name, args.dry_run)
            if page:
                print("[bench-all] %s: table written into %s" % (name, page), flush=True)
        except Exception as e:  # one section's failure does not lose the others
            sys.stderr.write("bench-all: %s\n" % e)
            failed.append(name)
    if failed:
        sys.stderr.write("bench-all: failed: %s\n" % ", ".join(failed))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
