# ParaView Python state: a 3D soap bubble following a moving 3D target (the jack).
# GUI check: surface-motion
# GUI ways: state
#
# The target is Data/Targets3D/jack.vti, a 96^3 voxel mask (TargetMask) of
# three orthogonal square bars (side 16, length 72). Target Motion holds it
# still until t = 30 (the seed grows into it), then moves it 1 voxel per time
# unit along x while turning it 0.02 rad (1.15 degrees) per time unit about
# (1, 1, 1) through its centroid for 8 time units (Interpolation Linear),
# and holds it there to t = 44. Image To Driver Field computes the 3D field
# of the moving target (once, at the first keyframe; Bubble Flow moves it
# rigidly), Bubble Seed (Dimension 3) places a small icosphere inside the
# still jack, and Bubble Flow grows it into the jack and keeps it on the
# moving one (TargetVelocityFeedForward on, the default). The target's
# surface (the moving TargetMask's contour at 0.5) is drawn light gray and
# translucent, the bubble with the bubble preset (Data/Examples/
# bubbleflow_3d.py). ./scripts/demo --3d --motion runs the same chain and
# measures it (docs/moving-targets.md).
#
# Laid out as the states ParaView itself writes (File > Save State, .py).
# Open it with
#   paraview --state=Data/Examples/bubbleflow_motion3d.py     (or File > Load State)
#   paraview --script=Data/Examples/bubbleflow_motion3d.py
# from any working directory, or run it with pvbatch/pvpython. The BubbleFlow
# plugin must be loaded (Tools > Manage Plugins > Load New, or PV_PLUGIN_PATH
# set to its folder); if it is not, this state tries $BUBBLEFLOW_PLUGIN and
# the repository's build/ folder. See Data/Examples/README.md.
import os
import sys

import paraview
from paraview import simple

paraview.compatibility.major = 5
paraview.compatibility.minor = 11

_NAME = "bubbleflow_motion3d"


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
_PROXIES = ("TargetMotion", "ImageToDriverField", "BubbleSeedOnTarget", "BubbleFlow")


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
renderView1.Background = [0.08, 0.09, 0.12]
simple.SetActiveView(None)

# ----------------------------------------------------------------
# setup view layouts
# ----------------------------------------------------------------
if layout1 is None:
    layout1 = simple.CreateLayout(name="BubbleFlow moving 3D target")
    layout1.AssignView(0, renderView1)
simple.SetActiveView(renderView1)

# ----------------------------------------------------------------
# setup the data processing pipelines
# ----------------------------------------------------------------
jackvti = simple.XMLImageDataReader(registrationName="jack.vti", FileName=[
    os.path.join(_ROOT, "Data", "Targets3D", "jack.vti")])
jackvti.PointArrayStatus = ["TargetMask"]
# The moving jack: still to t = 30, then 8 voxels along x and 9.17 degrees
# about (1, 1, 1) by t = 38, held to the end.
_TRACK = dict(KeyframeTimes=[30.0, 38.0, 44.0],
              KeyframeOffsets=[0.0, 0.0, 0.0, 8.0, 0.0, 0.0, 8.0, 0.0, 0.0],
              KeyframeAngles=[0.0, 9.167324, 9.167324], RotationAxis=[1.0, 1.0, 1.0],
              Interpolation="Linear")
motion = simple.TargetMotion(registrationName="TargetMotion1", Input=jackvti, **_TRACK)
# The target's surface, for the picture only: the moving mask's contour.
targetSurface = simple.Contour(registrationName="TargetSurface", Input=motion)
targetSurface.ContourBy = ["POINTS", "TargetMask"]
targetSurface.Isosurfaces = [0.5]
targetSurface.ComputeScalars = 0
field = simple.ImageToDriverField(registrationName="ImageToDriverField1", Input=motion)
field.MaskArray = ["POINTS", "TargetMask"]
# The seed on the still jack.
seed = simple.BubbleSeedOnTarget(registrationName="BubbleSeed1", Input=jackvti, Dimension=3)
# t = 0 ... 44 in 23 frames of 20 steps of 0.1: the bubble takes the jack
# by t = 20 and follows it from t = 30.
flow = simple.BubbleFlow(registrationName="BubbleFlow1", Input=seed, DriverField=field)
flow.StepsPerFrame = 20
flow.NumberOfFrames = 22

# ----------------------------------------------------------------
# setup the visualization in view 'renderView1'
# ----------------------------------------------------------------
# The target: its surface light gray and translucent, so the bubble shows
# through it.
targetDisplay = simple.Show(targetSurface, renderView1, "GeometryRepresentation")
targetDisplay.Representation = "Surface"
targetDisplay.ColorArrayName = ["POINTS", ""]
targetDisplay.AmbientColor = [0.78, 0.78, 0.78]
targetDisplay.DiffuseColor = [0.78, 0.78, 0.78]
targetDisplay.Opacity = 0.25

# The bubble preset: translucent, specular, the thin-film palette on the
# mean curvature H, its range fixed about H = 2 / R of the sphere of the
# jack's volume (47104 voxels, R = 22.4, H = 0.089): violet where the film
# is flatter than that sphere (the bars' faces), gold where it bends more
# (the bars' edges and corners).
flowDisplay = simple.Show(flow, renderView1, "GeometryRepresentation")
flowDisplay.Representation = "Surface"
simple.ColorBy(flowDisplay, ("POINTS", "Curvature"))
filmLUT = simple.GetColorTransferFunction("Curvature")
filmLUT.RGBPoints = [0.0536, 0.85, 0.55, 0.95,
                     0.0759, 0.35, 0.55, 0.95,
                     0.0893, 0.35, 0.85, 0.95,
                     0.1027, 0.55, 0.95, 0.55,
                     0.1339, 0.95, 0.85, 0.35]
filmLUT.AutomaticRescaleRangeMode = "Never"
filmLUT.RescaleTransferFunction(0.0536, 0.1339)
flowDisplay.SetScalarBarVisibility(renderView1, False)
flowDisplay.Opacity = 0.6
flowDisplay.Specular = 0.8
flowDisplay.SpecularPower = 60.0
flowDisplay.Interpolation = "Gouraud"

# The reader, the field and the seed stay in the pipeline browser but are
# not drawn.
simple.Hide(jackvti, renderView1)
simple.Hide(motion, renderView1)
simple.Hide(field, renderView1)
simple.Hide(seed, renderView1)

# A 3/4 perspective view from the +x, -y, +z side, z up, on the middle of
# the jack's path (51.5, 47.5, 47.5), a little farther than the still
# target's view (as ./scripts/demo --3d --motion frames it).
renderView1.CameraPosition = [164.6, -109.6, 144.9]
renderView1.CameraFocalPoint = [51.5, 47.5, 47.5]
renderView1.CameraViewUp = [0.0, 0.0, 1.0]
renderView1.CameraViewAngle = 30.0
renderView1.CameraParallelProjection = 0
renderView1.CenterOfRotation = [51.5, 47.5, 47.5]

# ----------------------------------------------------------------
# setup animation scene, tracks and keyframes
# ----------------------------------------------------------------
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
