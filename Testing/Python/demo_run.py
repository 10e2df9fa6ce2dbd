"""Running <source>/scripts/demo as a user does, for the demo tests: from a
working directory of the test's own, with ctest's environment minus what the
test registration adds (the plugin path, PYTHONPATH, the temp dir), a build
tree other than <source>/build passed as BF_BUILD (as Testing/Pictures
does), one retry when Xvfb could not start (concurrent xvfb-run -a calls
race for a display)."""
import os
import shutil
import subprocess
import sys
import time

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEMO = os.path.join(SOURCE, "scripts", "demo")


def user_environment():
    """ctest's environment without what this test's registration adds."""
    env = dict(os.environ)
    plugin = env.pop("BUBBLEFLOW_PLUGIN", None)
    for name in ("BUBBLEFLOW_TEST_TEMP_DIR", "PYTHONPATH", "BUBBLEFLOW_BUILD"):
        env.pop(name, None)
    if plugin:
        # BUILD/lib/paraview-5.11/plugins/BubbleFlow/BubbleFlow.so
        build = plugin
        for _ in range(5):
            build = os.path.dirname(build)
        if os.path.realpath(build) != os.path.realpath(os.path.join(SOURCE, "build")):
            env["BF_BUILD"] = build
    return env


def run_demo(args, out, cwd, timeout=600):
    """Runs scripts/demo ARGS --out OUT from `cwd`; returns (exit status,
    output, seconds)."""
    os.makedirs(cwd, exist_ok=True)
    cmd = [DEMO] + args + ["--out", out]
    print("$ cd %s && %s" % (cwd, " ".join(cmd)))
    sys.stdout.flush()
    for attempt in range(2):
        shutil.rmtree(out, ignore_errors=True)
        start = time.time()
        proc = subprocess.run(cmd, cwd=cwd, env=user_environment(), stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, universal_newlines=True, timeout=timeout)
        seconds = time.time() - start
        if proc.returncode != 0 and "Xvfb failed to start" in proc.stdout and attempt == 0:
            print("Xvfb did not start, once more")
            continue
        break
    print("\n".join(proc.stdout.splitlines()[-25:]))
    return proc.returncode, proc.stdout, seconds
