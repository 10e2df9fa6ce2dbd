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


def build_pipeline(image_path, preset="default", flow_overrides=None, field_overrides=None):
    load_plugin()
    cfg = PRESETS[preset]
    reader = simple.TargetImageReader(FileName=os.path.abspath(image_path))
    field = simple.ImageToDriverField(Input=reader)
    for k, v in dict(cfg["field"], **(field_overrides or {})).items():
        setattr(field, k, v)
    seed = simple.BubbleSeed(Target=field)
    flow = simple.BubbleFlow(Input=seed, DriverField=field)
    for k, v in dict(cfg["flow"], **(flow_overrides or {})).items():
        setattr(flow, k, v)
    return Pipeline(reader, field, seed, flow)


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
    """RMS speed of the area centroid over the last `fraction` of the frames,
    world units per time unit."""
    n = len(centroids)
    first = builtins.max(1, int(math.floor(n * (1.0 - fraction))))
    speeds = []
    for k in range(first, n):
        dt = times[k] - times[k - 1]
        if dt <= 0:
            continue
        dx = centroids[k][0] - centroids[k - 1][0]
        dy = centroids[k][1] - centroids[k - 1][1]
        speeds.append((dx * dx + dy * dy) / (dt * dt))
    return math.sqrt(sum(speeds) / len(speeds)) if speeds else 0.0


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
