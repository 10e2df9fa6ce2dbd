# ParaView Python state: connected 3D bubbles taking a torus, a shape one bubble cannot take.
# GUI check: foam3d-target
# GUI ways: state
#
# The target is Data/Targets3D/torus.vti, a 96 x 96 x 64 voxel mask
# (TargetMask) of a ring torus (ring radius 28, tube radius 10): genus 1, so
# a bubble grown from one sphere can never take it (Image To Driver Field
# warns). Foam Seed On Target fills it with 12 bubbles (a centroidal Voronoi
# tessellation of the inside voxels: twelve cells going around the ring,
# each with its voxels' volume as its target, shared walls between
# neighbours), started at 0.9 of the size about the torus's centre; Bubble
# Flow runs them as a 3D foam: surface tension on every film, each bubble's
# volume ramped to its target and then kept exactly, the driver field
# steering the outer films onto the torus. By the last frame the union of
# the bubbles takes the torus with its hole open (IoU 0.99+, Hausdorff under
# a voxel with Bubble Shape Metrics). Bubble Flow's Bubbles output is drawn
# translucent, each bubble in its own colour (BubbleId, the demo's palette),
# so the walls between them show; the target's surface (the TargetMask
# contour at 0.5) light gray and translucent, on a dark background, in a
# 3/4 perspective view.
#
# Laid out as the states ParaView itself writes (File > Save State, .py).
# Open it with
#   paraview --state=Data/Examples/bubbleflow_foam3d_target.py     (or File > Load State)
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

_NAME = "bubbleflow_foam3d_target"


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
_PROXIES = ("ImageToDriverField", "FoamSeedOnTarget", "BubbleFlow")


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
    layout1 = simple.CreateLayout(name="BubbleFlow 3D foam on a target")
    layout1.AssignView(0, renderView1)
simple.SetActiveView(renderView1)

# ----------------------------------------------------------------
# setup the data processing pipelines
# ----------------------------------------------------------------
torusvti = simple.XMLImageDataReader(registrationName="torus.vti", FileName=[
    os.path.join(_ROOT, "Data", "Targets3D", "torus.vti")])
torusvti.PointArrayStatus = ["TargetMask"]
# The target's surface, for the picture only.
targetSurface = simple.Contour(registrationName="TargetSurface", Input=torusvti)
targetSurface.ContourBy = ["POINTS", "TargetMask"]
targetSurface.Isosurfaces = [0.5]
targetSurface.ComputeScalars = 0
field = simple.ImageToDriverField(registrationName="ImageToDriverField1", Input=torusvti)
field.MaskArray = ["POINTS", "TargetMask"]
seed = simple.FoamSeedOnTarget(registrationName="FoamSeedOnTarget1", Input=field)
seed.NumberOfBubbles = 12
seed.SeedScale = 0.9
# The defaults' run (t = 0 ... 60) in 31 frames of 20 steps of 0.1: the
# volumes ramp to their targets by t = 20, the rest shows the foam holding.
flow = simple.BubbleFlow(registrationName="BubbleFlow1", Input=seed, DriverField=field)
flow.StepsPerFrame = 20
flow.NumberOfFrames = 30
flow.OutputMode = "Bubbles"

# ----------------------------------------------------------------
# setup the visualization in view 'renderView1'
# ----------------------------------------------------------------
# The target: its surface light gray and translucent, so the bubbles show
# through it.
targetDisplay = simple.Show(targetSurface, renderView1, "GeometryRepresentation")
targetDisplay.Representation = "Surface"
targetDisplay.ColorArrayName = ["POINTS", ""]
targetDisplay.AmbientColor = [0.78, 0.78, 0.78]
targetDisplay.DiffuseColor = [0.78, 0.78, 0.78]
targetDisplay.Opacity = 0.25

# The bubbles: one saturated colour each (BubbleId as categories, the
# demo's palette), translucent with a strong, tight highlight.
flowDisplay = simple.Show(flow, renderView1, "GeometryRepresentation")
flowDisplay.Representation = "Surface"
simple.ColorBy(flowDisplay, ("CELLS", "BubbleId"))
bubbleLUT = simple.GetColorTransferFunction("BubbleId")
bubbleLUT.InterpretValuesAsCategories = 1
_PALETTE = [(0.89, 0.10, 0.11), (0.20, 0.63, 0.17), (1.00, 0.50, 0.00), (0.60, 0.20, 0.75),
            (0.00, 0.60, 0.60), (0.85, 0.10, 0.60), (0.65, 0.33, 0.05), (0.75, 0.65, 0.00),
            (0.45, 0.75, 0.10), (0.90, 0.30, 0.40)]
bubbleLUT.Annotations = [str(v) for k in range(12) for v in (k, k)]
bubbleLUT.IndexedColors = [c for k in range(12) for c in _PALETTE[k % len(_PALETTE)]]
flowDisplay.SetScalarBarVisibility(renderView1, False)
flowDisplay.Opacity = 0.5
flowDisplay.Specular = 1.0
flowDisplay.SpecularPower = 100.0

# The reader, the field and the seed stay in the pipeline browser but are
# not drawn.
simple.Hide(torusvti, renderView1)
simple.Hide(field, renderView1)
simple.Hide(seed, renderView1)

# A 3/4 perspective view from the +x, -y, +z side, z up, on the torus's
# centre (47.5, 47.5, 31.5): the hole and the walls between the bubbles.
renderView1.CameraPosition = [140.0, -80.0, 120.0]
renderView1.CameraFocalPoint = [47.5, 47.5, 31.5]
renderView1.CameraViewUp = [0.0, 0.0, 1.0]
renderView1.CameraViewAngle = 30.0
renderView1.CameraParallelProjection = 0
renderView1.CenterOfRotation = [47.5, 47.5, 31.5]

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
