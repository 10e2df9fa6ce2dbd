# ParaView Python state: a bubble that takes the star, then moves with it.
#
# The star (../Targets/star.png) is moved by Target Motion along a keyframed
# path: still until t = 30 (the bubble takes the star), then 50 px up and to
# the left while it turns 45 degrees counter-clockwise, smoothly, until
# t = 90; then still again until t = 120. The gray target shown is the
# moving mask (Target Motion's output at the current time); the bubble
# follows it and keeps the star's shape.
#
# Laid out as the states ParaView itself writes (File > Save State, .py):
# views, then a layout holding them, then the pipeline, then what each view
# shows, then the animation scene and the time keeper. Open it with
#   paraview --state=Data/Examples/bubbleflow_motion.py     (or File > Load State)
#   paraview --script=Data/Examples/bubbleflow_motion.py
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

_NAME = "bubbleflow_motion"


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
TARGET = os.path.join(_ROOT, "Data", "Targets", "star.png")
_PROXIES = ("TargetImageReader", "TargetMotion", "ImageToDriverField", "BubbleSeedOnTarget",
            "BubbleFlow", "BubbleShapeMetrics")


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
if not os.path.isfile(TARGET):
    raise RuntimeError("%s state: target image not found at %s" % (_NAME, TARGET))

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
    layout1 = simple.CreateLayout(name="BubbleFlow motion")
    layout1.AssignView(0, renderView1)
simple.SetActiveView(renderView1)

# ----------------------------------------------------------------
# setup the data processing pipelines
# ----------------------------------------------------------------
star = simple.TargetImageReader(registrationName="star.png", FileName=TARGET)
# The keyframed path. Times in simulation time units; offsets (x, y) in
# pixels; angles in degrees, counter-clockwise about the star's area
# centroid. 0 -> 30: still (the bubble grows from the seed into the star);
# 30 -> 90: 30 px left and 40 px up (50 px) and a 45 degree turn, eased in
# and out (Smooth); after 90 the pose holds. The turned, moved star stays
# inside the 256 x 256 image (x 10 ... 195, y 60 ... 245).
motion = simple.TargetMotion(registrationName="TargetMotion1", Input=star)
motion.KeyframeTimes = [0.0, 30.0, 90.0]
motion.KeyframeOffsets = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -30.0, 40.0, 0.0]  # x, y, z per keyframe
motion.KeyframeAngles = [0.0, 0.0, 45.0]
motion.KeyframeScales = [1.0, 1.0, 1.0]
motion.Interpolation = "Smooth"
field = simple.ImageToDriverField(registrationName="ImageToDriverField1", Input=motion)
seed = simple.BubbleSeedOnTarget(registrationName="BubbleSeed1", Input=field)
# A circle that grows into the shape shows the flow (Bubble Seed's default,
# the target's inset, starts on the shape already).
seed.SeedShape = "Circle"
flow = simple.BubbleFlow(registrationName="BubbleFlow1", Input=seed, DriverField=field)
# 120 frames of 1 time unit: the motion (to t = 90) and 30 more for the
# bubble to settle on the star where it stopped. TargetVelocityFeedForward
# (on by default) damps the bubble relative to the star's own motion, so it
# keeps up instead of lagging behind.
flow.NumberOfFrames = 120
flow.CoverFieldTimeRange = 1
flow.TargetVelocityFeedForward = 1

# ----------------------------------------------------------------
# setup the visualization in view 'renderView1'
# ----------------------------------------------------------------
# The moving target in light gray on white: Target Motion's TargetMask at the
# current time, 0 -> white, 1 -> 0.78 gray, drawn behind the bubble.
motionDisplay = simple.Show(motion, renderView1, "UniformGridRepresentation")
motionDisplay.Representation = "Slice"
simple.ColorBy(motionDisplay, ("POINTS", "TargetMask"))
maskLUT = simple.GetColorTransferFunction("TargetMask")
maskLUT.RGBPoints = [0.0, 1.0, 1.0, 1.0, 1.0, 0.78, 0.78, 0.78]
maskLUT.AutomaticRescaleRangeMode = "Never"
maskLUT.RescaleTransferFunction(0.0, 1.0)
motionDisplay.SetScalarBarVisibility(renderView1, False)
motionDisplay.Position = [0.0, 0.0, -1.0]

# The bubble as a blue line of width 3.
flowDisplay = simple.Show(flow, renderView1, "GeometryRepresentation")
simple.ColorBy(flowDisplay, None)
flowDisplay.AmbientColor = [0.05, 0.25, 0.85]
flowDisplay.DiffuseColor = [0.05, 0.25, 0.85]
flowDisplay.LineWidth = 3.0
flowDisplay.RenderLinesAsTubes = 0

# The still star and the helpers stay in the pipeline browser, not drawn.
simple.Hide(star, renderView1)
simple.Hide(field, renderView1)
simple.Hide(seed, renderView1)

# A 2D parallel camera framing the whole image, y up (the star's tip up).
star.UpdatePipeline()
_b = star.GetDataInformation().GetBounds()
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
# Target Motion publishes a time range (0 to 90) and no time steps; the
# flow's 121 time steps (0, 1, ..., 120) are the scene's frames, snapped to.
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
