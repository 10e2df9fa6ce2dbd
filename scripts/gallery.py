"""README's pictures: the target suite, one flow as a strip of frames, the
same flow as an animated GIF, a moving target and a morph as strips, all
rendered from the plugin's real pipeline.

Run through ./scripts/gallery (which installs, builds and starts this under
pvpython and Xvfb). Usage:
  gallery.py [--out DIR] [--targets NAME ...] [--flow NAME]
             [--strip-frames N] [--gif-frames N] [--gif-size PX]
             [--no-motion] [--no-morph] [--no-film3d] [--no-foam3d] [--no-word3d]
             [--no-word] [--no-foam-motion]

Writes into DIR (default Data/Gallery/, the pictures README shows):
  gallery.png  every target of Data/Targets (sorted by name) in a grid: the
               final bubble (last time step, default preset) in blue over the
               target in light gray, the target's DriverField (what the
               bubble is steered by) as an inset in a free corner, the
               target's name and the final IoU below
  strip.png    the --flow target (default star) from the seed circle to the
               settled shape, at evenly spaced times, each labelled with t
  flow.gif     the same flow animated (ffmpeg, palettegen + paletteuse)
  motion.png   star.png moved by Target Motion (the keyframes of
               Data/Examples/bubbleflow_motion.py: still until t = 30, then
               50 px up-left and a 45 degree turn by t = 90, Smooth) in
               MOTION_FRAMES (6) frames evenly spaced over the motion, the
               gray target the moving mask at each frame's time, each
               labelled with t and the IoU with the moving mask (skip with
               --no-motion)
  film3d.png   one 3D bubble taking Data/Targets3D/jack.vti as a soap film,
               the demo's pipeline and look (scripts/demo3d.py): FILM3D_TIMES
               frames from the thick white seed through the interference
               colours appearing as it grows to the settled film, each
               labelled with t and the film's thickness range (skip with
               --no-film3d)
  foam3d.png   a 3D foam: six unequal balls about a central one (FOAM3D_CENTERS,
               FOAM3D_RADII) split by Foam Seed (Dimension 3) into bubbles
               with flat walls, then relaxed by Bubble Flow (a free foam) for
               FOAM3D_TIME time units; the look of
               Data/Examples/bubbleflow_foam3d.py (the soap-film preset:
               FilmColor, translucent, the Plateau borders as gold tubes, a
               dark background): the seed and the relaxed foam side by side in
               FOAM3D_CELL px cells, labelled with t and the films' angles at
               the borders (skip with --no-foam3d)
  word3d.png   a 3D word: WORD3D drawn by Text Target with Depth and taken by
               connected 3D bubbles (one per letter, three around each counter),
               the demo's look (scripts/demo3d.py): the seed and the bubbles at
               WORD3D_TIME side by side, labelled with t, the bubbles and the
               union's IoU (skip with --no-word3d)
  morph.png    the keyframed targets of Data/Examples/bubbleflow_morph.png.series
               (circle, heart, star; TargetInterpolation Linear): the seed, then
               for each keyframe the end of its hold (settled) and, between
               two keyframes, the middle of the blend; the gray target is the
               reader's image at each frame's time; labelled with t and the
               keyframe (skip with --no-morph)

  word.png, foam_motion.png  the 2D word with open counters and a foam on
               the moving star (scripts/gallery_foam.py says how; skip with
               --no-word, --no-foam-motion)

NAME is a target of Data/Targets (with or without .png) or an image path.
The layout is fixed (Testing/Pictures/check_gallery.py asserts it): cells of
CELL px in rows of up to COLUMNS, MARGIN around, GAP between, LABEL below
each cell, TITLE on top; the strips (strip.png, motion.png, morph.png) are
the same with STRIP_CELL px frames in one row.
"""
import argparse
import glob
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bubbleflow_pipeline as bf  # noqa: E402
import demo  # noqa: E402  (make_view: the demo's look, shared on purpose)
import demo3d  # noqa: E402  (the 3D demo's soap film and view, shared on purpose)
import gallery_foam  # noqa: E402  (word.png, foam_motion.png)

from paraview import servermanager, simple  # noqa: E402

TARGETS_DIR = os.path.join(bf.ROOT, "Data", "Targets")
EXAMPLES_DIR = os.path.join(bf.ROOT, "Data", "Examples")
DEFAULT_OUT = os.path.join(bf.ROOT, "Data", "Gallery")

# motion.png: the moving star of Data/Examples/bubbleflow_motion.py (keep
# the two in step): Target Motion keyframes, the flow's frames, and the
# frames of the strip (evenly spaced from the start to the end of the move).
MOTION_TARGET = os.path.join(TARGETS_DIR, "star.png")
MOTION_KEYFRAMES = {"KeyframeTimes": [0.0, 30.0, 90.0],
                    "KeyframeOffsets": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -30.0, 40.0, 0.0],
                    "KeyframeAngles": [0.0, 0.0, 45.0],
                    "KeyframeScales": [1.0, 1.0, 1.0],
                    "Interpolation": "Smooth"}
MOTION_FLOW_FRAMES = 120
MOTION_FRAMES = 6
# morph.png: the keyframe series of Data/Examples/bubbleflow_morph.py, read
# by the same reader; the same seed (the circle target would take the seed
# placed on it as it is) and the same TargetInterpolation.
MORPH_SERIES = os.path.join(EXAMPLES_DIR, "bubbleflow_morph.png.series")
MORPH_SEED = {"Center": [127.5, 127.5, 0.0], "Radius": 40.0}
MORPH_FLOW = {"TargetInterpolation": "Linear", "NumberOfFrames": 140}
# film3d.png: the 3D demo's target and frames (its times are whole time units).
FILM3D_TARGET = os.path.join(bf.ROOT, "Data", "Targets3D", "jack.vti")
FILM3D_TIMES = (5.0, 12.0, 20.0, 60.0)
# foam3d.png: a flat cluster of six unequal bubbles, a central ball and five
# about it (each overlapping the centre and its two neighbours in the ring,
# none the ring's others: every corner is where three bubbles meet the
# outside, none inside four bubbles), lifted a little off one plane so the
# power diagram is generic. EdgeLength: the smallest radius / 8 (Foam Seed's
# automatic 3D value, written out). The films meet at 120 degrees within the
# mesh's resolution by t = 2; FOAM3D_TIME leaves the walls' curvature settled.
FOAM3D_CENTERS = [(0.0, 0.0, 0.0), (1.20, 0.0, 0.05), (0.29, 1.10, -0.08), (-1.04, 0.73, 0.10),
                  (-0.96, -0.67, -0.04), (0.42, -1.16, 0.07)]
FOAM3D_RADII = [1.0, 0.85, 0.75, 0.95, 0.8, 0.9]
FOAM3D_TIME = 4.0           # 40 steps of Bubble Flow's TimeStep 0.1
FOAM3D_CELL = 400
# From above the ring's plane, -y and +x: every wall and border in sight.
FOAM3D_VIEW_DIRECTION = (0.4, -0.8, 1.5)
FOAM3D_FIT = 0.75          # the distance: the seed's bounding sphere over 0.75 of the view's height
FOAM3D_TUBE_RADIUS = 0.022  # the borders' tubes, world units (radii ~ 1)
# word3d.png: the word WORD3D extruded by Text Target (Depth) and taken by
# connected 3D bubbles (bubbleflow_pipeline.build_text_pipeline_3d, as
# ./scripts/demo --3d --text): the seed, each letter at 0.9 of its size, and
# the bubbles at WORD3D_TIME, in demo3d's look (each bubble its own colour,
# translucent, over the word's gray surface), in cells of FOAM3D_CELL px.
WORD3D = "BOB"
WORD3D_TIME = 30.0          # 300 steps: the volume ramp (20) over, the films settled
GOLD = (1.0, 0.78, 0.15)

# Layout in pixels (the checker's contract, see the docstring).
CELL = 300
COLUMNS = 3
MARGIN = 12
GAP = 12
LABEL = 28
TITLE = 36
INSET = 84          # DriverField inset, square, inside the cell
INSET_PAD = 4       # from the cell's edges
STRIP_CELL = 220
# The gallery's camera shows 1.25 x the image: the shapes come within 20 px
# of the image border, and the zoom-out leaves a corner free for the inset
# (the 130 px square then just clears an 84 px inset and its padding).
GALLERY_ZOOM = 1.25
STRIP_ZOOM = 1.04
# A flow counts as settled at this IoU; the strip and the GIF end there
# (after it nothing visible changes).
SETTLED_IOU = 0.995

BLUE = (0.05, 0.25, 0.85)
TEXT = "0.15"


def fail(msg):
    sys.stderr.write("gallery: %s\n" % msg)
    return 2


def available_targets():
    return sorted(glob.glob(os.path.join(TARGETS_DIR, "*.png")))


def resolve_target(name):
    """A target name (star, star.png) or an image path -> absolute path, or
    raise ValueError with a message naming what was tried."""
    candidates = [name]
    if not os.path.dirname(name):
        base = name if os.path.splitext(name)[1] else name + ".png"
        candidates.insert(0, os.path.join(TARGETS_DIR, base))
    for c in candidates:
        if os.path.isfile(c):
            problem = bf.check_image(c)
            if problem:
                raise ValueError(problem)
            return os.path.abspath(c)
    names = ", ".join(os.path.splitext(os.path.basename(p))[0] for p in available_targets())
    raise ValueError("no target '%s' (looked for %s); the targets of Data/Targets are: %s"
                     % (name, " and ".join("'%s'" % c for c in candidates), names))


def target_name(path):
    return os.path.splitext(os.path.basename(path))[0]


def build(path, seed_overrides=None):
    """The plugin's pipeline on one target, checked like the demo checks it."""
    p = bf.build_pipeline(path, seed_overrides=seed_overrides)
    p.reader.UpdatePipeline()
    if p.reader.GetDataInformation().GetNumberOfPoints() == 0:
        raise ValueError("could not read '%s' as an image (see the error above)" % path)
    p.field.UpdatePipeline()
    if p.field.GetDataInformation().GetNumberOfPoints() == 0:
        raise ValueError("no driver field for '%s' (see the error above)" % path)
    return p


def check_readable(path):
    """Raise ValueError unless the plugin's reader reads path as an image,
    so that a bad target late in the list fails before anything renders."""
    reader = simple.TargetImageReader(FileName=path)
    reader.UpdatePipeline()
    ok = reader.GetDataInformation().GetNumberOfPoints() > 0
    simple.Delete(reader)
    if not ok:
        raise ValueError("could not read '%s' as an image (see the error above)" % path)


def release(p, *views):
    for v in views:
        simple.Delete(v)
    for proxy in (p.flow, p.seed, p.field, p.reader):
        simple.Delete(proxy)


def zoom(view, factor):
    # demo.make_view frames the image with a 2 % margin; widen or narrow it.
    view.CameraParallelScale = view.CameraParallelScale / 1.02 * factor


def field_view(p, size):
    """The DriverField alone, filling the view edge to edge (viridis, [0, 1])."""
    view = simple.CreateView("RenderView")
    view.ViewSize = [size, size]
    view.OrientationAxesVisibility = 0
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    view.Background = [0.267, 0.005, 0.329]  # viridis(0): no seam at the edge
    view.InteractionMode = "2D"
    rep = simple.Show(p.field, view)
    rep.Representation = "Slice"
    simple.ColorBy(rep, ("POINTS", "DriverField"))
    lut = simple.GetColorTransferFunction("DriverField")
    lut.ApplyPreset("Viridis (matplotlib)", True)
    lut.AutomaticRescaleRangeMode = "Never"
    lut.RescaleTransferFunction(0.0, 1.0)
    rep.SetScalarBarVisibility(view, False)
    simple.Render(view)
    b = p.field.GetDataInformation().GetBounds()
    cx, cy = 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3])
    view.CameraPosition = [cx, cy, 1000.0]
    view.CameraFocalPoint = [cx, cy, 0.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.CameraParallelProjection = 1
    view.CameraParallelScale = 0.5 * max(b[1] - b[0], b[3] - b[2])
    return view


def shoot(view, t, path, size):
    view.ViewTime = t
    simple.Render(view)
    simple.SaveScreenshot(path, view, ImageResolution=[size, size])
    return read_rgb(path)


def read_rgb(path):
    import matplotlib.pyplot as plt
    import numpy as np
    img = plt.imread(path)
    if img.dtype != np.uint8:
        img = np.round(img * 255.0).astype(np.uint8)
    return np.ascontiguousarray(img[:, :, :3])


def iou_series(p):
    """IoU with the target at every time step (Bubble Shape Metrics)."""
    m = simple.BubbleShapeMetrics(Input=p.flow, Target=p.field)
    out = []
    for t in p.times:
        p.flow.UpdatePipeline(t)
        m.UpdatePipeline(t)
        table = servermanager.Fetch(m)
        col = table.GetColumnByName("IoU")
        out.append(col.GetValue(0) if col is not None and col.GetNumberOfTuples() else float("nan"))
    simple.Delete(m)
    return out


def free_corner(cell):
    """The corner whose inset square covers the fewest non-white pixels, so
    the inset hides as little of the shape and bubble as possible. Ties go
    to the first of top-right, top-left, bottom-right, bottom-left."""
    n = cell.shape[0]
    s = INSET + 2 * INSET_PAD
    inked = (cell.min(axis=2) < 250)
    corners = {"top-right": inked[:s, n - s:], "top-left": inked[:s, :s],
               "bottom-right": inked[n - s:, n - s:], "bottom-left": inked[n - s:, :s]}
    order = ["top-right", "top-left", "bottom-right", "bottom-left"]
    best = min(order, key=lambda k: (int(corners[k].sum()), order.index(k)))
    return best, int(corners[best].sum())


def paste_inset(cell, inset, corner):
    """The inset with a 1 px dark frame, INSET_PAD from the cell's edges."""
    n = cell.shape[0]
    y = INSET_PAD if corner.startswith("top") else n - INSET_PAD - INSET
    x = INSET_PAD if corner.endswith("left") else n - INSET_PAD - INSET
    out = cell.copy()
    out[y:y + INSET, x:x + INSET] = inset
    frame = (60, 60, 60)
    out[y, x:x + INSET] = frame
    out[y + INSET - 1, x:x + INSET] = frame
    out[y:y + INSET, x] = frame
    out[y:y + INSET, x + INSET - 1] = frame
    return out


def compose(cells, labels, cell, title, path, columns):
    """Cells placed pixel for pixel (figimage: no resampling, so the
    ParaView renders stay sharp), labels under them, a title on top."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    cols = min(columns, len(cells))
    rows = int(math.ceil(len(cells) / float(cols)))
    w = 2 * MARGIN + cols * cell + (cols - 1) * GAP
    h = TITLE + MARGIN + rows * (cell + LABEL) + (rows - 1) * GAP + MARGIN
    fig = plt.figure(figsize=(w / 100.0, h / 100.0), dpi=100, facecolor="white")
    for k, (img, label) in enumerate(zip(cells, labels)):
        r, c = divmod(k, cols)
        x = MARGIN + c * (cell + GAP)
        top = TITLE + MARGIN + r * (cell + LABEL + GAP)
        # figimage's offsets are from the bottom-left corner of the figure.
        fig.figimage(img, xo=x, yo=h - top - cell, origin="upper")
        fig.text((x + 0.5 * cell) / w, 1.0 - (top + cell + 0.5 * LABEL) / h, label,
                 ha="center", va="center", fontsize=12, color=TEXT)
    fig.text(0.5, 1.0 - 0.5 * TITLE / h, title, ha="center", va="center", fontsize=13,
             color=TEXT)
    fig.savefig(path, dpi=100, facecolor="white")
    plt.close(fig)
    return w, h


def make_gallery(paths, out, tmp):
    cells, labels, end_times = [], [], []
    for path in paths:
        name = target_name(path)
        start = time.time()
        p = build(path)
        t_end = p.times[-1]
        end_times.append(t_end)
        view = demo.make_view(p, [CELL, CELL])
        zoom(view, GALLERY_ZOOM)
        p.flow.UpdatePipeline(t_end)
        if not bf.loops_of(bf.fetch(p.flow, t_end)):
            raise RuntimeError("the simulation of '%s' stopped before t = %g (see the error above)"
                               % (name, t_end))
        cell = shoot(view, t_end, os.path.join(tmp, "cell_%s.png" % name), CELL)
        fview = field_view(p, INSET)
        inset = shoot(fview, t_end, os.path.join(tmp, "inset_%s.png" % name), INSET)
        corner, covered = free_corner(cell)
        if covered:
            bf.log("gallery: note: %s has no free corner; the inset covers %d pixels of it"
                   % (name, covered))
        cells.append(paste_inset(cell, inset, corner))
        iou = bf.shape_metrics(p, t_end).get("IoU", float("nan"))
        labels.append("%s   IoU %.4f" % (name, iou))
        bf.log("gallery: %-10s t = %g  IoU %.4f  inset %s  (%.1f s)"
               % (name, t_end, iou, corner, time.time() - start))
        release(p, view, fview)
    dest = os.path.join(out, "gallery.png")
    when = ", t = %g" % end_times[0] if len(set(end_times)) == 1 else ""
    w, h = compose(cells, labels, CELL, "final bubble (blue, default preset%s) on each target "
                   "(gray); inset: the target's DriverField" % when, dest, COLUMNS)
    return dest, "%d x %d, %d targets" % (w, h, len(paths))


def settle_index(ious, frames):
    """The last frame index of the strip and GIF: the first step at which
    the IoU reaches SETTLED_IOU, rounded up so the strip's times are evenly
    spaced whole steps, clamped to the run."""
    last = len(ious) - 1
    k = next((i for i, v in enumerate(ious) if v >= SETTLED_IOU), last)
    step = max(1, frames - 1)
    return min(last, int(math.ceil(k / float(step))) * step) if k < last else last


def make_flow(path, out, tmp, strip_frames, gif_frames, gif_size):
    name = target_name(path)
    start = time.time()
    # The strip and the GIF show the flow itself: a seed circle growing into
    # the shape (the default seed, the target's inset, starts on the shape).
    p = build(path, seed_overrides={"SeedShape": "Circle"})
    times = p.times
    ious = iou_series(p)
    end = settle_index(ious, strip_frames)
    bf.log("flow: %s settles (IoU >= %g) by t = %g of %g" % (name, SETTLED_IOU, times[end], times[-1]))

    # The strip: frames at evenly spaced steps from the seed to the settled shape.
    view = demo.make_view(p, [STRIP_CELL, STRIP_CELL])
    zoom(view, STRIP_ZOOM)
    picks = sorted({int(round(i * end / float(max(1, strip_frames - 1)))) for i in range(strip_frames)})
    cells, labels = [], []
    for k in picks:
        cells.append(shoot(view, times[k], os.path.join(tmp, "strip_%04d.png" % k), STRIP_CELL))
        labels.append("t = %g   IoU %.3f" % (times[k], ious[k]))
    strip = os.path.join(out, "strip.png")
    w, h = compose(cells, labels, STRIP_CELL, "%s: the bubble grows from the seed circle "
                   "into the target" % name, strip, len(cells))
    simple.Delete(view)

    # The GIF: every step up to the settled shape (or gif_frames of them),
    # the time in a corner, the last frame held for a moment.
    view = demo.make_view(p, [gif_size, gif_size])
    zoom(view, STRIP_ZOOM)
    text = simple.Text(Text="")
    trep = simple.Show(text, view)
    trep.WindowLocation = "Upper Left Corner"
    trep.FontSize = 14
    trep.Color = [0.15, 0.15, 0.15]
    n = end + 1 if not gif_frames else max(2, min(gif_frames, end + 1))
    ks = sorted({int(round(i * end / float(n - 1))) for i in range(n)})
    frames = os.path.join(tmp, "gif")
    os.makedirs(frames)
    for j, k in enumerate(ks):
        text.Text = "t = %g" % times[k]
        shoot(view, times[k], os.path.join(frames, "f_%04d.png" % j), gif_size)
    gif = os.path.join(out, "flow.gif")
    rate = 10
    cmd = ["ffmpeg", "-nostdin", "-y", "-v", "error", "-framerate", str(rate),
           "-i", os.path.join(frames, "f_%04d.png"),
           # One palette for the whole clip (few colours: white, gray, blue
           # and their blends), no dithering: flat areas stay flat and small.
           "-filter_complex",
           "tpad=stop_mode=clone:stop_duration=1.5,split[a][b];"
           "[a]palettegen=max_colors=64:stats_mode=full[p];[b][p]paletteuse=dither=none",
           "-loop", "0", gif]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    if r.returncode != 0:
        raise RuntimeError("ffmpeg failed (exit status %d): %s" % (r.returncode, r.stdout.strip()))
    simple.Delete(trep)
    simple.Delete(text)
    release(p, view)
    bf.log("flow: %s strip and GIF (%.1f s)" % (name, time.time() - start))
    return [(strip, "%d x %d, %d frames" % (w, h, len(cells))),
            (gif, "%d x %d, %d frames + 1.5 s hold at %d fps" % (gif_size, gif_size, len(ks), rate))]


def flow_view(shown, flow, size):
    """demo.make_view's look (white, the target in gray, the bubble in blue)
    with `shown` as the gray target: a moving or time-varying one."""
    return demo.make_view(bf.Pipeline(shown, None, None, flow), size)


def metric_at(flow, target, t, column="IoU"):
    m = simple.BubbleShapeMetrics(Input=flow, Target=target)
    m.UpdatePipeline(t)
    table = servermanager.Fetch(m)
    col = table.GetColumnByName(column)
    v = col.GetValue(0) if col is not None and col.GetNumberOfTuples() else float("nan")
    simple.Delete(m)
    return v


def make_motion(out, tmp):
    """motion.png: Target Image Reader -> Target Motion -> Image To Driver
    Field -> Bubble Seed On Target -> Bubble Flow, as the motion state builds it."""
    start = time.time()
    reader = simple.TargetImageReader(FileName=MOTION_TARGET)
    motion = simple.TargetMotion(Input=reader, **MOTION_KEYFRAMES)
    field = simple.ImageToDriverField(Input=motion)
    seed = simple.BubbleSeedOnTarget(Input=field)
    flow = simple.BubbleFlow(Input=seed, DriverField=field, NumberOfFrames=MOTION_FLOW_FRAMES)
    flow.UpdatePipelineInformation()
    times = list(flow.TimestepValues)
    keys = MOTION_KEYFRAMES["KeyframeTimes"]
    if not times or times[-1] < keys[-1]:
        raise RuntimeError("the moving-target flow does not cover the motion (frames up to %s)"
                           % (times[-1] if times else "none"))
    # The moving mask the IoU is measured against: a second Target Motion
    # with the same keyframes (one output asked for two times in one update
    # would give both the last time asked; see test_target_motion.py).
    moving = simple.TargetMotion(Input=reader, **MOTION_KEYFRAMES)
    t0, t1 = keys[1], keys[-1]
    picks = [t0 + (t1 - t0) * i / float(MOTION_FRAMES - 1) for i in range(MOTION_FRAMES)]
    picks = [min(times, key=lambda x: abs(x - t)) for t in picks]
    view = flow_view(motion, flow, [STRIP_CELL, STRIP_CELL])
    zoom(view, STRIP_ZOOM)
    cells, labels = [], []
    for k, t in enumerate(picks):
        flow.UpdatePipeline(t)
        if not bf.loops_of(bf.fetch(flow, t)):
            raise RuntimeError("the moving-target simulation stopped before t = %g" % t)
        cells.append(shoot(view, t, os.path.join(tmp, "motion_%02d.png" % k), STRIP_CELL))
        iou = metric_at(flow, moving, t)
        labels.append("t = %g   IoU %.3f" % (t, iou))
        bf.log("motion: t = %g  IoU with the moving star %.4f" % (t, iou))
    dest = os.path.join(out, "motion.png")
    w, h = compose(cells, labels, STRIP_CELL, "Target Motion: the star moves 50 px and turns 45\u00b0 "
                   "(t = %g ... %g), the bubble keeps its shape" % (t0, t1), dest, len(cells))
    simple.Delete(view)
    for proxy in (flow, seed, field, moving, motion, reader):
        simple.Delete(proxy)
    bf.log("motion: strip (%.1f s)" % (time.time() - start))
    return dest, "%d x %d, %d frames" % (w, h, len(cells))


def morph_keyframes(series):
    """[(name, first time, last time)] of a .series file whose keyframes each
    hold one image over a time span (the same file listed at both ends)."""
    with open(series) as f:
        files = json.load(f)["files"]
    spans = []
    for e in files:
        name = target_name(e["name"])
        if spans and spans[-1][0] == name:
            spans[-1][2] = float(e["time"])
        else:
            spans.append([name, float(e["time"]), float(e["time"])])
    return [tuple(s) for s in spans]


def make_morph(out, tmp):
    """morph.png: the keyframe series through Target Image Reader -> Image To
    Driver Field -> Bubble Seed -> Bubble Flow (Linear), as the morph state
    builds it."""
    start = time.time()
    if not os.path.isfile(MORPH_SERIES):
        raise ValueError("the morph's keyframe series is missing: %s" % MORPH_SERIES)
    spans = morph_keyframes(MORPH_SERIES)
    reader = simple.TargetImageReader(FileName=MORPH_SERIES)
    field = simple.ImageToDriverField(Input=reader)
    seed = simple.BubbleSeed(**MORPH_SEED)
    flow = simple.BubbleFlow(Input=seed, DriverField=field, **MORPH_FLOW)
    # The target the IoU is measured against: a second reader of the series
    # (the flow asks its reader for the keyframes on either side of a step).
    shapes = simple.TargetImageReader(FileName=MORPH_SERIES)
    flow.UpdatePipelineInformation()
    times = list(flow.TimestepValues)
    if not times or times[-1] < spans[-1][2]:
        raise RuntimeError("the morph's flow does not cover its keyframes")
    # The seed, then each keyframe's settled end and the middle of each blend.
    frames = [(spans[0][1], "t = %g   seed in the %s" % (spans[0][1], spans[0][0]), None)]
    for k, (name, _, t_end) in enumerate(spans):
        frames.append((t_end, "t = %g   %s" % (t_end, name), name))
        if k + 1 < len(spans):
            mid = 0.5 * (t_end + spans[k + 1][1])
            frames.append((mid, "t = %g   %s \u2192 %s" % (mid, name, spans[k + 1][0]), None))
    view = flow_view(reader, flow, [STRIP_CELL, STRIP_CELL])
    zoom(view, STRIP_ZOOM)
    cells, labels = [], []
    for j, (t, label, settled) in enumerate(frames):
        t = min(times, key=lambda x: abs(x - t))
        flow.UpdatePipeline(t)
        if not bf.loops_of(bf.fetch(flow, t)):
            raise RuntimeError("the morph's simulation stopped before t = %g" % t)
        cells.append(shoot(view, t, os.path.join(tmp, "morph_%02d.png" % j), STRIP_CELL))
        if settled:
            iou = metric_at(flow, shapes, t)
            label += "   IoU %.3f" % iou
            bf.log("morph: t = %g  %s  IoU %.4f" % (t, settled, iou))
        labels.append(label)
    dest = os.path.join(out, "morph.png")
    title = "keyframed targets (%s; TargetInterpolation Linear): the bubble morphs" % ", ".join(
        "%s %g\u2013%g" % s for s in spans)
    w, h = compose(cells, labels, STRIP_CELL, title, dest, len(cells))
    simple.Delete(view)
    for proxy in (flow, seed, field, shapes, reader):
        simple.Delete(proxy)
    bf.log("morph: strip (%.1f s)" % (time.time() - start))
    return dest, "%d x %d, %d frames" % (w, h, len(cells))


def make_film3d(out, tmp):
    """film3d.png: one 3D bubble taking the jack as a soap film, the demo's
    pipeline and look (demo3d: build_pipeline_3d, soap_film, make_view_3d):
    FILM3D_FRAMES frames from the thick white seed to the settled film."""
    start = time.time()
    p = bf.build_pipeline_3d(FILM3D_TARGET)
    _, _, target_volume = demo3d.field_geometry(p.field)
    demo3d.soap_film(p, target_volume)
    view = demo3d.make_view_3d(p, [STRIP_CELL, STRIP_CELL], target_volume)
    times = list(p.times)
    cells, labels = [], []
    for j, t_want in enumerate(FILM3D_TIMES):
        t = min(times, key=lambda x: abs(x - t_want))
        view.ViewTime = t
        p.flow.UpdatePipeline(t)
        poly = bf.fetch(p.flow, t)
        h = poly.GetPointData().GetArray("FilmThickness")
        if not poly.GetNumberOfPoints() or h is None:
            raise RuntimeError("the 3D film's simulation stopped before t = %g" % t)
        lo, hi = h.GetRange()
        cells.append(shoot(view, t, os.path.join(tmp, "film3d_%02d.png" % j), STRIP_CELL))
        labels.append("t = %g   %.0f\u2013%.0f nm" % (t, lo, hi))
        bf.log("film3d: t = %g  film %.0f to %.0f nm" % (t, lo, hi))
    dest = os.path.join(out, "film3d.png")
    title = "a 3D bubble taking the jack as a soap film: thinning as it grows, interference colours"
    w, h = compose(cells, labels, STRIP_CELL, title, dest, len(cells))
    simple.Delete(view)
    bf.log("film3d: strip (%.1f s)" % (time.time() - start))
    return dest, "%d x %d, %d frames" % (w, h, len(cells))


def border_angles(poly):
    """|angle - 120| in degrees of every pair of neighbouring films around
    each Plateau border edge (an edge of three triangles), measured on the
    first triangles (on a converged mesh a resolution figure of a few
    degrees, docs/foams.md): (mean, number of border edges)."""
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy
    pts = vtk_to_numpy(poly.GetPoints().GetData())
    tri = vtk_to_numpy(poly.GetPolys().GetConnectivityArray()).reshape(-1, 3)
    edges = {}
    for a, b, c in tri:
        for u, v, w in ((a, b, c), (b, c, a), (c, a, b)):
            edges.setdefault((min(u, v), max(u, v)), []).append(w)
    dev = []
    for (u, v), ws in edges.items():
        if len(ws) != 3:
            continue
        e = pts[v] - pts[u]
        e /= np.linalg.norm(e)
        x = None
        ang = []
        for w in ws:
            d = pts[w] - pts[u]
            d -= d.dot(e) * e
            if x is None:
                x, y = d, np.cross(e, d)
            ang.append(math.degrees(math.atan2(d.dot(y), d.dot(x))) % 360.0)
        ang.sort()
        dev += [abs(g - 120.0) for g in (ang[1] - ang[0], ang[2] - ang[1], 360.0 - ang[2] + ang[0])]
    return (float(np.mean(dev)) if dev else float("nan")), len(dev) // 3


def foam_state(poly, bubbles):
    """(volumes, target volumes) of a 3D foam's output, or None if it is not
    one of `bubbles` bubbles (an empty output: the simulation stopped)."""
    fd = poly.GetFieldData()
    v, tv = fd.GetArray("Volume"), fd.GetArray("TargetVolume")
    if (not poly.GetNumberOfCells() or v is None or tv is None or v.GetNumberOfTuples() != bubbles
            or poly.GetCellData().GetArray("Regions") is None):
        return None
    return ([v.GetValue(k) for k in range(bubbles)], [tv.GetValue(k) for k in range(bubbles)])


def make_foam3d(out, tmp):
    """foam3d.png: FOAM3D_CENTERS/RADII through Foam Seed (Dimension 3) ->
    Bubble Flow (Films, no DriverField: a free foam), drawn as
    Data/Examples/bubbleflow_foam3d.py draws its triple bubble: the seed
    (t = 0) beside the relaxed foam (t = FOAM3D_TIME)."""
    start = time.time()
    n = len(FOAM3D_RADII)
    seed = simple.FoamSeed(Dimension=3, Centers=[c for p in FOAM3D_CENTERS for c in p],
                           Radii=FOAM3D_RADII, EdgeLength=min(FOAM3D_RADII) / 8.0)
    seed.UpdatePipeline()
    if foam_state(bf.fetch(seed), n) is None:
        raise RuntimeError("Foam Seed made no 3D foam of %d bubbles for foam3d.png (see the error "
                           "above)" % n)
    flow = simple.BubbleFlow(Input=seed, OutputMode="Films", StepsPerFrame=10)
    flow.NumberOfFrames = int(round(FOAM3D_TIME / (flow.TimeStep * flow.StepsPerFrame)))
    # The soap film of Data/Examples/bubbleflow_foam3d.py: 800 nm at
    # mid-height, thicker below, draining under a weak gravity.
    flow.SimulateFilm = 1
    flow.InitialThickness = 800.0
    flow.InitialThicknessGradient = -300.0
    flow.Gravity = [0.0, 0.0, -0.02]
    flow.UpdatePipelineInformation()
    times = list(flow.TimestepValues)
    borders = simple.FeatureEdges(Input=flow, BoundaryEdges=0, FeatureEdges=0, NonManifoldEdges=1,
                                  ManifoldEdges=0)
    tubes = simple.Tube(Input=borders, Radius=FOAM3D_TUBE_RADIUS, NumberofSides=12)

    view = demo.bare_view([FOAM3D_CELL, FOAM3D_CELL], demo3d.BACKGROUND)
    films = simple.Show(flow, view)
    films.Representation = "Surface"
    # The soap-film preset (demo3d.py): FilmColor as it is, translucent.
    simple.ColorBy(films, ("POINTS", "FilmColor"))
    films.MapScalars = 0
    films.SetScalarBarVisibility(view, False)
    films.Opacity = 0.3  # as the state: the borders behind the films still show
    films.Specular = demo3d.FILM_SPECULAR
    films.SpecularPower = demo3d.FILM_SPECULAR_POWER
    films.Interpolation = "Gouraud"
    gold = simple.Show(tubes, view)
    simple.ColorBy(gold, None)
    gold.AmbientColor = list(GOLD)
    gold.DiffuseColor = list(GOLD)
    gold.Specular = 0.4
    gold.Ambient = 0.5
    # The camera of demo3d.camera_3d from FOAM3D_VIEW_DIRECTION, fitted to the
    # seed; set after a first render (paraview.simple resets the camera on a
    # process's first Render).
    simple.Render(view)
    b = seed.GetDataInformation().GetBounds()
    c = [0.5 * (b[2 * i] + b[2 * i + 1]) for i in range(3)]
    r = 0.5 * math.sqrt(sum((b[2 * i + 1] - b[2 * i]) ** 2 for i in range(3)))
    norm = math.sqrt(sum(d * d for d in FOAM3D_VIEW_DIRECTION))
    dist = FOAM3D_FIT * r / math.sin(math.radians(0.5 * demo3d.VIEW_ANGLE))
    view.CameraFocalPoint = c
    view.CameraPosition = [c[i] + dist * FOAM3D_VIEW_DIRECTION[i] / norm for i in range(3)]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.CameraViewAngle = demo3d.VIEW_ANGLE
    view.CameraParallelProjection = 0

    cells, labels = [], []
    for j, (t, what) in enumerate(((times[0], "the seed"), (times[-1], "relaxed"))):
        flow.UpdatePipeline(t)
        poly = bf.fetch(flow, t)
        state = foam_state(poly, n)
        if state is None:
            raise RuntimeError("the 3D foam's simulation stopped before t = %g (see the error "
                               "above)" % t)
        drift = max(abs(v - tv) / tv for v, tv in zip(*state))
        if drift > 1e-6:
            raise RuntimeError("the 3D foam's bubbles lost their volumes by t = %g (relative "
                               "error %.2g)" % (t, drift))
        dev, nedges = border_angles(poly)
        cells.append(shoot(view, t, os.path.join(tmp, "foam3d_%02d.png" % j), FOAM3D_CELL))
        labels.append("t = %g   %s: films at 120\u00b0 \u00b1 %.1f\u00b0" % (t, what, dev))
        bf.log("foam3d: t = %g  %d points, %d border edges, |angle - 120| %.2f deg on average, "
               "volumes within %.1g" % (t, poly.GetNumberOfPoints(), nedges, dev, drift))
    dest = os.path.join(out, "foam3d.png")
    title = ("a 3D foam: %d unequal balls split by Foam Seed, relaxed to Plateau's laws; "
             "borders in gold" % n)
    w, h = compose(cells, labels, FOAM3D_CELL, title, dest, len(cells))
    simple.Delete(view)
    for proxy in (tubes, borders, flow, seed):
        simple.Delete(proxy)
    bf.log("foam3d: pair (%.1f s)" % (time.time() - start))
    return dest, "%d x %d, %d frames" % (w, h, len(cells))



def make_word3d(out, tmp):
    """word3d.png: WORD3D as a 3D target taken by connected 3D bubbles, the
    seed beside the bubbles at WORD3D_TIME; the volumes and the union's IoU
    checked before the picture is written."""
    start = time.time()
    frames = 3
    # The picture tells the bubbles apart (one colour each by BubbleId); the
    # soap film on a foam is foam3d.png's.
    p = bf.build_text_pipeline_3d(WORD3D, flow_overrides={
        "NumberOfFrames": frames, "StepsPerFrame": int(round(WORD3D_TIME / frames / 0.1)),
        "SimulateFilm": 0})
    p.flow.UpdatePipelineInformation()
    times = p.times
    p.seed.UpdatePipeline()
    bubbles = len(demo3d.bubble_volumes(bf.fetch(p.seed)))
    if bubbles == 0:
        raise RuntimeError("Foam Seed made no 3D foam for the word %s (see the error above)" % WORD3D)
    view = demo3d.make_view_3d(p, [FOAM3D_CELL, FOAM3D_CELL], 0.0, bubbles, demo3d.WORD_FIT)
    metrics = simple.BubbleShapeMetrics(Input=p.flow, Target=p.field)
    cells, labels = [], []
    for j, (t, what) in enumerate(((times[0], "the seed"), (times[-1], "taken"))):
        p.flow.UpdatePipeline(t)
        worst = demo3d.worst_volume_error(demo3d.bubble_volumes(bf.fetch(p.flow, t)))
        if not worst < 1e-9:
            raise RuntimeError("the 3D word's bubbles lost their volumes by t = %g (%.2g)" % (t, worst))
        metrics.UpdatePipeline(t)
        table = servermanager.Fetch(metrics)
        iou = table.GetColumnByName("IoU").GetValue(0) if table.GetColumnByName("IoU") else float("nan")
        cells.append(shoot(view, t, os.path.join(tmp, "word3d_%02d.png" % j), FOAM3D_CELL))
        labels.append("t = %g   %s: %d bubbles, IoU %.3f" % (t, what, bubbles, iou))
        bf.log("word3d: t = %g  IoU %.4f, volumes within %.1g" % (t, iou, worst))
    if not iou >= 0.95:
        raise RuntimeError("the 3D word %s was not taken (IoU %.3f at t = %g)" % (WORD3D, iou, times[-1]))
    dest = os.path.join(out, "word3d.png")
    title = "a 3D word: %s extruded, taken by %d connected bubbles, counters open" % (WORD3D, bubbles)
    w, h = compose(cells, labels, FOAM3D_CELL, title, dest, len(cells))
    simple.Delete(metrics)
    simple.Delete(view)
    for proxy in (p.flow, p.seed, p.field, p.reader):
        simple.Delete(proxy)
    bf.log("word3d: pair (%.1f s)" % (time.time() - start))
    return dest, "%d x %d, %d frames" % (w, h, len(cells))

def main(argv):
    ap = argparse.ArgumentParser(description="Render README's pictures of BubbleFlow.")
    ap.add_argument("--out", default=DEFAULT_OUT, help="output folder (default Data/Gallery/)")
    ap.add_argument("--targets", nargs="+", action="extend", metavar="NAME",
                    help="targets of the gallery (default: every Data/Targets/*.png)")
    ap.add_argument("--flow", default="star", metavar="NAME",
                    help="target of strip.png and flow.gif (default %(default)s)")
    ap.add_argument("--strip-frames", type=int, default=6, help="frames of the strip (default 6)")
    ap.add_argument("--gif-frames", type=int, default=0,
                    help="frames of the GIF (default 0: every time step until the shape settles)")
    ap.add_argument("--gif-size", type=int, default=256, help="GIF size in pixels (default 256)")
    ap.add_argument("--no-motion", action="store_true", help="do not write motion.png")
    ap.add_argument("--no-morph", action="store_true", help="do not write morph.png")
    ap.add_argument("--no-film3d", action="store_true", help="do not write film3d.png")
    ap.add_argument("--no-foam3d", action="store_true", help="do not write foam3d.png")
    ap.add_argument("--no-word3d", action="store_true", help="do not write word3d.png")
    ap.add_argument("--no-word", action="store_true", help="do not write word.png")
    ap.add_argument("--no-foam-motion", action="store_true", help="do not write foam_motion.png")
    args = ap.parse_args(argv)
    if args.strip_frames < 2:
        return fail("--strip-frames must be at least 2 (got %d)" % args.strip_frames)
    if args.gif_frames < 0 or args.gif_frames == 1:
        return fail("--gif-frames must be 0 (every step) or at least 2 (got %d)" % args.gif_frames)
    if not 32 <= args.gif_size <= 2048:
        return fail("--gif-size must be between 32 and 2048 pixels (got %d)" % args.gif_size)
    if shutil.which("ffmpeg") is None:
        return fail("ffmpeg not found; install it (apt-get install ffmpeg) for flow.gif")

    # Every input is checked before anything renders or is written.
    try:
        paths = [resolve_target(n) for n in args.targets] if args.targets else available_targets()
        flow = resolve_target(args.flow)
    except ValueError as e:
        return fail(str(e))
    if not paths:
        return fail("no targets in %s" % TARGETS_DIR)
    paths = sorted(set(paths), key=lambda q: (target_name(q), q))
    out = os.path.abspath(args.out)
    if os.path.exists(out) and not os.path.isdir(out):
        return fail("the output folder '%s' is a file" % out)

    start = time.time()
    try:
        bf.load_plugin()
        for path in sorted(set(paths + [flow])):
            check_readable(path)
        if not (args.no_motion and args.no_foam_motion):
            check_readable(MOTION_TARGET)
        if not args.no_morph:
            check_readable(MORPH_SERIES)
        if not args.no_film3d and not os.path.isfile(FILM3D_TARGET):
            raise ValueError("the 3D target of film3d.png is missing: %s" % FILM3D_TARGET)
    except (ValueError, RuntimeError) as e:
        return fail(str(e))
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        return fail("cannot create the output folder '%s': %s" % (out, e.strerror))
    if not os.access(out, os.W_OK):
        return fail("the output folder '%s' is not writable" % out)

    tmp = tempfile.mkdtemp(prefix="bubbleflow-gallery-")
    try:
        report(make_gallery(paths, out, tmp))
        for item in make_flow(flow, out, tmp, args.strip_frames, args.gif_frames, args.gif_size):
            report(item)
        if not args.no_motion:
            report(make_motion(out, tmp))
        if not args.no_morph:
            report(make_morph(out, tmp))
        if not args.no_film3d:
            report(make_film3d(out, tmp))
        if not args.no_foam3d:
            report(make_foam3d(out, tmp))
        if not args.no_word3d:
            report(make_word3d(out, tmp))
        this = sys.modules[__name__]
        if not args.no_word:
            report(gallery_foam.make_word2d(this, out, tmp))
        if not args.no_foam_motion:
            report(gallery_foam.make_foam_motion(this, out, tmp))
    except (ValueError, RuntimeError) as e:
        return fail(str(e))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    bf.log("gallery done in %.1f s" % (time.time() - start))
    return 0


def report(item):
    path, what = item
    print("wrote %s (%s, %d KB)" % (path, what, (os.path.getsize(path) + 1023) // 1024))
    sys.stdout.flush()


if __name__ == "__main__":
    rc = main(sys.argv[1:])
    sys.stdout.flush()
    sys.stderr.flush()
    # As in demo.py: pvpython's teardown of the Mesa/GLX contexts under Xvfb
    # can fail after everything is written and turn a good run into exit 1.
    os._exit(rc)
