"""GUI.UserDay: README's user's day in the real ParaView GUI, end to end.

    pvpython run_user_day.py --paraview PARAVIEW --target IMAGE --out DIR
        --baseline PNG --threshold T

Run under xvfb-run. Starts `paraview --script=user_day.py` (the steps typed
into the GUI's Python, see user_day.py) from a working directory outside
the repository, with the plugin from PV_PLUGIN_PATH and a fresh HOME;
closes the first-run Welcome dialog with Escape as a user would; waits for
the steps to finish; then judges what the user has:
  - every step's own checks (status.json): the BubbleFlow reader offered by
    File > Open, the flow's time steps in the GUI's time keeper, Play to
    the last time step;
  - Save Animation: one PNG per time step, the first frame's curve inside
    the target, the last frame's curve on its outline;
  - Save Data: a .pvd with one dataset per time step; its last .vtp read
    back holds one closed bubble;
  - the X server's picture of the GUI at the end: the render view shows the
    curve on the target's outline and matches the baseline (vtkTesting,
    explicit threshold, PASSED);
  - Ctrl+Q quits ParaView with status 0.
"""
import argparse
import glob
import json
import os
import sys
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import xgui  # noqa: E402

check = xgui.check


def read_png(path):
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOImage import vtkPNGReader
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    im = r.GetOutput()
    nx, ny, _ = im.GetDimensions()
    a = vtk_to_numpy(im.GetPointData().GetScalars()).reshape(ny, nx, -1)
    return a[::-1, :, :3].copy()


def check_saved_files(status):
    frames = status.get("frames", 0)
    pngs = sorted(glob.glob(os.path.join(status.get("animation_dir", "/nonexistent"), "*.png")))
    check(frames > 0 and len(pngs) == frames, "Save Animation wrote one PNG per time step (%d of %d)"
          % (len(pngs), frames))
    if pngs:
        first = xgui.curve_on_outline(read_png(pngs[0]))
        last = xgui.curve_on_outline(read_png(pngs[-1]))
        print("animation first frame:", first)
        print("animation last frame: ", last)
        # Bubble Seed On Target's default seed is the target's outline pulled 2 px in:
        # inside the target, close to its outline, smaller than the target.
        check(first["bubble_px"] > 100 and first["outside_fraction"] < 0.02,
              "the animation's first frame shows the seed inside the target (%.1f %% of it "
              "outside)" % (100 * first["outside_fraction"]))
        check(not (read_png(pngs[0]) == read_png(pngs[-1])).all(),
              "the animation's first and last frames differ (the bubble moved)")
        check(last["on_outline"] > 0.9 and last["outline_covered"] > 0.95,
              "the animation's last frame shows the bubble on the outline (%.1f %% on it, %.1f %% "
              "of it covered)" % (100 * last["on_outline"], 100 * last["outline_covered"]))

    pvd = status.get("pvd", "")
    if not check(os.path.isfile(pvd), "Save Data wrote %s" % pvd):
        return
    sets = ET.parse(pvd).getroot().findall("./Collection/DataSet")
    check(len(sets) == frames, "the .pvd lists one dataset per time step (%d of %d)"
          % (len(sets), frames))
    if sets:
        from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
        r = vtkXMLPolyDataReader()
        r.SetFileName(os.path.join(os.path.dirname(pvd), sets[-1].get("file")))
        r.Update()
        poly = r.GetOutput()
        check(poly.GetNumberOfLines() == 1 and poly.GetNumberOfPoints() > 20,
              "the last saved frame reads back as one bubble (%d lines, %d points)"
              % (poly.GetNumberOfLines(), poly.GetNumberOfPoints()))


def drive(args, out):
    cwd = os.path.join(out, "cwd")
    os.makedirs(cwd)
    day = os.path.join(out, "day")
    os.makedirs(day)
    script = os.path.relpath(os.path.join(HERE, "user_day.py"), cwd)
    proc = xgui.start_paraview([args.paraview, "--script=" + script], cwd, out, {
        "BUBBLEFLOW_DAY_OUT": day, "BUBBLEFLOW_DAY_TARGET": os.path.abspath(args.target)})
    gui = xgui.Gui(proc, out)
    try:
        if not check(gui.open_main_window() is not None, "the ParaView main window opened"):
            return
        check(gui.dismiss_welcome(), "the Welcome dialog was closed with Escape")
        status_file = os.path.join(day, "status.json")
        done = xgui.wait_for("the user's day to finish", lambda: os.path.isfile(status_file)
                             or not gui.alive(), 300)
        if not check(bool(done) and os.path.isfile(status_file), "the GUI ran the user's day"):
            return
        with open(status_file) as f:
            status = json.load(f)
        for c in status["checks"]:
            print("GUI ok:  ", c)
        for e in status["errors"]:
            check(False, "GUI: " + e)
        check_saved_files(status)

        full, view, _ = gui.settle(2.0, 60)
        gui.save(full, "window_end_of_day")
        if not check(view is not None, "the render view is on screen"):
            return
        gui.save(view, "view_end_of_day")
        m = xgui.curve_on_outline(view)
        print("end of day:", m)
        check(m["on_outline"] > 0.9 and m["outline_covered"] > 0.95,
              "the GUI shows the bubble on the target's outline (%.1f %% on it, %.1f %% of it "
              "covered)" % (100 * m["on_outline"], 100 * m["outline_covered"]))
        check(xgui.compare_with_baseline(view, args.baseline, out, args.threshold,
                                         os.path.splitext(os.path.basename(args.baseline))[0]),
              "the render view matches %s" % args.baseline)
        rc = gui.quit()
        check(rc == 0, "Ctrl+Q quit ParaView with status 0 (got %s)" % rc)
    finally:
        gui.kill()
        print("paraview's output: %s" % os.path.join(out, "paraview.log"))


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("--paraview", required=True)
    ap.add_argument("--target", required=True)
    ap.add_argument("--out", required=True, help="scratch folder (emptied first)")
    ap.add_argument("--baseline", required=True)
    ap.add_argument("--threshold", type=float, required=True)
    return xgui.run_checked(drive, ap.parse_args(argv))


if __name__ == "__main__":
    rc = main(sys.argv[1:])
    sys.stdout.flush()
    os._exit(rc)
