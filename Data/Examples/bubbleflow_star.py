# ParaView Python state: a bubble flowing into the five-pointed star.
#
# Open it in the ParaView GUI with File > Load State (pick this .py file), or
# start `paraview --state=Data/Examples/bubbleflow_star.py`; in pvbatch or
# pvpython run it as a script. The BubbleFlow plugin must be loaded (Tools >
# Manage Plugins > Load New, or PV_PLUGIN_PATH); if it is not, this state
# tries $BUBBLEFLOW_PLUGIN and the repository's build/ folder. The target is
# found relative to this file (../Targets/star.png), so the state works from
# any checkout location. See Data/Examples/README.md.
import builtins
import os

from paraview import simple

# ParaView sets __file__ when it runs a Python state or script file; when it is
# exec()'d by hand without one, BUBBLEFLOW_STATE_DIR gives the folder.
try:
    _here = os.path.dirname(os.path.abspath(__file__))
except NameError:
    _here = os.environ.get("BUBBLEFLOW_STATE_DIR", os.getcwd())
_root = os.path.dirname(os.path.dirname(_here))
TARGET = os.path.join(_root, "Data", "Targets", "star.png")
_PROXIES = ("TargetImageReader", "ImageToDriverField", "BubbleSeed", "BubbleFlow",
            "BubbleShapeMetrics")


def _ensure_plugin():
    """The plugin's proxies as paraview.simple functions, loading it if needed."""
    if all(hasattr(simple, n) for n in _PROXIES):
        return
    candidates = [os.environ.get("BUBBLEFLOW_PLUGIN", "")]
    for d in os.environ.get("PV_PLUGIN_PATH", "").split(os.pathsep):
        if d:
            candidates.append(os.path.join(d, "BubbleFlow.so"))
    candidates.append(os.path.join(_root, "build", "lib", "paraview-5.11", "plugins",
                                   "BubbleFlow", "BubbleFlow.so"))
    for c in candidates:
        if c and os.path.isfile(c):
            simple.LoadPlugin(c, remote=False, ns=simple.__dict__)
            break
    missing = [n for n in _PROXIES if not hasattr(simple, n)]
    if missing:
        raise RuntimeError(
            "bubbleflow_star state: the BubbleFlow plugin is not loaded (missing %s). Load "
            "BubbleFlow.so with Tools > Manage Plugins > Load New, or set PV_PLUGIN_PATH to "
            "its folder, then load this state again." % ", ".join(missing))


_ensure_plugin()
if not os.path.isfile(TARGET):
    raise RuntimeError("bubbleflow_star state: target image not found at %s" % TARGET)

# ---------------------------------------------------------------- pipeline
star = simple.TargetImageReader(registrationName="star.png", FileName=TARGET)
field = simple.ImageToDriverField(registrationName="ImageToDriverField1", Input=star)
seed = simple.BubbleSeed(registrationName="BubbleSeed1", Target=field)
seed.PlaceOnTarget = 1
flow = simple.BubbleFlow(registrationName="BubbleFlow1", Input=seed, DriverField=field)

# ---------------------------------------------------------------- view
view = simple.GetActiveViewOrCreate("RenderView")
view.OrientationAxesVisibility = 0
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
view.Background = [1.0, 1.0, 1.0]
view.InteractionMode = "2D"

# The target in light gray on white: TargetMask 0 -> white, 1 -> 0.78 gray.
starDisplay = simple.Show(star, view)
starDisplay.Representation = "Slice"
simple.ColorBy(starDisplay, ("POINTS", "TargetMask"))
maskLUT = simple.GetColorTransferFunction("TargetMask")
maskLUT.RGBPoints = [0.0, 1.0, 1.0, 1.0, 1.0, 0.78, 0.78, 0.78]
maskLUT.AutomaticRescaleRangeMode = "Never"
maskLUT.RescaleTransferFunction(0.0, 1.0)
starDisplay.SetScalarBarVisibility(view, False)
starDisplay.Position = [0.0, 0.0, -1.0]  # behind the bubble

# The bubble as a blue line of width 3.
flowDisplay = simple.Show(flow, view)
simple.ColorBy(flowDisplay, None)
flowDisplay.AmbientColor = [0.05, 0.25, 0.85]
flowDisplay.DiffuseColor = [0.05, 0.25, 0.85]
flowDisplay.LineWidth = 3.0
flowDisplay.RenderLinesAsTubes = 0

# The helpers stay in the pipeline browser but are not drawn.
simple.Hide(field, view)
simple.Hide(seed, view)

# A 2D parallel camera framing the whole image, y up (the star's tip up).
star.UpdatePipeline()
_b = star.GetDataInformation().GetBounds()
_cx, _cy = 0.5 * (_b[0] + _b[1]), 0.5 * (_b[2] + _b[3])
view.CameraPosition = [_cx, _cy, 1000.0]
view.CameraFocalPoint = [_cx, _cy, 0.0]
view.CameraViewUp = [0.0, 1.0, 0.0]
view.CameraParallelProjection = 1
view.CameraParallelScale = 0.5 * builtins.max(_b[1] - _b[0], _b[3] - _b[2]) * 1.02
view.CenterOfRotation = [_cx, _cy, 0.0]

# ---------------------------------------------------------------- animation
scene = simple.GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
scene.PlayMode = "Snap To TimeSteps"
scene.GoToFirst()
simple.SetActiveSource(flow)
simple.SetActiveView(view)
