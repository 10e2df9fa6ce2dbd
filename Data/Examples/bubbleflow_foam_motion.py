# ParaView Python state: a foam that takes the star, then moves with it.
#
# The moving star of bubbleflow_foam_motion.py (Target Motion: still until t = 30,
# then 50 px up and to the left while it turns 45 degrees counter-clockwise,
# smoothly, until t = 90; then still until t = 120), taken by a foam of six
# bubbles instead of one: Foam Seed On Target fills the star at t = 0 and
# shrinks the foam to 0.9 (SeedScale); Bubble Flow grows it back and, as the
# star moves, each bubble follows its share of the moving target's area with
# contact and walls kept (docs/foams.md, "Foams on targets that change").
# Each bubble is drawn in a colour of its own (BubbleId, categorical).
#
# GUI check: foam
# GUI ways: state
#
# Laid out as the states ParaView itself writes (File > Save State, .py):
# views, then a layout holding them, then the pipeline, then what each view
# shows, then the animation scene and the time keeper. Open it with
#   paraview --state=Data/Examples/bubbleflow_foam_motion.py     (or File > Load State)
#   paraview --script=Data/Examples/bubbleflow_foam_motion.py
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

_NAME = "bubbleflow_foam_motion"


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
_PROXIES = ("TargetImageReader", "TargetMotion", "ImageToDriverField", "FoamSeedOnTarget",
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


# One colour per bubble, cycled (scripts/bubbleflow_pipeline.py's BUBBLE_PALETTE).
PALETTE = [
    (0.89, 0.10, 0.11), (0.20, 0.63, 0.17), (1.00, 0.50, 0.00), (0.60, 0.20, 0.75),
    (0.00, 0.60, 0.60), (0.85, 0.10, 0.60), (0.65, 0.33, 0.05), (0.75, 0.65, 0.00),
    (0.45, 0.75, 0.10), (0.90, 0.30, 0.40),
]
BUBBLES = 6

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
    layout1 = simple.CreateLayout(name="BubbleFlow foam motion")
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
seed = simple.FoamSeedOnTarget(registrationName="FoamSeed1", Input=field)
seed.NumberOfBubbles = BUBBLES
# Started smaller than the star, so the flow shows the foam growing into it
# (as bubbleflow_foam.py; Bubble Flow's defaults grow it back from 0.9).
seed.SeedScale = 0.9
flow = simple.BubbleFlow(registrationName="BubbleFlow1", Input=seed, DriverField=field)
# 120 frames of 1 time unit: the motion (to t = 90) and 30 more for the
# bubble to settle on the star where it stopped. TargetVelocityFeedForward
# (on by default) damps the bubble relative to the star's own motion, so it
# keeps up instead of lagging behind.
flow.NumberOfFrames = 120
flow.CoverFieldTimeRange = 1
flow.TargetVelocityFeedForward = 1
flow.OutputMode = "Bubbles"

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

# The bubbles as lines of width 3, one saturated colour per BubbleId (none
# gray, white or blue: the target, the background, the active-view frame).
flowDisplay = simple.Show(flow, renderView1, "GeometryRepresentation")
simple.ColorBy(flowDisplay, ("CELLS", "BubbleId"))
bubbleLUT = simple.GetColorTransferFunction("BubbleId")
bubbleLUT.InterpretValuesAsCategories = 1
bubbleLUT.Annotations = [str(v) for k in range(BUBBLES) for v in (k, k)]
bubbleLUT.IndexedColors = [c for k in range(BUBBLES) for c in PALETTE[k % len(PALETTE)]]
flowDisplay.SetScalarBarVisibility(renderView1, False)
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
