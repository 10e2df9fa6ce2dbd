# ParaView Python state: a 3D foam, the symmetric triple bubble relaxing to
# Plateau's laws.
# GUI check: foam3d
# GUI ways: state
#
# Foam Seed with Dimension 3 splits three overlapping balls (radius 1, their
# centres 0.85 from the axis) by their power diagram: three spherical caps
# and three small flat walls that meet the caps at about 47 degrees. Bubble Flow
# (no DriverField: a free foam) runs the 3D foam flow: surface tension on
# every film, each bubble's volume kept exactly, the Plateau borders free.
# The films turn until they meet in threes at 120 degrees along every
# border and the inner border's two ends hold four borders at the
# tetrahedral angle (METHOD.md section 8). The films carry a soap film
# (SimulateFilm, issue 22): 800 nm at mid-height, thicker below, draining
# under a weak gravity through the Plateau borders, drawn with the
# soap-film preset of bubbleflow_3d.py (the interference colour FilmColor,
# Map Scalars off, translucent, a strong tight highlight) so the inner
# walls show; the Plateau borders (the edges shared by three films: Feature
# Edges with only non-manifold edges) are drawn as gold tubes.
#
# Laid out as the states ParaView itself writes (File > Save State, .py).
# Open it with
#   paraview --state=Data/Examples/bubbleflow_foam3d.py     (or File > Load State)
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

_NAME = "bubbleflow_foam3d"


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
_PROXIES = ("FoamSeed", "BubbleFlow")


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
    layout1 = simple.CreateLayout(name="BubbleFlow 3D foam")
    layout1.AssignView(0, renderView1)
simple.SetActiveView(renderView1)

# ----------------------------------------------------------------
# setup the data processing pipelines
# ----------------------------------------------------------------
# Three balls in a triangle about the z axis (centres 0.85 from it, 1.47
# apart): the symmetric triple bubble, its walls small at first.
seed = simple.FoamSeed(registrationName="FoamSeed1", Dimension=3,
                       Centers=[0.85, 0.0, 0.0, -0.425, 0.7361216, 0.0, -0.425, -0.7361216, 0.0],
                       Radii=[1.0, 1.0, 1.0], EdgeLength=0.1)
# 2 steps of 0.1 per frame, 60 frames = 12 time units: the films reach
# 120 degrees in about 5 (the relaxation of the flow's defaults).
flow = simple.BubbleFlow(registrationName="BubbleFlow1", Input=seed)
flow.OutputMode = "Films"
flow.StepsPerFrame = 2
flow.NumberOfFrames = 60
# The soap film: 800 nm at mid-height, 300 nm thinner per unit of height
# (500 nm at the top, 1100 at the bottom), draining under 0.02 per time^2.
# (No film near 350 nm: its first-order yellow would read as the gold of
# the borders to the GUI check, xgui.foam3d.)
flow.SimulateFilm = 1
flow.InitialThickness = 800.0
flow.InitialThicknessGradient = -300.0
flow.Gravity = [0.0, 0.0, -0.02]
# The Plateau borders: the edges three films share.
borders = simple.FeatureEdges(registrationName="PlateauBorders", Input=flow)
borders.BoundaryEdges = 0
borders.FeatureEdges = 0
borders.NonManifoldEdges = 1
borders.ManifoldEdges = 0
tubes = simple.Tube(registrationName="BorderTubes", Input=borders)
tubes.Radius = 0.018
tubes.NumberofSides = 12

# ----------------------------------------------------------------
# setup the visualization in view 'renderView1'
# ----------------------------------------------------------------
# The soap-film preset: the film's interference colour as it is (FilmColor,
# unsigned char RGB, Map Scalars off: no colour map), translucent (0.3 here,
# not the single bubble's 0.45: the borders behind the films must show), a
# strong tight highlight.
flowDisplay = simple.Show(flow, renderView1, "GeometryRepresentation")
flowDisplay.Representation = "Surface"
simple.ColorBy(flowDisplay, ("POINTS", "FilmColor"))
flowDisplay.MapScalars = 0
flowDisplay.SetScalarBarVisibility(renderView1, False)
flowDisplay.Opacity = 0.3
flowDisplay.Specular = 1.0
flowDisplay.SpecularPower = 100.0
flowDisplay.Interpolation = "Gouraud"

tubeDisplay = simple.Show(tubes, renderView1, "GeometryRepresentation")
simple.ColorBy(tubeDisplay, None)
tubeDisplay.AmbientColor = [1.0, 0.78, 0.15]
tubeDisplay.DiffuseColor = [1.0, 0.78, 0.15]
tubeDisplay.Specular = 0.4
# Lit from within too, so a border behind one or two films still reads as
# gold through their interference colours.
tubeDisplay.Ambient = 0.5

simple.Hide(seed, renderView1)
simple.Hide(borders, renderView1)

# An oblique view: the three outer borders, the inner border along z and
# the walls between them all in sight.
renderView1.CameraPosition = [4.7, -3.4, 3.8]
renderView1.CameraFocalPoint = [0.0, 0.0, 0.0]
renderView1.CameraViewUp = [0.0, 0.0, 1.0]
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
