"""Python.MpiBatch: scripts/batch.py under mpiexec, run as README documents it.

    python3 test_mpi_batch.py --mpiexec MPIEXEC --pvbatch PVBATCH --plugin SO \
        --work DIR TARGET...

Runs `mpiexec -n N pvbatch scripts/batch.py TARGET... --out DIR` with 1 and
with 2 ranks, from a working directory of its own and with no extra
environment (only --allow-run-as-root --oversubscribe for root on a small
machine; BUBBLEFLOW_PLUGIN only when the plugin is not at the default place),
then checks:
  - exit status 0, one table row per target in input order;
  - the 2-rank table equals the 1-rank table value for value (wall times,
    ranks and process ids aside), and so do the written series and pictures
    byte for byte: a rank's local pipeline processed the whole image;
  - the split is the documented one (image k on rank k mod 2), ranks 0 and 1
    both worked, in two processes, and each target has exactly one "done"
    progress line, printed by its rank (running every target on every rank
    would give two), and one per-target metrics.json naming that rank;
  - a 0-byte image and a garbage image among good ones, both on rank 1: exit
    status 1, the reasons in the table, the good images done by rank 0 with
    the 1-rank values, and no hang (every run has a timeout);
  - pvbatch --symmetric is refused with its reason (exit status 2).
Run it on an X display (xvfb-run): batch.py renders final.png.
"""
import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
BATCH = os.path.join(ROOT, "scripts", "batch.py")
DEFAULT_PLUGIN = os.path.join(ROOT, "build", "lib", "paraview-5.11", "plugins", "BubbleFlow",
                              "BubbleFlow.so")
VALUE_FIELDS = ("index", "name", "target", "status", "error", "frames", "simulated_time", "iou",
                "hausdorff_px", "mean_distance_px", "area_error", "max_corner_gap_px",
                "corner_count")
DONE_LINE = re.compile(r"^\[bubbleflow\] rank (\d+): \[(\d+)/(\d+)\] (\S+) done:", re.M)
RUN_TIMEOUT_S = 90
failures = []


def check(cond, what):
    print(("ok:   " if cond else "FAIL: ") + what)
    sys.stdout.flush()
    if not cond:
        failures.append(what)
    return cond


def clean_environment(plugin):
    """The caller's environment, minus what an MPI process of its own would
    leave there (a pvpython driver is an MPI singleton; its variables would
    confuse the mpiexec it starts), plus the plugin only if not at its
    default place."""
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("OMPI_", "PMIX_", "OPAL_", "PRTE_"))}
    env.pop("BUBBLEFLOW_PLUGIN", None)
    env.pop("BUBBLEFLOW_BUILD", None)
    if os.path.realpath(plugin) != os.path.realpath(DEFAULT_PLUGIN):
        env["BUBBLEFLOW_PLUGIN"] = plugin
    return env


def run(args, ranks, images, out, cwd, env, pvbatch_options=()):
    """The documented command; returns (exit status or None on timeout, output, seconds)."""
    cmd = [args.mpiexec, "--allow-run-as-root", "--oversubscribe", "-n", str(ranks),
           args.pvbatch] + list(pvbatch_options) + [BATCH] + images + ["--out", out]
    print("running (in %s): %s" % (cwd, " ".join(cmd)))
    sys.stdout.flush()
    start = time.time()
    # A session of its own, so that a hang can be killed with every rank.
    p = subprocess.Popen(cmd, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         universal_newlines=True, start_new_session=True)
    try:
        text, _ = p.communicate(timeout=RUN_TIMEOUT_S)
        rc = p.returncode
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        text, _ = p.communicate()
        rc = None
    wall = time.time() - start
    sys.stdout.write(text)
    print("exit status %s after %.1f s" % (rc, wall))
    return rc, text, wall


def table(out):
    try:
        with open(os.path.join(out, "metrics.json")) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        check(False, "%s/metrics.json readable (%s)" % (out, e))
        return {"targets": []}


def read_bytes(path):
    try:
        with open(path, "rb") as f:
            return f.read()
    except OSError:
        return None


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("--mpiexec", required=True)
    ap.add_argument("--pvbatch", required=True)
    ap.add_argument("--plugin", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("targets", nargs="+")
    args = ap.parse_args(argv)
    sys.path.insert(0, os.path.join(os.path.dirname(HERE), "GUI"))
    from xdisplay import wait_for_display
    if not wait_for_display():
        return 1

    work = os.path.abspath(args.work)
    shutil.rmtree(work, ignore_errors=True)
    cwd = os.path.join(work, "cwd")
    os.makedirs(cwd)
    env = clean_environment(args.plugin)
    names = [os.path.splitext(os.path.basename(t))[0] for t in args.targets]

    results = {}
    for ranks in (1, 2):
        out = os.path.join(work, "ranks%d" % ranks)
        rc, text, wall = run(args, ranks, args.targets, out, cwd, env)
        check(rc == 0, "%d rank(s): exit status 0 (got %s) in %.1f s" % (ranks, rc, wall))
        t = table(out)
        rows = t["targets"]
        check([r.get("name") for r in rows] == names,
              "%d rank(s): one table row per target, in input order (%s)"
              % (ranks, " ".join(r.get("name", "?") for r in rows)))
        check(t.get("ranks") == ranks, "%d rank(s): the table says %s rank(s)" % (ranks, t.get("ranks")))
        check(all(r.get("status") == "done" for r in rows), "%d rank(s): every target done" % ranks)
        for f in ("metrics.csv", "metrics.md"):
            try:
                with open(os.path.join(out, f)) as fh:
                    n = sum(1 for line in fh if line.strip()) - (1 if f.endswith(".csv") else 2)
            except OSError:
                n = -1
            check(n == len(names), "%d rank(s): %s has %d row(s)" % (ranks, f, n))
        # Progress: exactly one "done" line per target, from the rank that has it.
        done = [(int(m.group(1)), m.group(4)) for m in DONE_LINE.finditer(text)]
        for k, name in enumerate(names):
            who = [r for r, n in done if n == name]
            check(who == [k % ranks], "%d rank(s): %s: one progress line, from rank %d (got ranks %s)"
                  % (ranks, name, k % ranks, who))
        # Each target's own metrics.json was written by the rank of its row.
        for k, r in enumerate(rows):
            try:
                with open(os.path.join(out, r["name"], "metrics.json")) as fh:
                    own = json.load(fh)
            except (OSError, ValueError, KeyError) as e:
                check(False, "%d rank(s): %s/metrics.json readable (%s)" % (ranks, r.get("name"), e))
                continue
            check(r.get("rank") == k % ranks and own.get("rank") == r.get("rank")
                  and own.get("pid") == r.get("pid"),
                  "%d rank(s): %s simulated by rank %s (pid %s), as its metrics.json says (rank %s, "
                  "pid %s)" % (ranks, r["name"], r.get("rank"), r.get("pid"), own.get("rank"),
                               own.get("pid")))
        results[ranks] = (out, rows, wall)

    out1, rows1, wall1 = results[1]
    out2, rows2, wall2 = results[2]
    print("wall time, %d targets: 1 rank %.1f s, 2 ranks %.1f s" % (len(names), wall1, wall2))
    for a, b in zip(rows1, rows2):
        diff = [f for f in VALUE_FIELDS if a.get(f) != b.get(f)]
        check(not diff, "%s: 2 ranks give the 1-rank values%s" % (a.get("name"), (
            " (differ: %s)" % ", ".join("%s %r vs %r" % (f, a.get(f), b.get(f)) for f in diff))
            if diff else " (IoU %r, Hausdorff %r px)" % (a.get("iou"), a.get("hausdorff_px"))))
        name = a.get("name")
        last = "bubble/bubble_0_%d.vtp" % ((a.get("frames") or 1) - 1)
        for f in ("final.png", "bubble.pvd", last):
            x = read_bytes(os.path.join(out1, name, f))
            check(x is not None and x == read_bytes(os.path.join(out2, name, f)),
                  "%s: %s identical on 1 and 2 ranks" % (name, f))
    check(sorted(set(r.get("rank") for r in rows2)) == [0, 1], "2 ranks: ranks 0 and 1 both simulated")
    pids = {}
    for r in rows2:
        pids.setdefault(r.get("rank"), set()).add(r.get("pid"))
    check(len(pids.get(0, ())) == 1 and len(pids.get(1, ())) == 1 and pids[0] != pids[1],
          "2 ranks: one process per rank, two processes (%s)" % pids)

    # Bad images on rank 1 (inputs 1 and 3), good ones on rank 0.
    open(os.path.join(cwd, "empty.png"), "w").close()
    with open(os.path.join(cwd, "garbage.png"), "wb") as f:
        f.write(bytes((i * 37 + 11) % 256 for i in range(4096)))
    good = args.targets[:2]
    images = [good[0], "empty.png", good[1], "garbage.png"]
    out = os.path.join(work, "bad")
    rc, text, wall = run(args, 2, images, out, cwd, env)
    check(rc == 1, "bad images: exit status 1 (got %s, %s), no hang"
          % (rc, "timed out" if rc is None else "%.1f s" % wall))
    rows = table(out)["targets"]
    check([r.get("name") for r in rows] == ["%s" % names[0], "empty", names[1], "garbage"],
          "bad images: one row per input, in order")
    if len(rows) == 4:
        check(rows[1].get("status") == "failed" and rows[1].get("rank") == 1
              and "is empty (0 bytes)" in (rows[1].get("error") or ""),
              "bad images: the empty image failed on rank 1: %s" % rows[1].get("error"))
        check(rows[3].get("status") == "failed" and rows[3].get("rank") == 1
              and "could not read" in (rows[3].get("error") or ""),
              "bad images: the garbage image failed on rank 1: %s" % rows[3].get("error"))
        for r, ref in ((rows[0], rows1[0]), (rows[2], rows1[1])):
            check(r.get("status") == "done" and r.get("rank") == 0
                  and all(r.get(f) == ref.get(f) for f in VALUE_FIELDS if f not in ("index",)),
                  "bad images: %s still done on rank 0 with the 1-rank values" % r.get("name"))
    check("FAILED empty.png: target image 'empty.png' is empty" in text,
          "bad images: the empty image is reported by name")

    # --symmetric (every rank runs the script) is refused with a clear reason.
    rc, text, wall = run(args, 2, good[:1], os.path.join(work, "symmetric"), cwd, env,
                         ["--symmetric"])
    check(rc == 2 and "run it without --symmetric" in text,
          "--symmetric: exit status 2 with the reason (got %s)" % rc)

    print("%s: %d failure(s)" % ("PASSED" if not failures else "FAILED", len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
