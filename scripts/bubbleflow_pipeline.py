"""BubbleFlow from pvpython/pvbatch: the plugin's pipeline in a few calls.

Used by scripts/demo.py, scripts/bench_quality.py, scripts/batch.py and the
Python tests, so that every one of them runs exactly what a GUI user gets:

    import bubbleflow_pipeline as bf
    bf.load_plugin()
    p = bf.build_pipeline("Data/Targets/star.png")
    for t in p.flow.TimestepValues: ...

Everything here uses paraview.simple and the plugin's proxies only.
"""
import builtins
import json
import math
import os
import sys

from paraview import servermanager
from paraview import simple

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
DEFAULT_TARGET = os.path.join(ROOT, "Data", "Targets", "star.png")

# Named presets: property overrides of the Bubble Flow filter (and the driver
# field). "default" is the plugin's defaults; "paper" is the source paper's
# configuration: the blurred band's gradient as the force, no attenuation,
# and the target area imposed at once (no ramp). Its DrivingStrength, 10, is
# the largest of 10, 40 and 100 that does not wrinkle and blow up without
# attenuation on the suite (40 and 100 stop with a runaway error). The paper
# damps absolute velocities: no feed-forward of a moving target's velocity.
PRESETS = {
    "default": {"flow": {}, "field": {}},
    "paper": {
        "flow": {"ForceModel": "Gradient (source paper)", "Attenuation": 0.0,
                 "DrivingStrength": 10.0, "AreaRampTime": 0.0,
                 "TargetVelocityFeedForward": 0},
        "field": {"BandWidth": 4.0, "BlurSigma": 3.0},
    },
}


def plugin_path():
    """The built plugin: $BUBBLEFLOW_PLUGIN or build/lib/.../BubbleFlow.so."""
    env = os.environ.get("BUBBLEFLOW_PLUGIN")
    if env:
        return env
    build = os.environ.get("BUBBLEFLOW_BUILD", os.path.join(ROOT, "build"))
    return os.path.join(build, "lib", "paraview-5.11", "plugins", "BubbleFlow", "BubbleFlow.so")


_loaded = False


def load_plugin():
    """Loads the plugin once; its proxies become paraview.simple functions."""
    global _loaded
    if _loaded:
        return
    if hasattr(simple, "BubbleFlow"):
        # Already in this process (a satellite rank under mpiexec gets it from
        # rank 0's session): loading it again only logs "Plugin load failed".
        _loaded = True
        return
    path = plugin_path()
    if not os.path.exists(path):
        raise RuntimeError("BubbleFlow plugin not found at %s; run ./scripts/test or set "
                           "BUBBLEFLOW_PLUGIN" % path)
    simple.LoadPlugin(path, remote=False, ns=simple.__dict__)
    _loaded = True


class Pipeline(object):
    """reader -> field -> seed -> flow, all with the plugin's defaults."""

    def __init__(self, reader, field, seed, flow):
        self.reader = reader
        self.field = field
        self.seed = seed
        self.flow = flow

    @property
    def times(self):
        return list(self.flow.TimestepValues)


def check_image(path):
    """A clear message for a missing or unreadable image (None when fine)."""
    if not os.path.exists(path):
        return "target image '%s' does not exist" % path
    if not os.path.isfile(path):
        return "target image '%s' is not a file" % path
    if not os.access(path, os.R_OK):
        return "target image '%s' is not readable (check its permissions)" % path
    if os.path.getsize(path) == 0:
        return "target image '%s' is empty (0 bytes)" % path
    return None


def driver_field(target, preset="default", field_overrides=None):
    """Image To Driver Field of a target proxy with the preset's settings."""
    field = simple.ImageToDriverField(Input=target)
    for k, v in dict(PRESETS[preset]["field"], **(field_overrides or {})).items():
        setattr(field, k, v)
    return field


def bubble_flow(seed, field, preset="default", flow_overrides=None):
    """Bubble Flow from a seed (loops or a foam) steered by `field`."""
    flow = simple.BubbleFlow(Input=seed, DriverField=field)
    for k, v in dict(PRESETS[preset]["flow"], **(flow_overrides or {})).items():
        setattr(flow, k, v)
    return flow


def build_pipeline(image_path, preset="default", flow_overrides=None, field_overrides=None,
                   seed_overrides=None):
    load_plugin()
    reader = simple.TargetImageReader(FileName=os.path.abspath(image_path))
    field = driver_field(reader, preset, field_overrides)
    seed = simple.BubbleSeedOnTarget(Input=field)
    for k, v in (seed_overrides or {}).items():
        setattr(seed, k, v)
    flow = bubble_flow(seed, field, preset, flow_overrides)
    return Pipeline(reader, field, seed, flow)


# --- 3D targets: a voxel volume or a closed surface mesh ---------------------
#
#   .vti:           XMLImageDataReader (TargetMask) -> ImageToDriverField -> BubbleSeedOnTarget (Dimension 3) -> BubbleFlow
#   .stl/.obj/.ply: the mesh reader -> SurfaceToTargetVolume -> (the same)
#
# p.reader is the target volume (the reader, or Surface To Target Volume).

DEFAULT_TARGET_3D = os.path.join(ROOT, "Data", "Targets3D", "jack.vti")
VOLUME_EXTENSIONS = (".vti",)
MESH_EXTENSIONS = (".stl", ".obj", ".ply")


def check_target_3d(path):
    """A clear message for a 3D target that cannot be read (None when fine)."""
    problem = check_image(path)
    if problem:
        return problem.replace("target image", "3D target")
    ext = os.path.splitext(path)[1].lower()
    if ext not in VOLUME_EXTENSIONS + MESH_EXTENSIONS:
        return ("3D target '%s' has extension '%s'; give a voxel volume (.vti with a TargetMask "
                "point array) or a closed surface mesh (.stl, .obj, .ply)" % (path, ext))
    return None


def check_mesh(path):
    """Why the mesh file at `path` cannot be a target (Target Mesh Reader's
    check: truncated, garbage, huge counts, ...), or None when it reads.
    In this process (pvpython, pvbatch) the reader's own error report is
    held back, so the caller prints the message once."""
    load_plugin()
    reader = simple.TargetMeshReader(FileName=os.path.abspath(path))
    # An ErrorEvent observer takes the error instead of the output window
    # (vtkOutputWindowDisplayErrorText); ParaView turns the global warning
    # display back on for every request, so only observers can hold it.
    held = []
    algorithm = reader.GetClientSideObject()
    if algorithm is not None:
        for obj in (algorithm, algorithm.GetExecutive()):
            held.append((obj, obj.AddObserver("ErrorEvent", lambda *args: None)))
    try:
        reader.UpdatePipeline()
        reader.UpdatePropertyInformation()
        message = reader.GetProperty("FileCheckMessage").GetElement(0)
        empty = reader.GetDataInformation().GetNumberOfCells() == 0
    finally:
        for obj, tag in held:
            obj.RemoveObserver(tag)
        simple.Delete(reader)
    if message:
        return message
    if empty:
        return "'%s' holds no triangles; export the closed surface again" % path
    return None


def target_volume(path, volume_overrides=None):
    """The target volume proxy of a .vti mask or a closed mesh (voxelised by
    Surface To Target Volume with `volume_overrides`, e.g. Dimensions)."""
    load_plugin()
    path = os.path.abspath(path)
    ext = os.path.splitext(path)[1].lower()
    if ext in VOLUME_EXTENSIONS:
        return simple.XMLImageDataReader(FileName=[path])
    # The plugin's checked reader, never ParaView's own (VTK 9.2's binary
    # STL reader aborts the process on a file shorter than its header says).
    mesh = simple.TargetMeshReader(FileName=path)
    volume = simple.SurfaceToTargetVolume(Input=mesh)
    for k, v in (volume_overrides or {}).items():
        setattr(volume, k, v)
    return volume


def build_pipeline_3d(path, preset="default", flow_overrides=None, field_overrides=None,
                      seed_overrides=None, volume_overrides=None):
    """One 3D bubble seeded inside a 3D target and steered onto it."""
    target = target_volume(path, volume_overrides)
    field = driver_field(target, preset, field_overrides)
    seed = simple.BubbleSeedOnTarget(Input=field, Dimension=3)
    for k, v in (seed_overrides or {}).items():
        setattr(seed, k, v)
    flow = bubble_flow(seed, field, preset, flow_overrides)
    return Pipeline(target, field, seed, flow)


# Connected 3D bubbles (issue 19): the 3D foam starts at this fraction of
# the target's size about its centroid and grows back with the volume ramp.
# Measured with the defaults on Data/Targets3D (12 bubbles): 0.9 grows back
# into every target (union IoU >= 0.99); from the full size (1.0) nothing
# moves, so the demo shows the growth.
FOAM_SEED_SCALE_3D = 0.9


# A 3D word (./scripts/demo --3d --text): Text Target extruded (Depth) at a
# size that keeps the foam near 10^4 vertices per letter: capitals about 47
# voxels tall, strokes about 10 thick, 16 deep, 8 empty voxels around.
TEXT_3D = {"FontSize": 64, "Depth": 16, "Padding": 8}


def build_text_pipeline_3d(word, preset="default", text_overrides=None, flow_overrides=None,
                           seed_scale=FOAM_SEED_SCALE_3D):
    """A word as a 3D target (Text Target with Depth) taken by connected 3D
    bubbles: Foam Seed On Target asked for one bubble per letter (it gives
    a letter with counters three bubbles around each), each letter shrunk
    to `seed_scale` about its own centroid, Bubble Flow in Bubbles mode."""
    load_plugin()
    text = simple.TextTarget(Text=word, **dict(TEXT_3D, **(text_overrides or {})))
    text.UpdatePipeline()
    counts = servermanager.Fetch(text).GetFieldData().GetArray("ComponentCount")
    parts = int(counts.GetValue(0)) if counts is not None else 1  # none: Text Target failed
    field = driver_field(text, preset)
    seed = simple.FoamSeedOnTarget(Input=field, NumberOfBubbles=max(1, parts), SeedScale=seed_scale)
    flow = bubble_flow(seed, field, preset, dict({"OutputMode": "Bubbles"}, **(flow_overrides or {})))
    return Pipeline(text, field, seed, flow)


def build_foam_pipeline_3d(path, bubbles, seed_scale=FOAM_SEED_SCALE_3D, preset="default",
                           flow_overrides=None, field_overrides=None, seed_overrides=None,
                           volume_overrides=None):
    """`bubbles` connected 3D bubbles filling a 3D target (Foam Seed On
    Target's Voronoi foam of the inside voxels, started at `seed_scale` of
    its size) and steered onto it; Bubble Flow in Bubbles mode (BubbleId)."""
    target = target_volume(path, volume_overrides)
    field = driver_field(target, preset, field_overrides)
    seed = simple.FoamSeedOnTarget(Input=field, NumberOfBubbles=int(bubbles), SeedScale=seed_scale)
    for k, v in (seed_overrides or {}).items():
        setattr(seed, k, v)
    flow = bubble_flow(seed, field, preset, dict({"OutputMode": "Bubbles"}, **(flow_overrides or {})))
    return Pipeline(target, field, seed, flow)


# --- Many bubbles: a foam filling a target, a word of bubbles ----------------
#
#   foam: TargetImageReader -> ImageToDriverField -> FoamSeedOnTarget (SeedScale) -> BubbleFlow
#   text: TextTarget -> ImageToDriverField -> FoamSeedOnTarget (one bubble per part, three per
#         hole) -> each letter shrunk about its centroid (text_foam.py) -> BubbleFlow
#
# Bubble Flow's output is in Bubbles mode (BubbleId per loop); Bubble Shape
# Metrics judges the union of the bubbles.

# The foam demo starts at this fraction of the target's size (about its
# area centroid) and grows back with the area ramp, so the growth shows.
# 0.9 is the smallest the flow's defaults grow back into the star with 6 and
# 10 bubbles; from 0.85 (10 bubbles) or 0.6 (8-12 bubbles on the star, heart
# and comb) the growing foam wrinkles and the flow stops (issue 11).
FOAM_SEED_SCALE = 0.9

# Saturated colours, one per bubble (cycled): none is gray, white or the
# single-bubble blue, so pictures tell bubbles from the target and the
# background, and ParaView's blue active-view frame stays distinct.
BUBBLE_PALETTE = [
    (0.89, 0.10, 0.11), (0.20, 0.63, 0.17), (1.00, 0.50, 0.00), (0.60, 0.20, 0.75),
    (0.00, 0.60, 0.60), (0.85, 0.10, 0.60), (0.65, 0.33, 0.05), (0.75, 0.65, 0.00),
    (0.45, 0.75, 0.10), (0.90, 0.30, 0.40),
]


def build_foam_pipeline(image_path, bubbles, seed_scale=FOAM_SEED_SCALE, preset="default",
                        flow_overrides=None, field_overrides=None, seed_overrides=None):
    """`bubbles` bubbles filling a target image (Foam Seed's centroidal
    Voronoi foam, started at `seed_scale` of its size) flowing into it."""
    load_plugin()
    reader = simple.TargetImageReader(FileName=os.path.abspath(image_path))
    field = driver_field(reader, preset, field_overrides)
    seed = simple.FoamSeedOnTarget(Input=field, NumberOfBubbles=int(bubbles), SeedScale=seed_scale)
    for k, v in (seed_overrides or {}).items():
        setattr(seed, k, v)
    flow = bubble_flow(seed, field, preset, dict({"OutputMode": "Bubbles"}, **(flow_overrides or {})))
    return Pipeline(reader, field, seed, flow)


def build_text_pipeline(word, preset="default", text_overrides=None, flow_overrides=None,
                        field_overrides=None, seed_overrides=None, seed_scale=FOAM_SEED_SCALE):
    """A word rendered by Text Target with its counters open (FillHoles off,
    the default): one bubble for a letter without holes, a small foam (three
    bubbles per hole) around a letter with holes, all from one Foam Seed On
    Target asked for one bubble per part and each letter shrunk to
    `seed_scale` about its own centroid (text_foam.py says why). p.reader is
    the Text Target (its TargetMask and PixelSize as a reader's), p.seed the
    shrunk foam the flow starts from, p.foam_seed the Foam Seed."""
    import text_foam
    load_plugin()
    text = simple.TextTarget(Text=word)
    for k, v in (text_overrides or {}).items():
        setattr(text, k, v)
    field = driver_field(text, preset, field_overrides)
    counts = servermanager.Fetch(text).GetFieldData().GetArray("ComponentCount")
    parts = int(counts.GetValue(0)) if counts is not None else 1  # none: Text Target failed
    foam = simple.FoamSeedOnTarget(Input=field, NumberOfBubbles=max(1, parts), SeedScale=1.0)
    for k, v in (seed_overrides or {}).items():
        setattr(foam, k, v)
    foam.UpdatePipeline()
    seed = simple.PVTrivialProducer()
    seed.GetClientSideObject().SetOutput(text_foam.shrink_parts(servermanager.Fetch(foam), seed_scale))
    flow = bubble_flow(seed, field, preset, dict({"OutputMode": "Bubbles"}, **(flow_overrides or {})))
    p = Pipeline(text, field, seed, flow)
    p.foam_seed = foam
    return p


def colour_by_bubble(display, count, array="BubbleId"):
    """Colours a representation of Bubble Flow's output by cell array
    `array` (BubbleId, or Regions in Films mode) with a categorical map of
    BUBBLE_PALETTE, one annotated value per bubble 0 .. count-1."""
    simple.ColorBy(display, ("CELLS", array))
    lut = simple.GetColorTransferFunction(array)
    lut.InterpretValuesAsCategories = 1
    values = range(builtins.max(1, int(count)))
    lut.Annotations = [str(v) for k in values for v in (k, k)]
    lut.IndexedColors = [c for k in values for c in BUBBLE_PALETTE[k % len(BUBBLE_PALETTE)]]
    return lut


def union_centroid(loops):
    """Area centroid of the union of non-overlapping loops (a foam's bubbles)."""
    cx = cy = total = 0.0
    for pts in loops:
        (x, y), a = area_centroid(pts)
        cx += a * x
        cy += a * y
        total += a
    return (cx / total, cy / total) if total else (0.0, 0.0)


def bubble_areas(poly):
    """(Area, TargetArea) per cell of Bubble Flow's Bubbles output."""
    cd = poly.GetCellData()
    a, t = cd.GetArray("Area"), cd.GetArray("TargetArea")
    if a is None or t is None:
        return []
    return [(a.GetValue(k), t.GetValue(k)) for k in range(a.GetNumberOfTuples())]


def fetch(proxy, t=None):
    """The proxy's output at time t (gathered to the client under MPI)."""
    if t is not None:
        proxy.UpdatePipeline(t)
    return servermanager.Fetch(proxy)


def loops_of(poly):
    """List of (N,2) point lists, one per closed polyline of a vtkPolyData."""
    from vtkmodules.vtkCommonCore import vtkIdList
    out = []
    lines = poly.GetLines()
    ids = vtkIdList()
    lines.InitTraversal()
    while lines.GetNextCell(ids):
        n = ids.GetNumberOfIds()
        pts = [poly.GetPoint(ids.GetId(i))[:2] for i in range(n)]
        if n > 1 and ids.GetId(0) == ids.GetId(n - 1):
            pts = pts[:-1]
        out.append(pts)
    return out


def area_centroid(pts):
    a = cx = cy = 0.0
    n = len(pts)
    for i in range(n):
        x0, y0 = pts[i]
        x1, y1 = pts[(i + 1) % n]
        c = x0 * y1 - x1 * y0
        a += c
        cx += (x0 + x1) * c
        cy += (y0 + y1) * c
    if a == 0:
        return (0.0, 0.0), 0.0
    return (cx / (3 * a), cy / (3 * a)), 0.5 * a


def shape_metrics(pipeline, t):
    """Bubble Shape Metrics of the flow at time t, as a dict."""
    m = simple.BubbleShapeMetrics(Input=pipeline.flow, Target=pipeline.field)
    m.UpdatePipeline(t)
    table = servermanager.Fetch(m)
    out = {}
    for i in range(table.GetNumberOfColumns()):
        col = table.GetColumn(i)
        out[table.GetColumnName(i)] = col.GetValue(0) if col.GetNumberOfTuples() else float("nan")
    simple.Delete(m)
    return out


def jitter(centroids, times, fraction=0.2):
    """RMS speed of the centroid (a 2D area centroid or a 3D volume
    centroid) over the last `fraction` of the frames, world units per time
    unit."""
    n = len(centroids)
    first = builtins.max(1, int(math.floor(n * (1.0 - fraction))))
    speeds = []
    for k in range(first, n):
        dt = times[k] - times[k - 1]
        if dt <= 0:
            continue
        d2 = sum((a - b) * (a - b) for a, b in zip(centroids[k], centroids[k - 1]))
        speeds.append(d2 / (dt * dt))
    return math.sqrt(sum(speeds) / len(speeds)) if speeds else 0.0


def surface_centroid(poly):
    """(centroid, volume) of a closed triangle surface, from the signed
    tetrahedra of its triangles with the origin ((0, 0, 0), 0 when it
    encloses no volume)."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    import numpy
    pts = vtk_to_numpy(poly.GetPoints().GetData()).astype(float)
    conn = vtk_to_numpy(poly.GetPolys().GetConnectivityArray()).reshape(-1, 3)
    a, b, c = pts[conn[:, 0]], pts[conn[:, 1]], pts[conn[:, 2]]
    v = numpy.einsum("ij,ij->i", a, numpy.cross(b, c)) / 6.0
    total = v.sum()
    if total == 0:
        return (0.0, 0.0, 0.0), 0.0
    return tuple((v[:, None] * (a + b + c)).sum(axis=0) / (4.0 * total)), total


# Debian 12's expat security update (reparse deferral) breaks VTK 9.2's
# reader on raw or encoded *appended* XML data; inline base64 ("Binary")
# round-trips. Every XML file BubbleFlow writes uses it.
XML_WRITE_OPTIONS = {"DataMode": "Binary"}


def write_json(path, obj):
    with open(path, "w") as f:
        json.dump(obj, f, indent=2, sort_keys=True)
        f.write("\n")


def log(msg):
    sys.stdout.write("[bubbleflow] %s\n" % msg)
    sys.stdout.flush()


# --- Targets in time: morphs through keyframed images, moving targets -------
#
# Both build the same chain with a temporal target in front of the field:
#
#   morph:  TargetImageReader(NAME.png.series) -> ImageToDriverField -> BubbleFlow
#   motion: TargetImageReader -> TargetMotion -> ImageToDriverField -> BubbleFlow
#
# and keep the proxies that look at the target at other times apart from the
# ones the flow reads (one output asked for two times gives both the last).

# The single-target goals a keyframe is judged by (README, Shape control).
KEYFRAME_GOALS = {"iou": 0.97, "hausdorff_px": 3.0}

# Morph timing, time units: each keyframe is held for MORPH_HOLD, then
# blended into the next over MORPH_BLEND (Linear; Hold switches at the next
# keyframe's start). 40 covers the area ramp (AreaRampTime 20) and the
# settling; with these values every ordered pair of the nine shipped targets
# (72) meets the goals at the end of the second hold, with Hold and Linear.
MORPH_HOLD = 40.0
MORPH_BLEND = 10.0

# Target Motion demo path: a capture phase (the seed grows into the still
# target, IoU >= 0.95 by t = 24 on the whole suite), then keyframes 40 apart:
# 30 px right, 60 px left while turning 45 degrees, 30 px right back to the
# middle. Smooth interpolation: 1.1 px per time unit on average, at most
# 2.25 (the middle leg), 1.1 degrees per time unit. 256-pixel targets stay
# inside their image all the way (the star's tips are 99 px from its
# centroid).
MOTION_CAPTURE = 30.0
MOTION_KEYFRAMES = {
    "times": [0.0, 40.0, 80.0, 120.0],          # after the capture phase
    "offsets": [0.0, 0.0, 0.0, 30.0, 0.0, 0.0, -30.0, 0.0, 0.0, 0.0, 0.0, 0.0],  # x, y, z
    "angles": [0.0, 0.0, 45.0, 45.0],
    "scales": [1.0, 1.0, 1.0, 1.0],
}


class TemporalPipeline(Pipeline):
    """A Pipeline whose target changes in time. `reader` is the temporal
    target the field is computed from (the series reader, or Target Motion
    for a motion); `source` the still image reader(s); `keyframes` a list of
    dicts (index, time, ...) at which the bubble is judged."""

    def __init__(self, reader, field, seed, flow, keyframes, kind):
        Pipeline.__init__(self, reader, field, seed, flow)
        self.keyframes = keyframes
        self.kind = kind
        self.extra = {}


def frame_interval(flow):
    """Simulation time between two frames of a Bubble Flow proxy."""
    return flow.StepsPerFrame * flow.TimeStep


def frame_time_at_or_before(times, t, eps=1e-9):
    """The last frame time <= t (the first frame when none)."""
    best = times[0]
    for s in times:
        if s <= t + eps:
            best = s
    return best


def morph_keyframes(images, hold=MORPH_HOLD, blend=MORPH_BLEND):
    """Keyframe k of a morph through `images`: shown from start = k (hold +
    blend) to end = start + hold, then blended into k + 1 over `blend`.
    `time` (the end of the hold) is where the bubble is judged."""
    out = []
    for k, image in enumerate(images):
        start = k * (hold + blend)
        out.append({"index": k, "image": os.path.abspath(image), "start": start,
                    "end": start + hold, "time": start + hold})
    return out


def morph_series_entries(keyframes, blend=MORPH_BLEND):
    """The `files` of a NAME.png.series for the keyframes: each image at the
    start and at the end of its hold (so Linear holds it and blends only
    between holds; Hold switches at the next keyframe's start)."""
    files = []
    for i, kf in enumerate(keyframes):
        files.append({"name": kf["image"], "time": kf["start"]})
        if blend > 0 or i == len(keyframes) - 1:
            files.append({"name": kf["image"], "time": kf["end"]})
    return files


def write_morph_series(path, images, hold=MORPH_HOLD, blend=MORPH_BLEND):
    """Writes the .series file (ParaView's file-series JSON, absolute image
    names) of a morph and returns its keyframes."""
    keyframes = morph_keyframes(images, hold, blend)
    with open(path, "w") as f:
        json.dump({"file-series-version": "1.0", "files": morph_series_entries(keyframes, blend)},
                  f, indent=1)
        f.write("\n")
    return keyframes


def build_temporal_pipeline(target, seed_target, preset="default", interpolation=None,
                            flow_overrides=None, field_overrides=None, end_time=None, bubbles=0):
    """Image To Driver Field -> Bubble Flow on a temporal `target` proxy (a
    series reader, Target Motion, Text Target, ...), the seed placed on
    `seed_target` (a still image proxy: the first keyframe; None: the field
    itself, read at its first time). The frames reach
    `end_time` (default: the field's time range, CoverFieldTimeRange).
    `bubbles` > 0: a foam of that many bubbles (Foam Seed On Target at
    FOAM_SEED_SCALE, Bubble Flow in Bubbles mode) instead of one bubble.
    Returns (field, seed, flow)."""
    load_plugin()
    cfg = PRESETS[preset]
    field = simple.ImageToDriverField(Input=target)
    # explicit: the array domain may pick another array of a temporal input
    field.MaskArray = ["POINTS", "TargetMask"]
    for k, v in dict(cfg["field"], **(field_overrides or {})).items():
        setattr(field, k, v)
    seed_input = seed_target if seed_target is not None else field
    if bubbles > 0:
        seed = simple.FoamSeedOnTarget(Input=seed_input, NumberOfBubbles=int(bubbles),
                                       SeedScale=FOAM_SEED_SCALE)
    else:
        seed = simple.BubbleSeedOnTarget(Input=seed_input)
    flow = simple.BubbleFlow(Input=seed, DriverField=field)
    if bubbles > 0:
        flow.OutputMode = "Bubbles"
    if interpolation is not None:
        flow.TargetInterpolation = interpolation
    for k, v in dict(cfg["flow"], **(flow_overrides or {})).items():
        setattr(flow, k, v)
    if end_time is not None:
        flow.NumberOfFrames = int(math.ceil(end_time / frame_interval(flow) - 1e-9))
    flow.UpdatePipelineInformation()  # TimestepValues for the frames just set
    return field, seed, flow


def build_morph_pipeline(images, series_path, hold=MORPH_HOLD, blend=MORPH_BLEND,
                         interpolation="Linear", preset="default", flow_overrides=None,
                         field_overrides=None):
    """A morph through `images` (two or more, one size): writes the series
    file at `series_path` (NAME.png.series), reads it with Target Image
    Reader, and runs the flow through it with TargetInterpolation
    `interpolation` ("Hold" or "Linear"). The seed is placed on the first
    image. p.keyframes[k]["target"] is a reader of image k alone (the
    metrics' target at the end of its hold); p.extra["display"] a second
    reader of the series, for pictures."""
    load_plugin()
    keyframes = write_morph_series(series_path, images, hold, blend)
    reader = simple.TargetImageReader(FileName=os.path.abspath(series_path))
    alone = [simple.TargetImageReader(FileName=kf["image"]) for kf in keyframes]
    field, seed, flow = build_temporal_pipeline(reader, alone[0], preset, interpolation,
                                                flow_overrides, field_overrides,
                                                end_time=keyframes[-1]["end"])
    for kf, r in zip(keyframes, alone):
        kf["target"] = r
    p = TemporalPipeline(reader, field, seed, flow, keyframes, "morph")
    p.extra["series"] = os.path.abspath(series_path)
    p.extra["display"] = simple.TargetImageReader(FileName=os.path.abspath(series_path))
    return p


def build_motion_pipeline(image_path, times=None, offsets=None, angles=None, scales=None,
                          interpolation="Smooth", preset="default", flow_overrides=None,
                          field_overrides=None, capture=MOTION_CAPTURE, bubbles=0):
    """A target moved by Target Motion: `times` (absolute; default
    MOTION_KEYFRAMES' times after `capture`), `offsets` (x, y, z per keyframe; z ignored for an image),
    `angles` (degrees), `scales`. p.extra["mask"] is a second Target Motion
    with the same keyframes (the moving mask for metrics and pictures);
    `bubbles` > 0: a foam of that many bubbles (build_temporal_pipeline)."""
    load_plugin()
    if times is None:
        times = [capture + t for t in MOTION_KEYFRAMES["times"]]
        offsets = MOTION_KEYFRAMES["offsets"] if offsets is None else offsets
        angles = MOTION_KEYFRAMES["angles"] if angles is None else angles
        scales = MOTION_KEYFRAMES["scales"] if scales is None else scales
    track = {"KeyframeTimes": list(times), "KeyframeOffsets": list(offsets or []),
             "KeyframeAngles": list(angles or []), "KeyframeScales": list(scales or []),
             "Interpolation": interpolation}
    reader = simple.TargetImageReader(FileName=os.path.abspath(image_path))
    motion = simple.TargetMotion(Input=reader, **track)
    field, seed, flow = build_temporal_pipeline(motion, None, preset, None, flow_overrides,
                                                field_overrides, end_time=times[-1], bubbles=bubbles)
    keyframes = []
    for k, t in enumerate(times):
        kf = {"index": k, "time": float(t)}
        if offsets:
            kf["offset"] = [float(offsets[3 * k]), float(offsets[3 * k + 1])]
        if angles:
            kf["angle_deg"] = float(angles[k])
        if scales:
            kf["scale"] = float(scales[k])
        keyframes.append(kf)
    p = TemporalPipeline(motion, field, seed, flow, keyframes, "motion")
    p.extra["image"] = reader
    p.extra["mask"] = simple.TargetMotion(Input=reader, **track)
    p.extra["track"] = track
    return p


def metrics_against(flow, target, t):
    """Bubble Shape Metrics of `flow` at time t against any target image
    proxy (a reader of one keyframe, a second Target Motion, ...), a dict."""
    m = simple.BubbleShapeMetrics(Input=flow, Target=target)
    m.UpdatePipeline(t)
    table = servermanager.Fetch(m)
    out = {}
    for i in range(table.GetNumberOfColumns()):
        col = table.GetColumn(i)
        out[table.GetColumnName(i)] = col.GetValue(0) if col.GetNumberOfTuples() else float("nan")
    simple.Delete(m)
    return out


def keyframe_result(m, goals=KEYFRAME_GOALS):
    """metrics_against's dict as a keyframe's metrics, with the goals met."""
    iou = m.get("IoU", float("nan"))
    hd = m.get("HausdorffDistance", float("nan"))
    met = {"iou": bool(iou >= goals["iou"]), "hausdorff_px": bool(hd <= goals["hausdorff_px"])}
    return {"iou": iou, "hausdorff_px": hd, "mean_distance_px": m.get("MeanDistance"),
            "area_error": m.get("AreaError"), "max_corner_gap_px": m.get("MaxCornerGap"),
            "goals_met": met, "met": all(met.values())}


def motion_pose(mask, t):
    """Target Motion's pose at time t: (centre of the moved target, offset,
    angle in radians, scale); the centre is where the still target's Center
    (its area centroid by default) has moved to."""
    img = fetch(mask, t)
    fd = img.GetFieldData()
    pose = fd.GetArray("TargetMotionPose")
    center = fd.GetArray("TargetMotionCenter")
    o = (pose.GetValue(0), pose.GetValue(1))
    c = (center.GetValue(0) + o[0], center.GetValue(1) + o[1])
    return c, o, pose.GetValue(2), pose.GetValue(3)
