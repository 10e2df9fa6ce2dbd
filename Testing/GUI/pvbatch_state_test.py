"""GUI.PvbatchLoadsState: the example state, loaded in pvbatch (no GUI).

    xvfb-run -a pvbatch pvbatch_state_test.py --state STATE --out DIR
             [--baseline PNG --threshold T]

Runs the Python state as ParaView runs a state file (with __file__ set),
checks the scene it builds (proxies, colours, camera, animation settings),
goes to the last time step and checks that the flow produced that frame: one
closed bubble stamped with the final SimulationTime, with the target's area
and an IoU above 0.9 against the star. With --baseline, the pvbatch render
is compared with the GUI's baseline too (vtkTesting, explicit threshold).
"""
import argparse
import os
import sys
import traceback

from paraview import servermanager, simple

failures = []


def check(cond, what):
    print(("ok:   " if cond else "FAIL: ") + what)
    sys.stdout.flush()
    if not cond:
        failures.append(what)


def run(args):
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from xdisplay import wait_for_display
    if not wait_for_display():
        failures.append("no X display")
        return
    ns = {"__file__": os.path.abspath(args.state), "__name__": "__main__"}
    with open(args.state) as f:
        exec(compile(f.read(), args.state, "exec"), ns)

    reader = simple.FindSource("star.png")
    field = simple.FindSource("ImageToDriverField1")
    seed = simple.FindSource("BubbleSeed1")
    flow = simple.FindSource("BubbleFlow1")
    check(None not in (reader, field, seed, flow), "the state built reader, field, seed and flow")
    # FileName is a list since the reader reads file series (one file here).
    names = list(reader.FileName)
    check(len(names) == 1 and os.path.basename(names[0]) == "star.png" and os.path.isfile(names[0]),
          "reader reads an existing star.png (%s)" % names)
    check(seed.GetXMLName() == "BubbleSeedOnTarget" and seed.Input is not None,
          "the seed is placed on the target (Bubble Seed On Target)")

    view = simple.GetActiveView()
    check(view.CameraParallelProjection == 1 and view.InteractionMode == "2D",
          "2D parallel camera")
    check(list(view.CameraViewUp) == [0.0, 1.0, 0.0], "camera view up is +y")
    rd = simple.GetDisplayProperties(reader, view)
    check(rd.ColorArrayName[1] == "TargetMask", "target coloured by TargetMask")
    lut = simple.GetColorTransferFunction("TargetMask")
    check([round(v, 6) for v in lut.RGBPoints] == [0.0, 1.0, 1.0, 1.0, 1.0, 0.78, 0.78, 0.78],
          "TargetMask white -> 0.78 gray (got %s)" % list(lut.RGBPoints))
    check(not rd.IsScalarBarVisible(view), "no scalar bar")
    fd = simple.GetDisplayProperties(flow, view)
    check(fd.LineWidth == 3.0 and fd.ColorArrayName[1] in (None, ""), "bubble is a solid line, width 3")
    check(fd.DiffuseColor[2] > 0.8 and fd.DiffuseColor[0] < 0.2, "bubble is blue (%s)" % list(fd.DiffuseColor))

    scene = simple.GetAnimationScene()
    check(scene.PlayMode == "Snap To TimeSteps", "PlayMode Snap To TimeSteps")
    times = list(flow.TimestepValues)
    check(len(times) == flow.NumberOfFrames + 1, "%d frames" % len(times))
    scene.GoToLast()
    check(abs(view.ViewTime - times[-1]) < 1e-9, "the scene is at the last time %g" % times[-1])

    poly = servermanager.Fetch(flow)
    check(poly.GetNumberOfLines() == 1, "one bubble in the final frame")
    st = poly.GetFieldData().GetArray("SimulationTime")
    check(st is not None and abs(st.GetValue(0) - times[-1]) < 1e-9,
          "final frame stamped SimulationTime %g" % times[-1])
    m = simple.BubbleShapeMetrics(Input=flow, Target=field)
    m.UpdatePipeline(times[-1])
    table = servermanager.Fetch(m)
    iou = table.GetColumnByName("IoU").GetValue(0)
    check(iou > 0.9, "the final bubble takes the star's shape (IoU %.4f > 0.9)" % iou)
    simple.Delete(m)
    simple.SetActiveSource(flow)

    os.makedirs(args.out, exist_ok=True)
    shot = os.path.join(args.out, "pvbatch_last_frame.png")
    simple.Render(view)
    simple.SaveScreenshot(shot, view, ImageResolution=[args.size, args.size])
    check(os.path.isfile(shot), "screenshot %s" % shot)
    if args.baseline:
        if not os.path.isfile(args.baseline):
            check(False, "baseline %s exists (adopt the GUI test's candidate first)" % args.baseline)
        else:
            from vtkmodules.vtkTestingRendering import vtkTesting
            t = vtkTesting()
            for a in ("-V", args.baseline, "-T", args.out):
                t.AddArgument(a)
            result = t.RegressionTest(shot, args.threshold)
            sys.stdout.write("\n")
            check(result == vtkTesting.PASSED, "pvbatch render matches %s at threshold %g"
                  % (args.baseline, args.threshold))


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("--state", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--baseline")
    ap.add_argument("--threshold", type=float, default=0.15)
    ap.add_argument("--size", type=int, default=512)
    args = ap.parse_args(argv)
    try:
        run(args)
    except Exception:
        traceback.print_exc()
        failures.append("exception")
    print("%s: %d failure(s)" % ("PASSED" if not failures else "FAILED", len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    rc = main(sys.argv[1:])
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(rc)  # skip the GLXBadContext teardown under Xvfb
