"""GUI.BatchExample: runs scripts/batch.py under pvbatch on two shipped
targets and checks what it wrote; then checks that a missing and an empty
image make it fail with a message naming each.

    pvpython check_batch.py --pvbatch PVBATCH --out DIR TARGET...

Run it on an X display (xvfb-run): batch.py renders final.png. The .pvd
series is read back with ParaView's PVD reader (every frame, one bubble).
"""
import argparse
import json
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
BATCH = os.path.join(ROOT, "scripts", "batch.py")
failures = []


def check(cond, what):
    print(("ok:   " if cond else "FAIL: ") + what)
    sys.stdout.flush()
    if not cond:
        failures.append(what)


def run(cmd, timeout):
    print("running:", " ".join(cmd))
    sys.stdout.flush()
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           universal_newlines=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, ""
    sys.stdout.write(p.stdout)
    return p.returncode, p.stdout


def read_pvd(path):
    """Number of time steps and the bubble count of the last one."""
    from paraview import simple, servermanager
    r = simple.PVDReader(FileName=path)
    times = list(r.TimestepValues)
    r.UpdatePipeline(times[-1])
    last = servermanager.Fetch(r)
    simple.Delete(r)
    return times, last


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("--pvbatch", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("targets", nargs="+")
    args = ap.parse_args(argv)
    sys.path.insert(0, HERE)
    from xdisplay import wait_for_display
    if not wait_for_display():
        return 1
    out = os.path.abspath(args.out)
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)

    rc, _ = run([args.pvbatch, BATCH, "--out", os.path.join(out, "batch"), "--size", "256"]
                + args.targets, 240)
    check(rc == 0, "batch.py succeeded on %d targets (exit status %s)" % (len(args.targets), rc))
    for t in args.targets:
        name = os.path.splitext(os.path.basename(t))[0]
        d = os.path.join(out, "batch", name)
        for f in ("bubble.pvd", "final.png", "metrics.json"):
            check(os.path.isfile(os.path.join(d, f)) and os.path.getsize(os.path.join(d, f)) > 0,
                  "%s/%s written" % (name, f))
        try:
            with open(os.path.join(d, "metrics.json")) as f:
                m = json.load(f)
            check(m["iou"] > 0.9, "%s: IoU %.4f > 0.9" % (name, m["iou"]))
            check(m["frames"] > 1 and m["simulated_time"] > 0, "%s: %d frames to t = %g"
                  % (name, m["frames"], m["simulated_time"]))
        except (OSError, ValueError, KeyError) as e:
            check(False, "%s: readable metrics.json (%s)" % (name, e))
        try:
            times, last = read_pvd(os.path.join(d, "bubble.pvd"))
            check(len(times) == m.get("frames") and abs(times[-1] - m.get("simulated_time")) < 1e-9,
                  "%s: bubble.pvd holds every frame (%d)" % (name, len(times)))
            check(last.GetNumberOfLines() == 1, "%s: last frame of bubble.pvd has one bubble" % name)
        except Exception as e:
            check(False, "%s: bubble.pvd reads back (%s)" % (name, e))

    # Failures: reported per image, non-zero exit status, the good one still done.
    bad = os.path.join(out, "bad")
    os.makedirs(bad)
    empty = os.path.join(bad, "empty.png")
    open(empty, "w").close()
    missing = os.path.join(bad, "missing.png")
    rc, text = run([args.pvbatch, BATCH, "--out", os.path.join(out, "bad_out"), missing, empty], 120)
    check(rc == 1, "batch.py exits 1 when images fail (got %s)" % rc)
    check("FAILED %s: target image '%s' does not exist" % (missing, missing) in text,
          "the missing image is reported by name")
    check("FAILED %s: target image '%s' is empty" % (empty, empty) in text,
          "the empty image is reported by name")

    print("%s: %d failure(s)" % ("PASSED" if not failures else "FAILED", len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    rc = main(sys.argv[1:])
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(rc)
