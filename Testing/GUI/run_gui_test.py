"""Driver of GUI.ParaViewLoadsPluginAndState (run by pvpython under xvfb-run).

Starts the real ParaView GUI on the Xvfb display it inherits:

    paraview --dr --script=gui_session_test.py \
             --test-script=exit_after_script.xml --exit

--script runs gui_session_test.py in the GUI's Python (plugin checks, the
state, the last time step, a screenshot); the empty QtTesting playback
afterwards lets --exit quit ParaView normally. The plugin comes from
PV_PLUGIN_PATH, HOME is a fresh folder and --dr skips user settings.

The test passes only if paraview exits with status 0 (a crash, a failed
plugin load or a hang fails it), the script's status.json lists no failed
check, and the screenshot matches the baseline by vtkTesting with an
explicit threshold (result PASSED, not merely "not failed"). Without a
baseline the screenshot is written next to the test output and the test
fails; copy it into Data/Baselines/ to adopt it.
"""
import argparse
import json
import os
import shutil
import signal
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def compare(candidate, baseline, tempdir, threshold):
    """vtkTesting -V baseline -T tempdir on a PNG file; True only on PASSED."""
    from vtkmodules.vtkTestingRendering import vtkTesting
    t = vtkTesting()
    for a in ("-V", baseline, "-T", tempdir):
        t.AddArgument(a)
    result = t.RegressionTest(candidate, threshold)
    sys.stdout.write("\n")
    names = {vtkTesting.PASSED: "PASSED", vtkTesting.FAILED: "FAILED",
             vtkTesting.NOT_RUN: "NOT_RUN", vtkTesting.DO_INTERACTOR: "DO_INTERACTOR"}
    print("image comparison against %s (threshold %g): %s" % (baseline, threshold,
                                                             names.get(result, result)))
    return result == vtkTesting.PASSED


def run_paraview(cmd, env, timeout):
    print("running:", " ".join(cmd))
    sys.stdout.flush()
    proc = subprocess.Popen(cmd, env=env, start_new_session=True)
    try:
        return proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)  # only the paraview we started
        proc.wait()
        print("FAIL: paraview did not finish within %d s (killed)" % timeout)
        return None


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("--paraview", required=True)
    ap.add_argument("--state", required=True)
    ap.add_argument("--baseline", required=True)
    ap.add_argument("--out", required=True, help="scratch folder (emptied first)")
    ap.add_argument("--threshold", type=float, required=True)
    ap.add_argument("--size", type=int, default=512)
    ap.add_argument("--timeout", type=int, default=240)
    args = ap.parse_args(argv)

    sys.path.insert(0, HERE)
    from xdisplay import wait_for_display
    if not wait_for_display():
        return 1
    plugin_dir = os.environ.get("PV_PLUGIN_PATH", "")
    if not os.path.isfile(os.path.join(plugin_dir, "BubbleFlow.so")):
        print("FAIL: PV_PLUGIN_PATH (%r) does not hold BubbleFlow.so" % plugin_dir)
        return 1

    out = os.path.abspath(args.out)
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(os.path.join(out, "home"))
    env = dict(os.environ)
    env.update({
        "HOME": os.path.join(out, "home"),  # fresh user settings
        "XDG_CONFIG_HOME": os.path.join(out, "home", ".config"),
        "BUBBLEFLOW_GUI_OUT": out,
        "BUBBLEFLOW_GUI_STATE": os.path.abspath(args.state),
        "BUBBLEFLOW_GUI_SIZE": str(args.size),
    })
    env.pop("BUBBLEFLOW_PLUGIN", None)  # the plugin must come from PV_PLUGIN_PATH
    cmd = [args.paraview, "--dr",
           "--script=" + os.path.join(HERE, "gui_session_test.py"),
           "--test-script=" + os.path.join(HERE, "exit_after_script.xml"),
           "--exit"]
    rc = run_paraview(cmd, env, args.timeout)

    failures = []
    if rc is None:
        failures.append("paraview hung")
    elif rc != 0:
        failures.append("paraview exited with status %d%s" % (
            rc, " (killed by signal %d)" % -rc if rc < 0 else ""))
    status_file = os.path.join(out, "status.json")
    if not os.path.isfile(status_file):
        failures.append("the GUI script did not run to the end (no %s): the plugin or Python "
                        "failed to load in paraview, see the log above" % status_file)
    else:
        with open(status_file) as f:
            status = json.load(f)
        print("GUI script: %d checks passed, %d failed" % (len(status["checks"]), len(status["errors"])))
        failures.extend("GUI: " + e for e in status["errors"])
        shot = status.get("screenshot")
        if shot and os.path.isfile(shot):
            if not os.path.isfile(args.baseline):
                keep = os.path.join(out, os.path.basename(args.baseline))
                shutil.copyfile(shot, keep)
                failures.append("no baseline %s; candidate written to %s (look at it, then copy it "
                                "there to adopt it)" % (args.baseline, keep))
            elif not compare(shot, args.baseline, out, args.threshold):
                failures.append("screenshot %s differs from %s beyond threshold %g (difference "
                                "images in %s)" % (shot, args.baseline, args.threshold, out))
        elif not status["errors"]:
            failures.append("no screenshot")

    for f in failures:
        print("FAIL:", f)
    if not failures:
        print("GUI.ParaViewLoadsPluginAndState PASSED")
    return 1 if failures else 0


if __name__ == "__main__":
    rc = main(sys.argv[1:])
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(rc)
