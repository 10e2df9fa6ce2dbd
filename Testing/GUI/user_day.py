"""The user's day of README.md ("In ParaView"), typed into the ParaView
GUI's Python: run as `paraview --script=user_day.py` by run_user_day.py.

Each step is what the GUI step does, through paraview.simple in the GUI's
own session (so the pipeline browser, the time keeper, the animation scene
and the render view are the GUI's):
  1. File > Open the target image and pick "BubbleFlow Target Image": the
     reader factory must offer the plugin's reader for a .png; the reader
     is created and shown (Apply);
  2. Filters > BubbleFlow > Image To Driver Field, Apply;
  3. Filters > BubbleFlow > Bubble Seed On Target on the driver field, Apply;
  4. Filters > BubbleFlow > Bubble Flow (Input = seed, DriverField = field),
     Apply (which also puts the animation on the flow's time steps); the
     bubble in solid blue, the target in gray (so the pictures can be
     judged), then Play (the VCR button's action);
  5. File > Save Animation (PNG frames) and File > Save Data (.pvd).
It records what it saw in BUBBLEFLOW_DAY_OUT/status.json; the driver
judges that, the saved files and the X server's picture of the window.
The target image is BUBBLEFLOW_DAY_TARGET.
"""
import json
import os
import sys
import traceback

from paraview import servermanager, simple

out = os.environ["BUBBLEFLOW_DAY_OUT"]
target = os.environ["BUBBLEFLOW_DAY_TARGET"]
status = {"errors": [], "checks": []}


def check(cond, what):
    (status["checks"] if cond else status["errors"]).append(what)
    print(("ok:   " if cond else "FAIL: ") + what)
    sys.stdout.flush()
    return cond


def readers_for(path):
    """(group, name) of every reader ParaView's File > Open offers for path."""
    rf = servermanager.vtkSMProxyManager.GetProxyManager().GetReaderFactory()
    session = servermanager.ActiveConnection.Session
    found = []
    if rf.CanReadFile(path, session):
        lst = rf.GetReaders(path, session)
        for i in range(0, lst.GetLength() - 2, 3):
            found.append((lst.GetString(i), lst.GetString(i + 1)))
    return found


try:
    view = simple.GetActiveViewOrCreate("RenderView")

    # 1. File > Open, "BubbleFlow Target Image".
    offered = readers_for(target)
    check(("sources", "TargetImageReader") in offered,
          "File > Open offers the BubbleFlow reader for %s (offered: %s)"
          % (os.path.basename(target), ", ".join(n for _, n in offered)))
    reader = simple.TargetImageReader(registrationName=os.path.basename(target), FileName=target)
    rd = simple.Show(reader, view)
    view.ResetCamera(False)

    # 2. Image To Driver Field.
    field = simple.ImageToDriverField(Input=reader)
    simple.Show(field, view)
    simple.Hide(field, view)  # a user looks at it, then hides it to see the target

    # 3. Bubble Seed On Target on the field.
    seed = simple.BubbleSeedOnTarget(Input=field)
    simple.Show(seed, view)

    # 4. Bubble Flow, shown; seed hidden.
    flow = simple.BubbleFlow(Input=seed, DriverField=field)
    fd = simple.Show(flow, view)
    simple.Hide(seed, view)
    simple.ColorBy(fd, None)
    fd.AmbientColor = fd.DiffuseColor = [0.05, 0.25, 0.85]
    fd.LineWidth = 3.0
    simple.ColorBy(rd, ("POINTS", "TargetMask"))
    lut = simple.GetColorTransferFunction("TargetMask")
    lut.RGBPoints = [0.0, 1.0, 1.0, 1.0, 1.0, 0.78, 0.78, 0.78]
    lut.AutomaticRescaleRangeMode = "Never"
    lut.RescaleTransferFunction(0.0, 1.0)
    rd.SetScalarBarVisibility(view, False)
    rd.Position = [0.0, 0.0, -1.0]
    view.OrientationAxesVisibility = 0
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    view.Background = [1.0, 1.0, 1.0]
    view.InteractionMode = "2D"
    view.ResetCamera(False)
    simple.Render(view)

    # What the GUI's Apply does for a source with time steps (ParaView's
    # own trace of it records this call): the animation scene takes the
    # data's time steps and plays them one by one.
    scene = simple.GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    times = list(flow.TimestepValues)
    tk = simple.GetTimeKeeper()
    status["frames"] = len(times)
    check(len(times) > 10, "Bubble Flow publishes its time steps (%d)" % len(times))
    check(list(tk.TimestepValues) == times, "the GUI's time keeper has the flow's time steps")
    # The GUI's Time/VCR tool bars follow the scene; with data time steps the
    # GUI plays them one by one ("Snap To TimeSteps").
    status["play_mode"] = scene.GetProperty("PlayMode").GetElement(0)
    check(status["play_mode"] == "Snap To TimeSteps", "the animation plays the time steps (%s)"
          % status["play_mode"])

    scene.Play()  # the VCR Play button's action
    check(abs(view.ViewTime - times[-1]) < 1e-9, "Play ran to the last time step (view time %g, "
          "last %g)" % (view.ViewTime, times[-1]))

    # 5. File > Save Animation and File > Save Data.
    anim_dir = os.path.join(out, "animation")
    os.makedirs(anim_dir, exist_ok=True)
    simple.SaveAnimation(os.path.join(anim_dir, "bubble.png"), view, ImageResolution=[400, 400],
                         FrameWindow=[0, len(times) - 1])
    data = os.path.join(out, "data", "bubble.pvd")
    os.makedirs(os.path.dirname(data), exist_ok=True)
    simple.SaveData(data, proxy=flow, WriteTimeSteps=1, DataMode="Binary")
    status["animation_dir"] = anim_dir
    status["pvd"] = data
    scene.GoToLast()  # leave the GUI on the converged bubble for the screenshot
    simple.Render(view)
except Exception:
    status["errors"].append("exception: " + traceback.format_exc())
    traceback.print_exc()

status["ok"] = not status["errors"]
# Written whole, then renamed: the driver polls for the file.
with open(os.path.join(out, "status.json.part"), "w") as f:
    json.dump(status, f, indent=2, default=str)
os.replace(os.path.join(out, "status.json.part"), os.path.join(out, "status.json"))
print("BUBBLEFLOW_USER_DAY_DONE ok=%s" % status["ok"])
sys.stdout.flush()
