# ParaView Python state: a 3D soap bubble oscillating into a sphere.
# GUI check: surface
# GUI ways: state
#
# A sphere (ParaView's Sphere source) squashed into an ellipsoid of semi-axes
# 1.3 x 1 x 0.77 and triangulated is the bubble. Bubble Flow sees triangles
# spread in z and runs the 3D flow: surface tension pulls it toward a sphere
# of the same volume (kept exactly), and with little attenuation it
# overshoots and oscillates about it in the l = 2 mode, omega^2 =
# sigma (l - 1)(l + 2) / R^2 (METHOD.md section 7: about 4.5 time units per
# period here), slowly damped. It carries a soap film (SimulateFilm): 700 nm
# at mid-height, thinner toward the top, draining slowly under a small
# gravity along -z, stretched and gathered as the bubble oscillates. It is
# drawn with the soap-film preset: the film's own interference colour
# (FilmColor, Map Scalars off), translucent and strongly specular, on a dark
# background; seen from above, the bands are rings.
#
# Laid out as the states ParaView itself writes (File > Save State, .py).
# Open it with
#   paraview --state=Data/Examples/bubbleflow_3d.py     (or File > Load State)
#   paraview --script=Data/Examples/bubbleflow_3d.py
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

_NAME = "bubbleflow_3d"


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
_PROXIES = ("BubbleFlow",)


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
    layout1 = simple.CreateLayout(name="BubbleFlow 3D")
    layout1.AssignView(0, renderView1)
simple.SetActiveView(renderView1)

# ----------------------------------------------------------------
# setup the data processing pipelines
# ----------------------------------------------------------------
sphere = simple.Sphere(registrationName="Sphere1", Radius=1.0, ThetaResolution=48,
                       PhiResolution=32)
squash = simple.Transform(registrationName="Ellipsoid", Input=sphere)
squash.Transform = "Transform"
squash.Transform.Scale = [1.3, 1.0, 0.77]
triangles = simple.Triangulate(registrationName="Triangulate1", Input=squash)
# Little attenuation so the bubble overshoots: gamma = 0.3 against
# omega_2 = 1.4 per time unit. 4 steps of 0.05 per frame, 150 frames = 30
# time units, about 6.5 periods; the amplitude decays as exp(-gamma t / 2).
flow = simple.BubbleFlow(registrationName="BubbleFlow1", Input=triangles)
flow.Attenuation = 0.3
flow.TimeStep = 0.05
flow.StepsPerFrame = 4
flow.NumberOfFrames = 150
# The soap film: 700 nm at mid-height, 400 nm thinner per unit of height
# (390 nm at the top, 1010 at the bottom), draining under 0.02 per time^2
# (a 1 um film slides 0.02 units per time unit along the slope).
flow.SimulateFilm = 1
flow.InitialThickness = 700.0
flow.InitialThicknessGradient = -400.0
flow.Gravity = [0.0, 0.0, -0.02]

# ----------------------------------------------------------------
# setup the visualization in view 'renderView1'
# ----------------------------------------------------------------
# The soap-film preset: the film's interference colour as it is (FilmColor,
# unsigned char RGB, Map Scalars off: no colour map), translucent, a strong
# tight highlight.
flowDisplay = simple.Show(flow, renderView1, "GeometryRepresentation")
flowDisplay.Representation = "Surface"
simple.ColorBy(flowDisplay, ("POINTS", "FilmColor"))
flowDisplay.MapScalars = 0
flowDisplay.SetScalarBarVisibility(renderView1, False)
flowDisplay.Opacity = 0.45
flowDisplay.Specular = 1.0
flowDisplay.SpecularPower = 100.0
flowDisplay.Interpolation = "Gouraud"

# The source and its helpers stay in the pipeline browser but are not drawn.
simple.Hide(sphere, renderView1)
simple.Hide(squash, renderView1)
simple.Hide(triangles, renderView1)

# Looking down the z axis: the ellipsoid's long (x) and middle (y) axes in
# the picture, so its silhouette is 1.3 : 1 at first and round at the end.
renderView1.CameraPosition = [0.0, 0.0, 7.0]
renderView1.CameraFocalPoint = [0.0, 0.0, 0.0]
renderView1.CameraViewUp = [0.0, 1.0, 0.0]
renderView1.CameraViewAngle = 30.0
renderView1.CameraParallelProjection = 0
renderView1.CenterOfRotation = [0.0, 0.0, 0.0]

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
