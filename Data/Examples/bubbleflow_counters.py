# ParaView Python state: a word with open counters, a foam around each hole.
#
# Text Target draws the word "BOB" (DejaVu Sans Bold, 200 px) as drawn, its
# counters open (FillHoles off, the default): three parts and five holes.
# Foam Seed On Target, asked for one bubble per part, fills a part without
# holes with one bubble and gives a part with holes three bubbles per hole
# (15 bubbles: 6 + 3 + 6), then shrinks that foam about the word's centroid
# (SeedScale 0.9) while each bubble keeps its full cell's TargetArea; Bubble
# Flow grows it back, the driver field steering the outer films onto the
# letters' outlines and the films around each counter onto the counter's
# outline, so every counter ends open (one bubble cannot keep a hole: METHOD.md
# section 9). Each bubble is drawn in a colour of its own (BubbleId,
# categorical).
#
# GUI check: foam
# GUI ways: state
#
#
# Laid out as the states ParaView itself writes (File > Save State, .py):
# views, then a layout holding them, then the pipeline, then what each view
# shows, then the animation scene and the time keeper. Open it with
#   paraview --state=Data/Examples/bubbleflow_counters.py     (or File > Load State)
#   paraview --script=Data/Examples/bubbleflow_counters.py
# from any working directory, or run it with pvbatch/pvpython. The BubbleFlow
# plugin must be loaded (Tools > Manage Plugins > Load New, or PV_PLUGIN_PATH
# set to its folder); if it is not, this state tries $BUBBLEFLOW_PLUGIN and
# the repository's build/ folder. The target needs no file
# (no file: the word is drawn by Text Target). See Data/Examples/README.md.
import builtins
import os
import sys

import paraview
from paraview import simple

paraview.compatibility.major = 5
paraview.compatibility.minor = 11

_NAME = "bubbleflow_counters"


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
WORD = "BOB"
_PROXIES = ("TextTarget", "ImageToDriverField", "FoamSeedOnTarget", "BubbleFlow",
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


# One colour per bubble, cycled (scripts/bubbleflow_pipeline.py's BUBBLE_PALETTE).
PALETTE = [
    (0.89, 0.10, 0.11), (0.20, 0.63, 0.17), (1.00, 0.50, 0.00), (0.60, 0.20, 0.75),
    (0.00, 0.60, 0.60), (0.85, 0.10, 0.60), (0.65, 0.33, 0.05), (0.75, 0.65, 0.00),
    (0.45, 0.75, 0.10), (0.90, 0.30, 0.40),
]

# One bubble per part asked for: Foam Seed gives each part with holes three
# bubbles per hole (B: 2 holes, O: 1), 15 bubbles in all.
PARTS = 3
BUBBLES = 15

_ensure_plugin()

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
    layout1 = simple.CreateLayout(name="BubbleFlow counters")
    layout1.AssignView(0, renderView1)
simple.SetActiveView(renderView1)

# ----------------------------------------------------------------
# setup the data processing pipelines
# ----------------------------------------------------------------
word = simple.TextTarget(registrationName="TextTarget1", Text=WORD)
field = simple.ImageToDriverField(registrationName="ImageToDriverField1", Input=word)
# FillHoles off is Text Target's default: the counters of B, O, B stay holes.
word.FillHoles = 0
seed = simple.FoamSeedOnTarget(registrationName="FoamSeed1", Input=field)
seed.NumberOfBubbles = PARTS
# Started smaller than the word, so the flow shows the foam growing into it
# (SeedScale 1, the default, fills the word from the start): at 0.9 the
# shrunk foam lies over the counters (up to 57 % of a counter's pixels) and
# the flow opens every one of them again.
seed.SeedScale = 0.9
flow = simple.BubbleFlow(registrationName="BubbleFlow1", Input=seed, DriverField=field)
flow.OutputMode = "Bubbles"

# ----------------------------------------------------------------
# setup the visualization in view 'renderView1'
# ----------------------------------------------------------------
# The target in light gray on white: TargetMask 0 -> white, 1 -> 0.78 gray,
# drawn behind the bubble.
wordDisplay = simple.Show(word, renderView1, "UniformGridRepresentation")
wordDisplay.Representation = "Slice"
simple.ColorBy(wordDisplay, ("POINTS", "TargetMask"))
maskLUT = simple.GetColorTransferFunction("TargetMask")
maskLUT.RGBPoints = [0.0, 1.0, 1.0, 1.0, 1.0, 0.78, 0.78, 0.78]
maskLUT.AutomaticRescaleRangeMode = "Never"
maskLUT.RescaleTransferFunction(0.0, 1.0)
wordDisplay.SetScalarBarVisibility(renderView1, False)
wordDisplay.Position = [0.0, 0.0, -1.0]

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

# The helpers stay in the pipeline browser but are not drawn.
simple.Hide(field, renderView1)
simple.Hide(seed, renderView1)

# A 2D parallel camera framing the whole image, y up (the word upright).
word.UpdatePipeline()
_b = word.GetDataInformation().GetBounds()
_cx, _cy = 0.5 * (_b[0] + _b[1]), 0.5 * (_b[2] + _b[3])
renderView1.CameraPosition = [_cx, _cy, 1000.0]
renderView1.CameraFocalPoint = [_cx, _cy, 0.0]
renderView1.CameraViewUp = [0.0, 1.0, 0.0]
renderView1.CameraParallelProjection = 1
# The word is wider than the view: framed by its width at the view's aspect
# (wide in the GUI), so each image pixel takes more than one screen pixel and
# the counters' films are seen clearly.
_size = [int(v) for v in renderView1.ViewSize]
_aspect = builtins.min(3.0, builtins.max(1.0, float(_size[0]) / _size[1])) if builtins.min(_size) > 50 else 1.0
renderView1.CameraParallelScale = 0.5 * builtins.max((_b[1] - _b[0]) / _aspect, _b[3] - _b[2]) * 1.02
renderView1.CenterOfRotation = [_cx, _cy, 0.0]

# ----------------------------------------------------------------
# setup animation scene, tracks and keyframes
# ----------------------------------------------------------------
# The flow's time steps reach the time keeper once its information is up to
# date; the scene then spans them and snaps to them (Play shows every frame).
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
