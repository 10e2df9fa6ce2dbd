# ParaView Python state: a bubble morphing through three targets.
#
# Keyframed shapes from a file series: bubbleflow_morph.png.series (next to
# this file) lists ../Targets/circle.png at t = 0 and 40, heart.png at 50 and
# 90, star.png at 100 and 140. Bubble Flow reads the series with
# TargetInterpolation Linear: each target is held between its two times and
# the signed distances are blended between one target and the next, so the
# bubble takes the circle, morphs into the heart over t = 40 ... 50, takes
# it, morphs into the star over 90 ... 100 and settles on it by 140. The gray
# target shown is the reader's current image (the file at or before the
# current time).
#
# Laid out as the states ParaView itself writes (File > Save State, .py):
# views, then a layout holding them, then the pipeline, then what each view
# shows, then the animation scene and the time keeper. Open it with
#   paraview --state=Data/Examples/bubbleflow_morph.py     (or File > Load State)
#   paraview --script=Data/Examples/bubbleflow_morph.py
# from any working directory, or run it with pvbatch/pvpython. The BubbleFlow
# plugin must be loaded (Tools > Manage Plugins > Load New, or PV_PLUGIN_PATH
# set to its folder); if it is not, this state tries $BUBBLEFLOW_PLUGIN and
# the repository's build/ folder. The target is found relative to this file.
# See Data/Examples/README.md.
import builtins
import os
import sys

import paraview
from paraview import simple

paraview.compatibility.major = 5
paraview.compatibility.minor = 11

_NAME = "bubbleflow_morph"


def _state_file():
    """This file's path. ParaView sets __file__ for --state and File > Load
    State, but not for --script; then the path is on ParaView's own command
    line (relative to the working directory it was started in)."""
    here = globals().get("__file__")
    if here and os.path.isfile(here):
        return os.path.abspath(here)
    try:
        with open("/proc/self/cmdline", "rb") as f:
            args = [a.decode(errors="replace") for a in f.read().split(b"\0") if a]
    except OSError:
        args = list(sys.argv)
    for k, a in enumerate(args):
        for opt in ("--script", "--state"):
            if a.startswith(opt + "="):
                path = a[len(opt) + 1:]
            elif a == opt and k + 1 < len(args):
                path = args[k + 1]
            else:
                continue
            if os.path.isfile(path):
                return os.path.abspath(path)
    folder = os.environ.get("BUBBLEFLOW_STATE_DIR")
    if folder:
        return os.path.join(os.path.abspath(folder), _NAME + ".py")
    raise RuntimeError(
        "%s state: cannot tell where this file lives (no __file__ and no "
        "--state/--script argument). Open it with File > Load State or "
        "paraview --state=PATH, or set BUBBLEFLOW_STATE_DIR to its folder." % _NAME)


_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(_state_file())))
# The keyframes: a ParaView file-series JSON file, names relative to it.
SERIES = os.path.join(os.path.dirname(_state_file()), _NAME + ".png.series")
_PROXIES = ("TargetImageReader", "ImageToDriverField", "BubbleSeedOnTarget", "BubbleFlow",
            "BubbleShapeMetrics")


def _ensure_plugin():
    """The plugin's proxies as paraview.simple functions, loading it if needed."""
    if all(hasattr(simple, n) for n in _PROXIES):
        return
    candidates = [os.environ.get("BUBBLEFLOW_PLUGIN", "")]
    for d in os.environ.get("PV_PLUGIN_PATH", "").split(os.pathsep):
        if d:
            candidates.append(os.path.join(d, "BubbleFlow.so"))
    candidates.append(os.path.join(_ROOT, "build", "lib", "paraview-5.11", "plugins",
                                   "BubbleFlow", "BubbleFlow.so"))
    for c in candidates:
        if c and os.path.isfile(c):
            simple.LoadPlugin(c, remote=False, ns=simple.__dict__)
            break
    missing = [n for n in _PROXIES if not hasattr(simple, n)]
    if missing:
        raise RuntimeError(
            "%s state: the BubbleFlow plugin is not loaded (missing %s). Load "
            "BubbleFlow.so with Tools > Manage Plugins > Load New, or set PV_PLUGIN_PATH to "
            "its folder, then load this state again." % (_NAME, ", ".join(missing)))


_ensure_plugin()
if not os.path.isfile(SERIES):
    raise RuntimeError("%s state: the keyframe series not found at %s" % (_NAME, SERIES))

# ----------------------------------------------------------------
# setup views used in the visualization
# ----------------------------------------------------------------
# A GUI started without a state (--script, or File > Load State after
# start-up) already shows an empty render view in its first layout: use
# that one rather than leave it empty beside a second layout.
renderView1 = simple.GetActiveView()
layout1 = simple.GetLayout(renderView1) if renderView1 is not None else None
if (renderView1 is None or renderView1.GetXMLName() != "RenderView" or layout1 is None
        or len(renderView1.Representations) > 0):
    renderView1 = simple.CreateView("RenderView")
    layout1 = None
renderView1.OrientationAxesVisibility = 0
try:
    renderView1.UseColorPaletteForBackground = 0
except AttributeError:
    pass
renderView1.Background = [1.0, 1.0, 1.0]
renderView1.InteractionMode = "2D"
simple.SetActiveView(None)

# ----------------------------------------------------------------
# setup view layouts
# ----------------------------------------------------------------
if layout1 is None:
    layout1 = simple.CreateLayout(name="BubbleFlow morph")
    layout1.AssignView(0, renderView1)
simple.SetActiveView(renderView1)

# ----------------------------------------------------------------
# setup the data processing pipelines
# ----------------------------------------------------------------
# Time steps 0, 40, 50, 90, 100, 140 (the series' times): circle, circle,
# heart, heart, star, star.
shapes = simple.TargetImageReader(registrationName="bubbleflow_morph.png.series", FileName=SERIES)
field = simple.ImageToDriverField(registrationName="ImageToDriverField1", Input=shapes)
# The seed: a circle of radius 40 at the image centre, inside the first
# target. (Placed on the target it would be the circle target itself: the
# seed takes the target's area where that fits.) The area ramp grows it to
# the circle's area, then each keyframe's area in turn.
seed = simple.BubbleSeed(registrationName="BubbleSeed1", Center=[127.5, 127.5, 0.0], Radius=40.0)
flow = simple.BubbleFlow(registrationName="BubbleFlow1", Input=seed, DriverField=field)
# Linear: blend the two bracketing targets (a morph); Hold would switch at
# 50 and 100 instead. 140 frames of 1 time unit: the series' last time, so
# the star is held for 40 time units at the end and the bubble settles.
flow.TargetInterpolation = "Linear"
flow.NumberOfFrames = 140
flow.CoverFieldTimeRange = 1

# ----------------------------------------------------------------
# setup the visualization in view 'renderView1'
# ----------------------------------------------------------------
# The current target in light gray on white: the reader's TargetMask at the
# current time, 0 -> white, 1 -> 0.78 gray, drawn behind the bubble.
shapesDisplay = simple.Show(shapes, renderView1, "UniformGridRepresentation")
shapesDisplay.Representation = "Slice"
simple.ColorBy(shapesDisplay, ("POINTS", "TargetMask"))
maskLUT = simple.GetColorTransferFunction("TargetMask")
maskLUT.RGBPoints = [0.0, 1.0, 1.0, 1.0, 1.0, 0.78, 0.78, 0.78]
maskLUT.AutomaticRescaleRangeMode = "Never"
maskLUT.RescaleTransferFunction(0.0, 1.0)
shapesDisplay.SetScalarBarVisibility(renderView1, False)
shapesDisplay.Position = [0.0, 0.0, -1.0]

# The bubble as a blue line of width 3.
flowDisplay = simple.Show(flow, renderView1, "GeometryRepresentation")
simple.ColorBy(flowDisplay, None)
flowDisplay.AmbientColor = [0.05, 0.25, 0.85]
flowDisplay.DiffuseColor = [0.05, 0.25, 0.85]
flowDisplay.LineWidth = 3.0
flowDisplay.RenderLinesAsTubes = 0

# The helpers stay in the pipeline browser but are not drawn.
simple.Hide(field, renderView1)
simple.Hide(seed, renderView1)

# A 2D parallel camera framing the whole image, y up (all three are 256 x 256).
shapes.UpdatePipeline(0.0)
_b = shapes.GetDataInformation().GetBounds()
_cx, _cy = 0.5 * (_b[0] + _b[1]), 0.5 * (_b[2] + _b[3])
renderView1.CameraPosition = [_cx, _cy, 1000.0]
renderView1.CameraFocalPoint = [_cx, _cy, 0.0]
renderView1.CameraViewUp = [0.0, 1.0, 0.0]
renderView1.CameraParallelProjection = 1
renderView1.CameraParallelScale = 0.5 * builtins.max(_b[1] - _b[0], _b[3] - _b[2]) * 1.02
renderView1.CenterOfRotation = [_cx, _cy, 0.0]

# ----------------------------------------------------------------
# setup animation scene, tracks and keyframes
# ----------------------------------------------------------------
# The flow's 141 time steps (0, 1, ..., 140) are the scene's frames, snapped
# to; the series' six times are among them.
flow.UpdatePipelineInformation()
timeKeeper1 = simple.GetTimeKeeper()
timeAnimationCue1 = simple.GetTimeTrack()
animationScene1 = simple.GetAnimationScene()
animationScene1.ViewModules = renderView1
animationScene1.Cues = timeAnimationCue1
animationScene1.UpdateAnimationUsingDataTimeSteps()
animationScene1.PlayMode = "Snap To TimeSteps"
animationScene1.AnimationTime = flow.TimestepValues[0]
timeKeeper1.Time = flow.TimestepValues[0]

# ----------------------------------------------------------------
# restore active source
simple.SetActiveSource(flow)
simple.SetActiveView(renderView1)
# ----------------------------------------------------------------
