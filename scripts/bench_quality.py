"""Shape-control quality on the target suite (METHOD.md section 4).

Runs every target in Data/Targets through the plugin's pipeline (seed placed
on the target exactly as ./scripts/demo does) for each preset, and reports
per target: IoU, symmetric Hausdorff and mean distance (px), relative area
error, largest convex-corner gap (px), jitter (RMS centroid speed over the
last 20 % of frames, px per time unit), and the simulated and wall time
until IoU first reaches 0.95. Writes quality.json and quality.md, and
quality_iou.png: IoU against simulated time for every target, one panel per
preset (the per-frame IoU series are also in quality.json as "iou_series").

Usage (through ./scripts/bench-quality, which builds first):
  bench_quality.py [--out DIR] [--presets default,paper] [--set P=V] [--field-set P=V] [--seed-set P=V]
                   [--foam N[,N...]] [--foam-targets NAME,...] [--foam-scale S] [--text WORD[,WORD...]]
                   [--plot PATH] [targets...]
  bench_quality.py --3d [--unseen] [--end-time T] [--presets ...] [--out DIR] [targets...]

--foam 6,12 adds foam rows: each of the --foam-targets (default: FOAM_TARGETS)
filled with N bubbles by Foam Seed, started at the demo's SeedScale
(bubbleflow_pipeline.FOAM_SEED_SCALE; --foam-scale S for another) and grown back. --text Hi,BUBBLE adds
word rows: the word drawn by Text Target at its defaults, counters open, one
bubble per letter without holes and three around each counter (the
pipelines of ./scripts/demo --foam / --text). Both use the
default preset; Bubble Shape Metrics judges such a row by the union of its
bubbles (the outer films), the jitter is the union's centroid, and two more
columns give the bubble count and the worst bubble's own area error
|A - TargetArea| / TargetArea (a goal too, <= 0.1 %). --presets none leaves
the single-bubble rows out.

--plot PATH writes the plot to PATH as well (e.g. Data/Gallery/quality_iou.png,
the copy README shows).

--tracking instead follows moving targets (Target Motion, METHOD.md section 5):
each target, still until t = 25 while the bubble takes it, then translated at
2 px per time unit (20 px right, 40 px back, 20 px right again, t = 25..65)
or turned at 0.05 rad per time unit (t = 25..45), with the default preset
(feed-forward on), the default preset without the feed-forward, and the
paper preset. Rows: IoU with the moving mask during the motion (minimum and
mean over the frames from 3 time units after the motion starts), the area
centroid's lag behind the target's (mean, px) against the theory gamma u /
V_f of a bubble damped on its absolute velocity (and its discrete-time value,
with the damping rate (1 - exp(-gamma dt)) / dt of a step), and the wall
time. With --foam N[,N...], foam rows too (variant "foam N"): N bubbles of
Foam Seed (SeedScale 0.9, as ./scripts/demo --foam) on the same moving
targets with the defaults, judged by the union of the bubbles (IoU, and the
lag of the union's area centroid). Writes tracking.json and tracking.md.

--3d instead runs 3D targets (issue 13): every Data/Targets3D/*.vti, or the
.vti / .stl / .obj / .ply targets given (bubbleflow_pipeline.build_pipeline_3d:
a sphere seeded at the target's deepest voxel, grown to its volume), for the
presets default, paper and paper+ramp (the paper preset with the defaults'
volume ramp, see PRESET_VARIANTS_3D), to --end-time (default END_TIME_3D).
Per row, from Bubble Shape Metrics in voxels: IoU of the voxel centres inside
the surface with the mask, symmetric Hausdorff and mean surface distance,
relative volume error, the largest convex-corner gap; jitter as in 2D (RMS
speed of the volume centroid over the last 20 % of the frames, voxels per
time unit) and the surface jitter (RMS distance of each frame's vertices to
the previous frame's surface per time unit, the same frames); simulated
time and the flow's wall time to IoU 0.95; the final vertex count. A
target whose TargetGenus is above 0 (a torus) is reported "not takeable"
and not judged. --unseen runs shapes not in the repository instead, made in
OUT/unseen3d (write_unseen_targets). Writes quality3d[_unseen].{json,md} and
quality3d[_unseen]_iou.png. --3d --foam 12 instead fills every target with
12 connected bubbles (bubbleflow_pipeline.build_foam_pipeline_3d, as
./scripts/demo --3d --foam: SeedScale FOAM_SEED_SCALE_3D unless --foam-scale)
for each preset, judged by the union of the bubbles (the torus is takeable
then), with the worst bubble's volume error: quality3d_foam.{json,md}.
"""
import argparse
import glob
import math
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bubbleflow_pipeline as bf  # noqa: E402

from paraview import servermanager, simple  # noqa: E402

# The goals of the shape-control issue; a row meets them when every one holds.
GOALS = {"iou": (">=", 0.97), "hausdorff_px": ("<=", 3.0), "area_error": ("<=", 1e-3),
         "jitter_px_per_time": ("<=", 0.01), "max_corner_gap_px": ("<=", 2.0)}


# Many-bubble rows also hold every bubble at its own area.
BUBBLE_AREA_GOAL = ("max_bubble_area_error", 1e-3)

# Foam rows of --foam: the shapes one bubble finds hardest (long teeth, the
# spiral band, fingers, the S) beside the star and the heart.
FOAM_TARGETS = ("star", "heart", "comb", "spiral", "hand", "letter_S")


def meets(row):
    fails = []
    goals = list(GOALS.items())
    if row.get("bubbles", 1) != 1 or row.get("kind", "single") != "single":
        goals.append((BUBBLE_AREA_GOAL[0], ("<=", BUBBLE_AREA_GOAL[1])))
    for key, (op, limit) in goals:
        v = row.get(key)
        ok = v is not None and not (isinstance(v, float) and math.isnan(v)) and (
            v >= limit if op == ">=" else v <= limit)
        if not ok:
            fails.append(key)
    return fails


def run_target(path, preset, overrides=None, field_overrides=None, seed_overrides=None):
    """One single-bubble row: Bubble Seed On Target (Target Inset by default)."""
    start = time.time()
    p = bf.build_pipeline(path, preset=preset, flow_overrides=overrides,
                          field_overrides=field_overrides, seed_overrides=seed_overrides)
    info = {"target": os.path.splitext(os.path.basename(path))[0], "preset": preset, "kind": "single",
            "seed": "Bubble Seed On Target, %s" % str(p.seed.SeedShape).strip("'\"")}
    return measure(p, info, start, union=False)


def run_foam(path, bubbles, seed_scale=bf.FOAM_SEED_SCALE, overrides=None, field_overrides=None):
    """One foam row: `bubbles` bubbles filling the target (Foam Seed), started
    at `seed_scale` of its size (default the demo's), default preset."""
    start = time.time()
    p = bf.build_foam_pipeline(path, bubbles, seed_scale=seed_scale, flow_overrides=overrides,
                               field_overrides=field_overrides)
    info = {"target": os.path.splitext(os.path.basename(path))[0], "preset": "default",
            "kind": "foam %d" % bubbles, "requested_bubbles": bubbles, "seed_scale": seed_scale}
    return measure(p, info, start, union=True)


def run_text(word, overrides=None, field_overrides=None):
    """One word row: Text Target at its defaults (counters open), one bubble
    per letter without holes and three around each counter, judged against
    the glyph mask with its counters (the pipeline of ./scripts/demo --text)."""
    start = time.time()
    p = bf.build_text_pipeline(word, flow_overrides=overrides, field_overrides=field_overrides)
    info = {"target": "text %s" % word, "preset": "default", "kind": "text", "word": word}
    return measure(p, info, start, union=True)


def measure(p, info, start, union):
    """Plays pipeline `p` and returns its row (info + the metrics). `union`:
    several bubbles, judged by their union (centroid of the union, bubble
    count and worst per-bubble area error from Bubble Flow's Area and
    TargetArea cell arrays)."""
    metrics = simple.BubbleShapeMetrics(Input=p.flow, Target=p.field)
    try:
        p.seed.UpdatePipeline()
        if p.seed.GetDataInformation().GetNumberOfPoints() == 0:
            raise RuntimeError("the seed is empty (see the error above)")
        return dict(info, **play(p, metrics, start, union))
    finally:
        for proxy in (metrics, p.flow, p.seed, p.field, p.reader):
            simple.Delete(proxy)


def play(p, metrics, start, union):
    times = p.times
    pixel = p.reader.PixelSize
    centroids = []
    t95 = wall95 = None
    last = None
    series = []  # (t, IoU) per frame: the curve of quality_iou.png
    for t in times:
        p.flow.UpdatePipeline(t)
        metrics.UpdatePipeline(t)
        table = servermanager.Fetch(metrics)
        row = {table.GetColumnName(i): table.GetColumn(i).GetValue(0)
               for i in range(table.GetNumberOfColumns()) if table.GetColumn(i).GetNumberOfTuples()}
        poly = bf.fetch(p.flow, t)
        loops = bf.loops_of(poly)
        if not loops:
            e = RuntimeError("the simulation stopped at t = %g" % t)
            e.iou_series = series  # the plot still shows the run up to the stop
            raise e
        centroids.append(bf.union_centroid(loops) if union else bf.area_centroid(loops[0])[0])
        series.append([t, row.get("IoU", float("nan"))])
        if t95 is None and row.get("IoU", 0.0) >= 0.95:
            t95, wall95 = t, time.time() - start
        last = row
    areas = bf.bubble_areas(poly)
    errors = [abs(a - ta) / ta for a, ta in areas if ta]
    return {
        "iou": last.get("IoU"),
        "hausdorff_px": last.get("HausdorffDistance"),
        "mean_distance_px": last.get("MeanDistance"),
        "area_error": last.get("AreaError"),
        "max_corner_gap_px": last.get("MaxCornerGap") if last.get("CornerCount", 0) > 0 else 0.0,
        "corners": int(last.get("CornerCount", 0)),
        "jitter_px_per_time": bf.jitter(centroids, times) / pixel,
        "time_to_iou95": t95,
        "wall_to_iou95_s": wall95,
        "simulated_time": times[-1],
        "wall_time_s": time.time() - start,
        "bubbles": len(areas) if areas else len(loops),
        "max_bubble_area_error": max(errors) if errors else None,
        "iou_series": series,
    }


def failed_row(info, error):
    """The row of a run the solver (or a bad input) stopped."""
    nan = float("nan")
    return dict(info, failed=str(error), iou=nan, hausdorff_px=nan, mean_distance_px=nan,
                area_error=nan, max_corner_gap_px=nan, corners=0, jitter_px_per_time=nan,
                time_to_iou95=None, wall_to_iou95_s=None, simulated_time=None, wall_time_s=nan,
                bubbles=info.get("requested_bubbles"), max_bubble_area_error=None,
                iou_series=getattr(error, "iou_series", []))


def fmt(v, spec):
    if v is None:
        return "never"
    if isinstance(v, float) and math.isnan(v):
        return "nan"
    return spec % v


def markdown(rows):
    head = ("| target | preset | seed | bubbles | IoU | Hausdorff px | mean px | area err | "
            "worst bubble area err | corner gap px | "
            "jitter px/t | t(IoU 0.95) | wall(IoU 0.95) s | wall s | goals |")
    lines = [head, "|" + "---|" * 15]
    for r in rows:
        fails = meets(r)
        lines.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            r["target"], r["preset"], seed_label(r),
            "%d" % r["bubbles"] if r.get("bubbles") is not None else "-",
            fmt(r["iou"], "%.4f"), fmt(r["hausdorff_px"], "%.2f"),
            fmt(r["mean_distance_px"], "%.2f"), fmt(r["area_error"], "%.1e"),
            fmt(r.get("max_bubble_area_error"), "%.1e") if r.get("max_bubble_area_error") is not None
            else "-",
            fmt(r["max_corner_gap_px"], "%.2f") if r["corners"] else "-",
            fmt(r["jitter_px_per_time"], "%.1e"), fmt(r["time_to_iou95"], "%.1f"),
            fmt(r["wall_to_iou95_s"], "%.2f"), fmt(r["wall_time_s"], "%.1f"),
            "met" if not fails else ("failed: " + r["failed"] if r.get("failed")
                                     else "missed: " + ", ".join(fails))))
    return "\n".join(lines) + "\n"


def seed_label(r):
    kind = r.get("kind", "single")
    if kind == "text":
        return "Foam Seed On Target: 1 per letter, 3 per counter, x%g" % bf.FOAM_SEED_SCALE
    if kind.startswith("foam"):
        return "Foam Seed On Target x%g" % r.get("seed_scale", bf.FOAM_SEED_SCALE)
    return r.get("seed", "Bubble Seed")


def panel_of(r):
    """The plot panel of a row: the preset, or the many-bubble kind."""
    kind = r.get("kind", "single")
    if kind == "3d":
        return "3D, preset: %s" % r["preset"]
    return "one bubble, preset: %s" % r["preset"] if kind == "single" else (
        "%d-bubble foams, SeedScale %g" % (r["requested_bubbles"], r["seed_scale"]) if kind.startswith("foam") else "words (one bubble per letter)")


def plot_iou(rows, paths, goal=GOALS["iou"][1]):
    """IoU against simulated time, one panel per preset (and per foam size,
    and one for the words), three to a row, one line per target in the same
    colour in every panel, so a preset's failures show as curves that never
    reach the goal line."""
    import matplotlib
    matplotlib.use("Agg")  # no display needed: bench-quality runs without Xvfb
    import matplotlib.pyplot as plt

    panels = []
    for r in rows:
        if panel_of(r) not in panels:
            panels.append(panel_of(r))
    targets = sorted({r["target"] for r in rows})
    cmap = plt.get_cmap("tab20" if len(targets) > 10 else "tab10")
    colours = {name: cmap(i % cmap.N) for i, name in enumerate(targets)}
    ncols = min(3, len(panels))
    nrows = (len(panels) + ncols - 1) // ncols
    fig, axes = plt.subplots(nrows, ncols, figsize=(5.2 * ncols + 1.4, 4.0 * nrows), dpi=100,
                             sharey=True, squeeze=False)
    for k, ax in enumerate(axes.flat):
        if k >= len(panels):
            ax.set_visible(False)
            continue
        panel = panels[k]
        for r in rows:
            if panel_of(r) != panel or not r.get("iou_series"):
                continue
            t = [s[0] for s in r["iou_series"]]
            iou = [s[1] for s in r["iou_series"]]
            ax.plot(t, iou, color=colours[r["target"]], lw=1.6)
            if r.get("failed"):  # a run the solver stopped: mark where
                ax.plot(t[-1:], iou[-1:], "x", color=colours[r["target"]], ms=7)
        ax.axhline(goal, color="0.4", lw=0.8, ls="--")
        ax.text(0.99, goal, "goal %.2f" % goal, color="0.3", fontsize=8, ha="right", va="top",
                transform=ax.get_yaxis_transform())
        ax.set_title(panel)
        ax.set_xlabel("simulated time")
        ax.set_ylim(0.0, 1.02)
        ax.grid(True, color="0.9")
        if k % ncols == 0:
            ax.set_ylabel("IoU with the target (union of the bubbles)")
    # One legend for all panels: the colours mean the same target everywhere.
    handles = [plt.Line2D([], [], color=colours[name], lw=1.6) for name in targets]
    fig.legend(handles, targets, loc="center right", fontsize=9, frameon=False)
    fig.tight_layout(rect=(0, 0, 1.0 - 1.4 / fig.get_figwidth(), 1))
    for path in paths:
        if os.path.dirname(path):
            os.makedirs(os.path.dirname(path), exist_ok=True)
        fig.savefig(path)
    plt.close(fig)


# Moving targets of --tracking: Target Motion keyframes and the speed (px per
# time unit) of the translation.
TRACKING_MOTIONS = {
    "translate": {"KeyframeTimes": [0, 25, 35, 55, 65],
                  "KeyframeOffsets": [0, 0, 0, 0, 0, 0, 20, 0, 0, -20, 0, 0, 0, 0, 0],
                  "KeyframeAngles": [],
                  "speed": 2.0, "start": 25.0, "end": 65.0},
    "rotate": {"KeyframeTimes": [0, 25, 45], "KeyframeOffsets": [],
               "KeyframeAngles": [0, 0, math.degrees(1.0)], "speed": 0.0, "start": 25.0, "end": 45.0},
}
TRACKING_VARIANTS = (("feed-forward", "default", {}),
                     ("no feed-forward", "default", {"TargetVelocityFeedForward": 0}),
                     ("paper", "paper", {}))


def run_tracking(path, motion_name, variant, bubbles=0):
    """One moving-target row (see --tracking); `bubbles` > 0: a foam of that
    many bubbles (Foam Seed at bf.FOAM_SEED_SCALE) judged by its union."""
    start = time.time()
    label, preset, extra = variant
    motion = TRACKING_MOTIONS[motion_name]
    keys = {k: motion[k] for k in ("KeyframeTimes", "KeyframeOffsets", "KeyframeAngles")}
    cfg = bf.PRESETS[preset]
    reader = simple.TargetImageReader(FileName=os.path.abspath(path))
    moving = simple.TargetMotion(Input=reader, **keys)
    field = simple.ImageToDriverField(Input=moving)
    for k, v in cfg["field"].items():
        setattr(field, k, v)
    if bubbles > 0:
        seed = simple.FoamSeedOnTarget(Input=field, NumberOfBubbles=int(bubbles), SeedScale=bf.FOAM_SEED_SCALE)
        extra = dict(extra, OutputMode="Bubbles")
    else:
        seed = simple.BubbleSeedOnTarget(Input=field)
    flow = simple.BubbleFlow(Input=seed, DriverField=field)
    for k, v in dict(cfg["flow"], **extra).items():
        setattr(flow, k, v)
    # The mask to compare with, from its own Target Motion (one output asked
    # for two times in one update would give both the last one).
    mask = simple.TargetMotion(Input=reader, **keys)
    metrics = simple.BubbleShapeMetrics(Input=flow, Target=mask)
    # the target's area centroid is Target Motion's centre (CenterMode Target centroid)
    mask.UpdatePipeline(0.0)
    centre = servermanager.Fetch(mask).GetFieldData().GetArray("TargetMotionCenter")
    c0 = (centre.GetValue(0), centre.GetValue(1))
    ious, lags = [], []
    for t in flow.TimestepValues:
        if t < motion["start"] + 3.0 or t > motion["end"]:
            continue
        metrics.UpdatePipeline(t)
        table = servermanager.Fetch(metrics)
        column = table.GetColumnByName("IoU") if table else None
        loops = bf.loops_of(bf.fetch(flow, t))
        if column is None or not loops:
            # the flow's own error (printed above) stopped it, e.g. a bubble
            # that wrinkled: a failed row, not a crash of the whole table
            for proxy in (metrics, mask, flow, seed, field, moving, reader):
                simple.Delete(proxy)
            raise RuntimeError("the simulation stopped before t = %g (its error above)" % t)
        ious.append(column.GetValue(0))
        (bx, by) = bf.union_centroid(loops) if bubbles > 0 else bf.area_centroid(loops[0])[0]
        mask.UpdatePipeline(t)
        fd = servermanager.Fetch(mask).GetFieldData()
        pose, vel = fd.GetArray("TargetMotionPose"), fd.GetArray("TargetMotionVelocity")
        tx, ty = c0[0] + pose.GetValue(0), c0[1] + pose.GetValue(1)
        vx, vy = vel.GetValue(0), vel.GetValue(1)
        speed = math.hypot(vx, vy)
        # lag: behind the target along its motion (translation); distance otherwise
        lags.append(((tx - bx) * vx + (ty - by) * vy) / speed if speed > 0 else math.hypot(tx - bx, ty - by))
    # The lag of METHOD.md section 5 (Region force, damping on the absolute
    # velocity), continuous and with the discrete damping rate of a step.
    theory = discrete = None
    settings = dict(cfg["flow"], **extra)
    if (motion["speed"] > 0 and not settings.get("TargetVelocityFeedForward", 1)
            and "ForceModel" not in settings):
        gamma, vf, dt = flow.Attenuation, flow.DrivingStrength, flow.TimeStep
        theory = gamma * motion["speed"] / vf
        discrete = (1.0 - math.exp(-gamma * dt)) / dt * motion["speed"] / vf
    row = {"target": os.path.splitext(os.path.basename(path))[0], "motion": motion_name,
           "variant": label, "iou_min": min(ious), "iou_mean": sum(ious) / len(ious),
           "lag_px": sum(lags) / len(lags), "lag_theory_px": theory, "lag_theory_discrete_px": discrete,
           "wall_time_s": time.time() - start}
    for proxy in (metrics, mask, flow, seed, field, moving, reader):
        simple.Delete(proxy)
    return row


def tracking_markdown(rows):
    lines = ["| target | motion | variant | IoU min | IoU mean | centroid lag px | "
             "theory gamma u / V_f px | discrete theory px | wall s |",
             "|" + "---|" * 9]
    for r in rows:
        theory = [fmt(r.get(k), "%.2f") if r.get(k) is not None else "-"
                  for k in ("lag_theory_px", "lag_theory_discrete_px")]
        lines.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            r["target"], r["motion"], r["variant"], fmt(r.get("iou_min"), "%.4f"),
            fmt(r.get("iou_mean"), "%.4f"), fmt(r.get("lag_px"), "%.2f"), theory[0], theory[1],
            fmt(r.get("wall_time_s"), "%.1f")) + (" failed: %s |" % r["failed"] if r.get("failed") else ""))
    return "\n".join(lines) + "\n"


def main_tracking(args):
    names = args.targets or [os.path.join(bf.ROOT, "Data", "Targets", n + ".png")
                             for n in ("circle", "ellipse", "square", "star", "heart")]
    rows = []
    foams = [int(n) for n in args.foam.split(",") if n] if args.foam else []
    for path in names:
        for motion_name in ("translate", "rotate"):
            runs = [(v, 0) for v in TRACKING_VARIANTS] + [
                (("foam %d" % n, "default", {}), n) for n in foams]
            for variant, bubbles in runs:
                try:
                    r = run_tracking(path, motion_name, variant, bubbles)
                except RuntimeError as e:
                    r = {"target": os.path.splitext(os.path.basename(path))[0], "motion": motion_name,
                         "variant": variant[0], "failed": str(e)}
                rows.append(r)
                bf.log("%-8s %-9s %-15s IoU min %s mean %s lag %s px" % (
                    r["target"], motion_name, variant[0], fmt(r.get("iou_min"), "%.4f"),
                    fmt(r.get("iou_mean"), "%.4f"), fmt(r.get("lag_px"), "%.2f")))
    bf.write_json(os.path.join(args.out, "tracking.json"), rows)
    md = tracking_markdown(rows)
    with open(os.path.join(args.out, "tracking.md"), "w") as f:
        f.write(md)
    sys.stdout.write("\n" + md)
    return 0


# --- 3D targets (--3d, issue 13) ----------------------------------------------
#
# One bubble per 3D target (a .vti TargetMask volume, or a closed .stl/.obj/.ply
# voxelised by Surface To Target Volume), the pipeline of
# bubbleflow_pipeline.build_pipeline_3d. Bubble Shape Metrics measures the
# surface against the mask in voxels (ShapeMetrics3D.h).

GOALS_3D = {"iou": (">=", 0.95), "hausdorff_vox": ("<=", 2.0), "volume_error": ("<=", 1e-3),
            "jitter_vox_per_time": ("<=", 0.01)}
# Simulated end time of a 3D run. The volume ramp ends at t = 20
# (AreaRampTime); measured with the defaults, the shipped targets reach IoU
# 0.95 at t = 16..26 (the S last) and their IoU changes by less than 2e-4
# from t = 30 to 40, so the jitter over the last 20 % of the frames (t =
# 32..40) measures a settled bubble, with margin for slower shapes.
END_TIME_3D = 40.0
# Bench-only variants of --3d's presets: (preset, Bubble Flow overrides).
# The paper preset imposes the target volume at once; in 3D the seed is a
# sphere of a few per cent of the target's volume (2D seeds are the target's
# outline pulled in), so "paper+ramp" gives the paper's Gradient force the
# defaults' volume ramp, to tell the force from the missing ramp.
PRESET_VARIANTS_3D = {"paper+ramp": ("paper", {"AreaRampTime": 20.0})}


def meets_3d(row):
    if row.get("genus") and row.get("kind") != "3d-foam":
        return ["not takeable: genus %d" % row["genus"]]
    fails = []
    for key, (op, limit) in GOALS_3D.items():
        v = row.get(key)
        ok = v is not None and not (isinstance(v, float) and math.isnan(v)) and (
            v >= limit if op == ">=" else v <= limit)
        if not ok:
            fails.append(key)
    return fails


def surface_displacement(poly, previous):
    """RMS distance of `poly`'s vertices to the `previous` frame's surface."""
    import numpy
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkFiltersGeneral import vtkDistancePolyDataFilter
    dist = vtkDistancePolyDataFilter()
    dist.SetInputData(0, poly)
    dist.SetInputData(1, previous)
    dist.SignedDistanceOff()
    dist.ComputeSecondDistanceOff()
    dist.Update()
    d = vtk_to_numpy(dist.GetOutput().GetPointData().GetArray("Distance")).astype(float)
    return float(numpy.sqrt(numpy.mean(d * d)))


def copy_poly(poly):
    from vtkmodules.vtkCommonDataModel import vtkPolyData
    out = vtkPolyData()
    out.DeepCopy(poly)
    return out


def run_target_3d(path, preset, end_time, overrides=None, field_overrides=None,
                  seed_overrides=None, volume_overrides=None, name=None):
    """One 3D row: the bubble at the frames to `end_time`, judged at the last."""
    start = time.time()
    p = bf.build_pipeline_3d(path, preset, dict({"NumberOfFrames": 1}, **(overrides or {})),
                             field_overrides, seed_overrides, volume_overrides)
    p.flow.NumberOfFrames = int(math.ceil(end_time / bf.frame_interval(p.flow) - 1e-9))
    p.flow.UpdatePipelineInformation()
    info = {"target": name or os.path.splitext(os.path.basename(path))[0], "preset": preset,
            "kind": "3d"}
    metrics = simple.BubbleShapeMetrics(Input=p.flow, Target=p.field)
    try:
        p.field.UpdatePipeline()
        fd = servermanager.Fetch(p.field).GetFieldData()
        genus = fd.GetArray("TargetGenus")
        volume = fd.GetArray("TargetVolume")
        info["genus"] = int(genus.GetValue(0)) if genus is not None else None
        info["target_volume_vox"] = volume.GetValue(0) if volume is not None else None
        p.seed.UpdatePipeline()
        if p.seed.GetDataInformation().GetNumberOfPoints() == 0:
            raise RuntimeError("the seed is empty (see the error above)")
        return dict(info, **play_3d(p, metrics, start))
    except RuntimeError as e:
        e.info = info  # the failed row keeps the target's genus and volume
        raise
    finally:
        for proxy in (metrics, p.flow, p.seed, p.field, p.reader):
            simple.Delete(proxy)


def run_foam_3d(path, bubbles, preset, end_time, seed_scale=bf.FOAM_SEED_SCALE_3D, overrides=None,
                field_overrides=None):
    """One 3D foam row: `bubbles` connected bubbles filling the target
    (bubbleflow_pipeline.build_foam_pipeline_3d, as ./scripts/demo --3d
    --foam), judged by the union of the bubbles at the last frame."""
    start = time.time()
    p = bf.build_foam_pipeline_3d(path, bubbles, seed_scale, preset,
                                  dict({"NumberOfFrames": 1}, **(overrides or {})), field_overrides)
    p.flow.NumberOfFrames = int(math.ceil(end_time / bf.frame_interval(p.flow) - 1e-9))
    p.flow.UpdatePipelineInformation()
    info = {"target": os.path.splitext(os.path.basename(path))[0], "preset": preset, "kind": "3d-foam",
            "seed": "foam %d" % bubbles, "seed_scale": seed_scale}
    metrics = simple.BubbleShapeMetrics(Input=p.flow, Target=p.field)
    try:
        p.seed.UpdatePipeline()
        if p.seed.GetDataInformation().GetNumberOfPoints() == 0:
            raise RuntimeError("the foam seed is empty (see the error above)")
        row = dict(info, **play_3d(p, metrics, start))
        row["bubbles"] = bubbles
        return row
    except RuntimeError as e:
        e.info = info
        raise
    finally:
        for proxy in (metrics, p.flow, p.seed, p.field, p.reader):
            simple.Delete(proxy)


def play_3d(p, metrics, start, fraction=0.2, stride=5):
    """Plays a 3D pipeline. Bubble Shape Metrics runs at every frame until
    IoU 0.95 and then every `stride` frames and at the last (it costs more
    than a frame of the flow); the centroids and the surface displacement
    are taken at every frame. wall_to_iou95_s counts the flow's updates only."""
    times = p.times
    spacing = servermanager.Fetch(p.field).GetSpacing()[0]
    first_jitter = max(1, int(math.floor(len(times) * (1.0 - fraction))))
    centroids, series, shifts = [], [], []
    t95 = wall95 = None
    last = previous = poly = None
    flow_wall = 0.0
    for k, t in enumerate(times):
        tick = time.time()
        p.flow.UpdatePipeline(t)
        flow_wall += time.time() - tick
        poly = bf.fetch(p.flow, t)
        if poly.GetNumberOfPolys() == 0:
            e = RuntimeError("the simulation stopped at t = %g" % t)
            e.iou_series = series
            raise e
        if t95 is None or k % stride == 0 or k == len(times) - 1:
            metrics.UpdatePipeline(t)
            table = servermanager.Fetch(metrics)
            row = {table.GetColumnName(i): table.GetColumn(i).GetValue(0)
                   for i in range(table.GetNumberOfColumns()) if table.GetColumn(i).GetNumberOfTuples()}
            if not row:
                b = poly.GetBounds()
                size = tuple((b[2 * a + 1] - b[2 * a]) / spacing for a in range(3))
                message = ("no metrics at t = %g: Bubble Shape Metrics refused the surface (its error "
                           "above: self-intersecting); %d vertices, extent %.0f x %.0f x %.0f voxels"
                           % ((t, poly.GetNumberOfPoints()) + size))
                if series:  # the last frame it measured
                    message += "; IoU %.4f at t = %g" % (series[-1][1], series[-1][0])
                e = RuntimeError(message)
                e.iou_series = series
                raise e
            series.append([t, row.get("IoU", float("nan"))])
            if t95 is None and row.get("IoU", 0.0) >= 0.95:
                t95, wall95 = t, flow_wall
            last = row
        centroids.append(bf.surface_centroid(poly)[0])
        if k >= first_jitter and previous is not None and t > times[k - 1]:
            shifts.append(surface_displacement(poly, previous) / (t - times[k - 1]))
        if k >= first_jitter - 1:
            previous = copy_poly(poly)
    return {
        "iou": last.get("IoU"),
        "hausdorff_vox": last.get("HausdorffDistance"),
        "mean_distance_vox": last.get("MeanDistance"),
        "volume_error": last.get("VolumeError"),
        "worst_bubble_volume_error": last.get("WorstBubbleVolumeError"),
        "max_corner_gap_vox": last.get("MaxCornerGap") if last.get("CornerCount", 0) > 0 else 0.0,
        "corners": int(last.get("CornerCount", 0)),
        "jitter_vox_per_time": bf.jitter(centroids, times, fraction) / spacing,
        "surface_jitter_vox_per_time": (math.sqrt(sum(s * s for s in shifts) / len(shifts)) / spacing
                                        if shifts else None),
        "time_to_iou95": t95,
        "wall_to_iou95_s": wall95,
        "simulated_time": times[-1],
        "flow_wall_time_s": flow_wall,
        "wall_time_s": time.time() - start,
        "vertices": poly.GetNumberOfPoints(),
        "bubbles": 1,
        "iou_series": series,
    }


def failed_row_3d(info, error):
    nan = float("nan")
    return dict(info, failed=str(error), iou=nan, hausdorff_vox=nan, mean_distance_vox=nan,
                volume_error=nan, max_corner_gap_vox=nan, corners=0, jitter_vox_per_time=nan,
                surface_jitter_vox_per_time=None, time_to_iou95=None, wall_to_iou95_s=None,
                simulated_time=None, wall_time_s=nan, flow_wall_time_s=None, vertices=None, bubbles=1,
                iou_series=getattr(error, "iou_series", []))


def markdown_3d(rows):
    lines = ["| target | preset | IoU | Hausdorff vox | mean vox | volume err | corner gap vox | "
             "jitter vox/t | surface jitter vox/t | t(IoU 0.95) | flow wall(IoU 0.95) s | vertices | "
             "flow wall s | goals |", "|" + "---|" * 14]
    for r in rows:
        fails = meets_3d(r)
        single = r.get("kind") != "3d-foam"
        if r.get("failed") and not (r.get("genus") and single):
            verdict = "failed: " + r["failed"]
        elif r.get("genus") and single:
            verdict = fails[0] + " (not judged)"
            if r.get("failed"):
                verdict += "; " + r["failed"]
        else:
            verdict = "met" if not fails else "missed: " + ", ".join(fails)
        lines.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            r["target"] + (" (%s)" % r["seed"] if r.get("seed") else ""), r["preset"], fmt(r["iou"], "%.4f"), fmt(r["hausdorff_vox"], "%.2f"),
            fmt(r["mean_distance_vox"], "%.3f"), fmt(r["volume_error"], "%.1e"),
            fmt(r["max_corner_gap_vox"], "%.2f") if r["corners"] else "-",
            fmt(r["jitter_vox_per_time"], "%.1e"),
            fmt(r.get("surface_jitter_vox_per_time"), "%.1e"),
            fmt(r["time_to_iou95"], "%.0f"), fmt(r["wall_to_iou95_s"], "%.1f"),
            "%d" % r["vertices"] if r.get("vertices") else "-", fmt(r.get("flow_wall_time_s"), "%.1f"),
            verdict))
    return "\n".join(lines) + "\n"


# Shapes of --unseen: none is in Data/Targets3D and none was tuned for. Each a
# mask by voxel centres (spacing 1, origin 0) as make-targets-3d makes its
# own, except the star prism, written as an STL and voxelised by Surface To
# Target Volume at its default Dimensions.
def _unseen_masks():
    import numpy

    def grid(n):
        z, y, x = numpy.mgrid[0:n[2], 0:n[1], 0:n[0]].astype(float)
        return x, y, z

    shapes = {}
    x, y, z = grid((80, 80, 80))
    c = 39.5
    # regular tetrahedron, circumradius 32: four half-spaces n_i . p <= 32/3
    normals = numpy.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]]) / math.sqrt(3.0)
    inside = numpy.ones(x.shape, bool)
    for nx, ny, nz in normals:
        inside &= -(nx * (x - c) + ny * (y - c) + nz * (z - c)) <= 32.0 / 3.0
    shapes["tetrahedron"] = inside
    # ellipsoid, semi-axes 30, 18, 12
    shapes["ellipsoid"] = ((x - c) / 30) ** 2 + ((y - c) / 18) ** 2 + ((z - c) / 12) ** 2 <= 1
    # cube of side 36 turned 30 degrees about z, then 20 about x
    a, b = math.radians(30), math.radians(20)
    u = math.cos(a) * (x - c) + math.sin(a) * (y - c)
    v = -math.sin(a) * (x - c) + math.cos(a) * (y - c)
    w = z - c
    v, w = math.cos(b) * v + math.sin(b) * w, -math.sin(b) * v + math.cos(b) * w
    shapes["rotated_cube"] = (abs(u) < 18) & (abs(v) < 18) & (abs(w) < 18)
    # plus sign (arms 14 wide, 60 across) extruded 20 along z
    shapes["plus_prism"] = (((abs(x - c) < 7) & (abs(y - c) < 30)) | ((abs(y - c) < 7) & (abs(x - c) < 30))) \
        & (abs(z - c) < 10)
    # L-bracket: two 12-thick plates 56 x 32, meeting at a right angle
    x, y, z = grid((72, 72, 48))
    shapes["l_bracket"] = (x >= 8) & (x < 64) & (z >= 8) & (z < 40) & \
        (((y >= 8) & (y < 20)) | ((x >= 8) & (x < 20) & (y >= 8) & (y < 60)))
    # dumbbell: balls r = 16 at x = 24 and 72, a bar of radius 6 between
    x, y, z = grid((96, 48, 48))
    r2 = (y - 23.5) ** 2 + (z - 23.5) ** 2
    shapes["dumbbell"] = ((x - 24) ** 2 + r2 <= 256) | ((x - 72) ** 2 + r2 <= 256) | \
        ((r2 <= 36) & (x >= 24) & (x <= 72))
    return shapes


def write_unseen_targets(directory):
    """The --unseen shapes in `directory`: NAME.vti masks and star_prism.stl."""
    import numpy
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOXML import vtkXMLImageDataWriter
    os.makedirs(directory, exist_ok=True)
    paths = []
    for name, mask in sorted(_unseen_masks().items()):
        image = vtkImageData()
        image.SetDimensions(mask.shape[2], mask.shape[1], mask.shape[0])
        array = numpy_to_vtk(mask.astype(numpy.uint8).ravel(), deep=1)
        array.SetName("TargetMask")
        image.GetPointData().SetScalars(array)
        writer = vtkXMLImageDataWriter()
        writer.SetFileName(os.path.join(directory, name + ".vti"))
        writer.SetInputData(image)
        writer.SetDataModeToBinary()  # see bf.XML_WRITE_OPTIONS
        writer.Write()
        paths.append(writer.GetFileName())
    paths.append(write_star_prism_stl(os.path.join(directory, "star_prism.stl")))
    return paths


def write_star_prism_stl(path, tips=5, outer=30.0, inner=13.0, height=24.0):
    """A five-pointed star extruded `height`: a closed triangle mesh (STL)."""
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
    from vtkmodules.vtkIOGeometry import vtkSTLWriter
    ring = [(outer if k % 2 == 0 else inner, math.pi / 2 + k * math.pi / tips) for k in range(2 * tips)]
    n = len(ring)
    points = vtkPoints()
    for zc in (0.0, height):
        for r, a in ring:
            points.InsertNextPoint(r * math.cos(a), r * math.sin(a), zc)
        points.InsertNextPoint(0.0, 0.0, zc)  # cap centre: the star is star-shaped about it
    tris = vtkCellArray()
    bottom, top = n, 2 * n + 1
    for k in range(n):
        k1 = (k + 1) % n
        tris.InsertNextCell(3, [bottom, k1, k])                      # bottom cap, facing -z
        tris.InsertNextCell(3, [top, n + 1 + k, n + 1 + k1])         # top cap, facing +z
        tris.InsertNextCell(3, [k, k1, n + 1 + k1])                  # side
        tris.InsertNextCell(3, [k, n + 1 + k1, n + 1 + k])
    poly = vtkPolyData()
    poly.SetPoints(points)
    poly.SetPolys(tris)
    writer = vtkSTLWriter()
    writer.SetFileName(path)
    writer.SetInputData(poly)
    writer.SetFileTypeToBinary()
    writer.Write()
    return path


def run_foam_rows_3d(args, targets, foams, presets, overrides, field_overrides):
    """--3d --foam N[,N...]: every target filled with N connected bubbles."""
    rows = []
    for path in targets:
        for n in foams:
            for preset in presets:
                info = {"target": os.path.splitext(os.path.basename(path))[0], "preset": preset,
                        "kind": "3d-foam", "seed": "foam %d" % n}
                try:
                    r = run_foam_3d(path, n, preset, args.end_time, args.foam_scale_3d, overrides,
                                    field_overrides)
                except RuntimeError as e:
                    r = failed_row_3d(dict(getattr(e, "info", info)), e)
                    bf.log("%-12s foam %d %-8s FAILED: %s" % (info["target"], n, preset, e))
                else:
                    bf.log("%-12s foam %d %-8s IoU %.4f  H %.2f vox  worst bubble volume %.1e  %d vertices "
                           "(%.1f s)" % (r["target"], n, preset, r["iou"], r["hausdorff_vox"],
                                         r["worst_bubble_volume_error"] or float("nan"), r["vertices"],
                                         r["wall_time_s"]))
                rows.append(r)
                bf.write_json(os.path.join(args.out, "quality3d.partial.json"), rows)
    return rows


def finish_3d(args, rows, name="quality3d_foam"):
    """Writes a 3D table's json, markdown and IoU plot."""
    bf.write_json(os.path.join(args.out, name + ".json"), rows)
    md = markdown_3d(rows)
    with open(os.path.join(args.out, name + ".md"), "w") as f:
        f.write(md)
    sys.stdout.write("\n" + md)
    plot_iou(rows, [os.path.join(args.out, name + "_iou.png")], goal=GOALS_3D["iou"][1])
    met = [r for r in rows if not meets_3d(r)]
    bf.log("%d of %d foam rows meet every 3D goal" % (len(met), len(rows)))
    if os.path.exists(os.path.join(args.out, "quality3d.partial.json")):
        os.remove(os.path.join(args.out, "quality3d.partial.json"))
    return 0


def main_3d(args, overrides, field_overrides, seed_overrides, presets, foams=()):
    targets = args.targets or sorted(glob.glob(os.path.join(bf.ROOT, "Data", "Targets3D", "*.vti")))
    if args.unseen:
        targets = list(args.targets) + write_unseen_targets(os.path.join(args.out, "unseen3d"))
    for path in targets:
        problem = bf.check_target_3d(path)
        if problem:
            sys.stderr.write("bench-quality: %s\n" % problem)
            return 2
    rows = []
    if foams:
        return finish_3d(args, run_foam_rows_3d(args, targets, foams, presets, overrides, field_overrides),
                         "quality3d_foam_unseen" if args.unseen else "quality3d_foam")
    for path in targets:
        for preset in presets:
            info = {"target": os.path.splitext(os.path.basename(path))[0], "preset": preset, "kind": "3d"}
            base, extra = PRESET_VARIANTS_3D.get(preset, (preset, {}))
            try:
                r = run_target_3d(path, base, args.end_time, dict(extra, **overrides), field_overrides,
                                  seed_overrides)
                r["preset"] = preset
            except RuntimeError as e:
                r = failed_row_3d(dict(getattr(e, "info", info), preset=preset), e)
                bf.log("%-12s %-8s FAILED: %s" % (info["target"], preset, e))
            else:
                bf.log("%-12s %-8s IoU %.4f  H %.2f vox  vol %.1e  jitter %.1e (surface %s)  t95 %s  "
                       "%d vertices (%.1f s)%s" % (
                           r["target"], preset, r["iou"], r["hausdorff_vox"], r["volume_error"],
                           r["jitter_vox_per_time"], fmt(r["surface_jitter_vox_per_time"], "%.1e"),
                           fmt(r["time_to_iou95"], "%.0f"), r["vertices"], r["wall_time_s"],
                           "  genus %d: not takeable" % r["genus"] if r.get("genus") else ""))
            rows.append(r)
            bf.write_json(os.path.join(args.out, "quality3d.partial.json"), rows)
    name = "quality3d_unseen" if args.unseen else "quality3d"
    bf.write_json(os.path.join(args.out, name + ".json"), rows)
    md = markdown_3d(rows)
    with open(os.path.join(args.out, name + ".md"), "w") as f:
        f.write(md)
    sys.stdout.write("\n" + md)
    plots = [os.path.join(args.out, name + "_iou.png")] + ([args.plot] if args.plot else [])
    plot_iou(rows, plots, goal=GOALS_3D["iou"][1])
    bf.log("IoU plot: %s" % ", ".join(plots))
    mine = [r for r in rows if r["preset"] == "default" and not r.get("genus")]
    bf.log("defaults meet every 3D goal on %d of %d takeable targets"
           % (len([r for r in mine if not meets_3d(r)]), len(mine)))
    os.remove(os.path.join(args.out, "quality3d.partial.json"))
    return 0


def parse_overrides(pairs):
    """PROPERTY=VALUE strings as a dict; numbers become floats."""
    overrides = {}
    for kv in pairs:
        k, v = kv.split("=", 1)
        try:
            overrides[k] = float(v)
        except ValueError:
            overrides[k] = v
    return overrides


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("targets", nargs="*")
    ap.add_argument("--out", default=os.path.join(bf.ROOT, "out", "quality"))
    ap.add_argument("--presets",
                    help="presets of the single-bubble rows, comma-separated, or none (default "
                         "default,paper; with --3d default,paper,paper+ramp)")
    ap.add_argument("--set", action="append", default=[], metavar="PROPERTY=VALUE",
                    help="override a Bubble Flow property (for experiments), e.g. --set SurfaceTension=0.2")
    ap.add_argument("--field-set", action="append", default=[], metavar="PROPERTY=VALUE",
                    help="override an Image To Driver Field property, e.g. --field-set CoarseBlurSigma=12")
    ap.add_argument("--seed-set", action="append", default=[], metavar="PROPERTY=VALUE",
                    help="override a Bubble Seed On Target property, e.g. --seed-set SeedShape=0 (the circle)")
    ap.add_argument("--foam", metavar="N[,N...]",
                    help="also foam rows: each --foam-targets target filled with N bubbles by Foam Seed "
                         "(SeedScale %g, as ./scripts/demo --foam), e.g. --foam 6,12" % bf.FOAM_SEED_SCALE)
    ap.add_argument("--foam-targets", default=",".join(FOAM_TARGETS), metavar="NAME,...",
                    help="targets of the foam rows: names in Data/Targets or image paths "
                         "(default %(default)s)")
    ap.add_argument("--foam-scale", type=float, default=bf.FOAM_SEED_SCALE, metavar="S",
                    help="Foam Seed's SeedScale of the foam rows, in (0, 1] (default %(default)g, the demo's)")
    ap.add_argument("--text", metavar="WORD[,WORD...]",
                    help="also word rows: WORD drawn by Text Target, one bubble per letter "
                         "(as ./scripts/demo --text), e.g. --text Hi,BUBBLE")
    ap.add_argument("--plot", metavar="PATH",
                    help="also write the IoU plot here (it always goes to OUT/quality_iou.png)")
    ap.add_argument("--tracking", action="store_true",
                    help="follow moving targets instead (tracking.md: IoU during motion, centroid lag)")
    ap.add_argument("--3d", dest="three_d", action="store_true",
                    help="3D targets instead (quality3d.md): Data/Targets3D/*.vti, or the .vti, .stl, "
                         ".obj, .ply targets given")
    ap.add_argument("--unseen", action="store_true",
                    help="with --3d: shapes not in the repository instead, made in OUT/unseen3d "
                         "(quality3d_unseen.md)")
    ap.add_argument("--end-time", type=float, default=END_TIME_3D, metavar="T",
                    help="with --3d: simulated end time (default %(default)g)")
    args = ap.parse_args(argv)
    args.foam_scale_given = any(a == "--foam-scale" or a.startswith("--foam-scale=") for a in argv)
    if args.three_d:
        presets = [q for q in (args.presets or "default,paper,paper+ramp").split(",") if q and q != "none"]
        for q in presets:
            if q not in bf.PRESETS and q not in PRESET_VARIANTS_3D:
                ap.error("unknown preset '%s' (known: %s)" % (
                    q, ", ".join(sorted(list(bf.PRESETS) + list(PRESET_VARIANTS_3D)))))
        if args.end_time <= 0:
            ap.error("--end-time must be positive, got %g" % args.end_time)
        try:
            foams = [int(n) for n in args.foam.split(",") if n] if args.foam else []
        except ValueError:
            ap.error("--foam takes bubble counts separated by commas (--foam 12), got '%s'" % args.foam)
        if any(n < 1 for n in foams):
            ap.error("--foam needs bubble counts of at least 1, got '%s'" % args.foam)
        args.foam_scale_3d = args.foam_scale if args.foam_scale_given else bf.FOAM_SEED_SCALE_3D
        os.makedirs(args.out, exist_ok=True)
        bf.load_plugin()
        return main_3d(args, parse_overrides(args.set), parse_overrides(args.field_set),
                       parse_overrides(args.seed_set), presets, foams)
    if args.tracking:
        try:
            foams = [int(n) for n in args.foam.split(",") if n] if args.foam else []
        except ValueError:
            ap.error("--foam takes bubble counts separated by commas (--foam 6,12), got '%s'" % args.foam)
        if any(n < 1 for n in foams):
            ap.error("--foam needs bubble counts of at least 1, got '%s'" % args.foam)
        os.makedirs(args.out, exist_ok=True)
        bf.load_plugin()
        return main_tracking(args)
    targets = args.targets or sorted(glob.glob(os.path.join(bf.ROOT, "Data", "Targets", "*.png")))
    foam_targets = [n if os.sep in n or n.endswith(".png") else
                    os.path.join(bf.ROOT, "Data", "Targets", n + ".png")
                    for n in args.foam_targets.split(",") if n]
    try:
        foams = [int(n) for n in args.foam.split(",") if n] if args.foam else []
    except ValueError:
        ap.error("--foam takes bubble counts separated by commas (--foam 6,12), got '%s'" % args.foam)
    if any(n < 1 for n in foams):
        ap.error("--foam needs bubble counts of at least 1, got '%s'" % args.foam)
    if not 0.0 < args.foam_scale <= 1.0:
        ap.error("--foam-scale is Foam Seed's SeedScale, in (0, 1], got %g" % args.foam_scale)
    words = [w.strip() for w in args.text.split(",") if w.strip()] if args.text else []
    # "none": no single-bubble rows (pvpython cannot take an empty argument)
    presets = [q for q in (args.presets or "default,paper").split(",") if q and q != "none"]
    for q in presets:
        if q not in bf.PRESETS:
            ap.error("unknown preset '%s' (known: %s)" % (q, ", ".join(sorted(bf.PRESETS))))
    for path in (targets if presets else []) + (foam_targets if foams else []):
        problem = bf.check_image(path)
        if problem:
            sys.stderr.write("bench-quality: %s\n" % problem)
            return 2
    overrides = parse_overrides(args.set)
    field_overrides = parse_overrides(args.field_set)
    seed_overrides = parse_overrides(args.seed_set)
    os.makedirs(args.out, exist_ok=True)
    bf.load_plugin()
    # (row info if the run fails, the run) in table order: single bubbles per
    # preset, then the foams by size, then the words
    runs = []
    for preset in presets:
        for path in targets:
            runs.append(({"target": os.path.splitext(os.path.basename(path))[0], "preset": preset,
                          "kind": "single", "bubbles": 1},
                         lambda path=path, preset=preset: run_target(
                             path, preset, overrides, field_overrides, seed_overrides)))
    for n in foams:
        for path in foam_targets:
            runs.append(({"target": os.path.splitext(os.path.basename(path))[0], "preset": "default",
                          "kind": "foam %d" % n, "requested_bubbles": n,
                          "seed_scale": args.foam_scale},
                         lambda path=path, n=n: run_foam(path, n, args.foam_scale, overrides,
                                                         field_overrides)))
    for word in words:
        runs.append(({"target": "text %s" % word, "preset": "default", "kind": "text", "word": word},
                     lambda word=word: run_text(word, overrides, field_overrides)))
    rows = []
    for info, run in runs:
        label = "%-10s %-8s %-8s" % (info["target"], info["preset"], info["kind"])
        try:
            r = run()
        except RuntimeError as e:
            r = failed_row(info, e)
            bf.log("%s FAILED: %s" % (label, e))
        else:
            bf.log("%s %2d bubbles  IoU %.4f  H %.2f px  corner %s px  jitter %.1e  "
                   "bubble area %s  t95 %s  (%.1f s)" % (
                       label, r["bubbles"], r["iou"], r["hausdorff_px"],
                       fmt(r["max_corner_gap_px"], "%.2f") if r["corners"] else "-",
                       r["jitter_px_per_time"], fmt(r["max_bubble_area_error"], "%.1e")
                       if r["max_bubble_area_error"] is not None else "-",
                       fmt(r["time_to_iou95"], "%.1f"), r["wall_time_s"]))
        rows.append(r)
        # written after every row, so a crash of the process keeps the rows so far
        bf.write_json(os.path.join(args.out, "quality.partial.json"), rows)
    for r in rows:  # the verdict beside the numbers (./scripts/bench-all reads it)
        r["goals_missed"] = meets(r)
    bf.write_json(os.path.join(args.out, "quality.json"), rows)
    md = markdown(rows)
    with open(os.path.join(args.out, "quality.md"), "w") as f:
        f.write(md)
    sys.stdout.write("\n" + md)
    plots = [os.path.join(args.out, "quality_iou.png")] + ([args.plot] if args.plot else [])
    plot_iou(rows, plots)
    bf.log("IoU plot: %s" % ", ".join(plots))
    for kind in sorted({r.get("kind", "single") for r in rows if r["preset"] == "default"}):
        mine = [r for r in rows if r["preset"] == "default" and r.get("kind", "single") == kind]
        bf.log("defaults (%s) meet every goal on %d of %d targets"
               % (kind, len([r for r in mine if not meets(r)]), len(mine)))
    os.remove(os.path.join(args.out, "quality.partial.json"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
