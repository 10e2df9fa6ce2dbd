"""The main job: a target image in, the bubble's animation out.

Run through ./scripts/demo (which installs, builds and starts this under
pvpython and Xvfb). Usage:

    demo.py [TARGET_IMAGE] [--out DIR] [--preset NAME]
    demo.py --morph A.png,B.png[,C.png...] [--hold T] [--blend T] [--interpolation hold|linear]
    demo.py --motion [TARGET_IMAGE] [--interpolation smooth|linear] [--foam N]
    demo.py --3d [TARGET.vti|.stl|.obj|.ply]
    demo.py --3d --foam N [TARGET.vti|.stl|.obj|.ply]
    demo.py --3d --text WORD
    demo.py --3d --motion [TARGET.vti]

--3d: a 3D bubble taking a 3D target (default Data/Targets3D/jack.vti), drawn
over the target's translucent surface; with --foam N, N connected 3D bubbles
(a 3D foam filling the target) taking it; --3d --text WORD: the word
extruded by Text Target (Depth) and taken by connected 3D bubbles, one per
letter and three around each counter; see scripts/demo3d.py. --3d --motion:
a 3D bubble following the target volume (default the jack) moved and turned
by Target Motion, judged per keyframe and every frame; scripts/demo3d_motion.py.

--morph: the bubble morphs through keyframed targets (each held for --hold
time units, blended into the next over --blend; a NAME.png.series file in the
output folder gives the reader those times), judged at the end of each hold
against that keyframe's own image. --motion: a target (default star.png)
moved along a keyframed path by Target Motion after a capture phase, judged
at each keyframe and tracked every frame (IoU with the moving mask, centroid
lag); with --foam N, a foam of N bubbles (Foam Seed, as --foam) follows it,
judged by the union of its bubbles. Both write the default demo's outputs,
with metrics per keyframe.
"""
import argparse
import math
import os
import re
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bubbleflow_pipeline as bf  # noqa: E402

from paraview import servermanager, simple  # noqa: E402


def bare_view(size, background):
    """A render view of `size` pixels on a plain `background`, no axes."""
    view = simple.CreateView("RenderView")
    view.ViewSize = size
    view.OrientationAxesVisibility = 0
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    view.Background = background
    return view


def make_view(p, size, target_proxy=None, array="TargetMask", rgb_points=None, bubbles=0):
    """The picture: `target_proxy` (default p.reader) in gray on white, coloured
    by point array `array` through `rgb_points`, behind the blue bubble; with
    `bubbles` > 0 (a foam, a word) each bubble in a colour of its own."""
    target_proxy = p.reader if target_proxy is None else target_proxy
    if rgb_points is None:
        rgb_points = [0.0, 1.0, 1.0, 1.0, 1.0, 0.78, 0.78, 0.78]
    view = bare_view(size, [1.0, 1.0, 1.0])
    view.InteractionMode = "2D"

    # The target in light gray on white, behind the bubble.
    target = simple.Show(target_proxy, view)
    target.Representation = "Slice"
    simple.ColorBy(target, ("POINTS", array))
    lut = simple.GetColorTransferFunction(array)
    lut.RGBPoints = rgb_points
    lut.AutomaticRescaleRangeMode = "Never"
    lut.RescaleTransferFunction(rgb_points[0], rgb_points[-4])
    target.SetScalarBarVisibility(view, False)
    target.Position = [0.0, 0.0, -1.0]

    # The bubble curve in blue, or the bubbles by BubbleId.
    bubble = simple.Show(p.flow, view)
    if bubbles > 0:
        bf.colour_by_bubble(bubble, bubbles)
        bubble.SetScalarBarVisibility(view, False)
    else:
        simple.ColorBy(bubble, None)
        bubble.AmbientColor = [0.05, 0.25, 0.85]
        bubble.DiffuseColor = [0.05, 0.25, 0.85]
    bubble.LineWidth = 3.0
    bubble.RenderLinesAsTubes = 0

    simple.Render(view)
    view.ResetCamera(False)
    info = target_proxy.GetDataInformation()
    b = info.GetBounds()
    cx, cy = 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3])
    view.CameraPosition = [cx, cy, 1000.0]
    view.CameraFocalPoint = [cx, cy, 0.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.CameraParallelProjection = 1
    view.CameraParallelScale = 0.5 * max(b[1] - b[0], b[3] - b[2]) * 1.02
    return view


def parse_args(argv):
    ap = argparse.ArgumentParser(
        prog="demo",
        description="Run BubbleFlow on a target image, through a morph of several (--morph), "
                    "on a moving target (--motion) or on a 3D target (--3d).")
    ap.add_argument("target", nargs="?", default=None,
                    help="target image (PNG, JPEG, BMP, TIFF, PGM, PBM); default %s" % bf.DEFAULT_TARGET)
    ap.add_argument("--out", default=os.path.join(bf.ROOT, "out"), help="output folder (default out/)")
    ap.add_argument("--preset", default="default", choices=sorted(bf.PRESETS))
    ap.add_argument("--size", type=int, default=512, help="picture size in pixels")
    ap.add_argument("--morph", metavar="A.png,B.png[,...]",
                    help="morph through these targets (two or more images of one size, comma-separated)")
    ap.add_argument("--motion", nargs="?", const="", default=None, metavar="TARGET",
                    help="move TARGET (default star.png) along a keyframed path with Target Motion")
    ap.add_argument("--hold", type=float, default=None,
                    help="--morph: time units each keyframe is held (default %g)" % bf.MORPH_HOLD)
    ap.add_argument("--blend", type=float, default=None,
                    help="--morph: time units of the blend from one hold to the next (default %g)"
                         % bf.MORPH_BLEND)
    ap.add_argument("--foam", type=int, default=None, metavar="N",
                    help="N bubbles (a foam, Foam Seed) taking TARGET (default %s), started at "
                         "%g of its size; with --3d, N connected 3D bubbles taking the 3D target "
                         "(started at %g)" % (os.path.basename(bf.DEFAULT_TARGET), bf.FOAM_SEED_SCALE,
                                             bf.FOAM_SEED_SCALE_3D))
    ap.add_argument("--text", default=None, metavar="WORD",
                    help="WORD drawn by Text Target with its counters open: one bubble per letter "
                         "without holes, a small foam around each letter with holes (Foam Seed On "
                         "Target)")
    ap.add_argument("--3d", dest="three_d", nargs="?", const="", default=None, metavar="TARGET",
                    help="a 3D bubble taking a 3D TARGET: a voxel volume (.vti with a TargetMask "
                         "point array) or a closed surface mesh (.stl, .obj, .ply); default %s"
                         % os.path.relpath(bf.DEFAULT_TARGET_3D, bf.ROOT))
    ap.add_argument("--interpolation", default=None,
                    help="--morph: hold or linear (default linear); --motion: smooth or linear "
                         "(default smooth)")
    args = ap.parse_args(argv)

    # --3d --foam N and --3d --text WORD are 3D demos: N connected 3D
    # bubbles, a 3D word of connected bubbles (demo3d.py).
    # --foam N --motion: a foam of N bubbles on the moving target.
    foam_2d = args.foam if args.three_d is None and args.motion is None else None
    text_2d = args.text if args.three_d is None else None
    # --3d --motion: a 3D bubble on a moving target volume (demo3d_motion.py).
    motion_2d = args.motion if args.three_d is None else None
    modes = [name for name, value in (("--morph", args.morph), ("--motion", motion_2d),
                                      ("--foam", foam_2d), ("--text", text_2d),
                                      ("--3d", args.three_d))
             if value is not None]
    if len(modes) > 1:
        ap.error("%s and %s are %s different demos: give one of them"
                 % (", ".join(modes[:-1]), modes[-1], "two" if len(modes) == 2 else "all"))
    if args.morph is None and (args.hold is not None or args.blend is not None):
        ap.error("--hold and --blend set the timing of a --morph")
    if args.morph is not None:
        if args.target is not None:
            ap.error("--morph takes its images as one comma-separated list "
                     "(--morph A.png,B.png,C.png), got the extra argument '%s'" % args.target)
        args.images = [x.strip() for x in args.morph.split(",")]
        if any(not x for x in args.images):
            ap.error("--morph '%s' has an empty name in its comma-separated list" % args.morph)
        if len(args.images) < 2:
            ap.error("--morph needs at least 2 target images, comma-separated "
                     "(--morph A.png,B.png), got 1: '%s'" % args.morph)
        args.interpolation = (args.interpolation or "linear").lower()
        if args.interpolation not in ("hold", "linear"):
            ap.error("--interpolation for --morph is hold or linear, got '%s'" % args.interpolation)
        args.hold = bf.MORPH_HOLD if args.hold is None else args.hold
        args.blend = bf.MORPH_BLEND if args.blend is None else args.blend
        if not (args.hold > 0 and math.isfinite(args.hold)):
            ap.error("--hold must be a number of time units > 0, got %g" % args.hold)
        if not (args.blend >= 0 and math.isfinite(args.blend)):
            ap.error("--blend must be a number of time units >= 0, got %g" % args.blend)
        if args.blend == 0 and args.interpolation == "linear":
            ap.error("--blend 0 leaves nothing to blend: give --blend > 0 or --interpolation hold")
    elif args.three_d is not None:
        if args.interpolation is not None:
            ap.error("--interpolation applies to --morph (hold, linear) and --motion (smooth, linear)")
        if args.three_d and args.target is not None and args.three_d != args.target:
            ap.error("give the --3d target once (--3d TARGET), got '%s' and '%s'"
                     % (args.three_d, args.target))
        if args.text is not None:
            if args.three_d or args.target is not None:
                ap.error("--3d --text draws its own target (the word, extruded), got the extra "
                         "argument '%s'" % (args.three_d or args.target))
            if args.foam is not None:
                ap.error("--3d --text picks its bubbles itself (one per letter, three around each "
                         "counter): give --foam N or --text WORD, not both")
            if not args.text.strip() or "|" in args.text:
                ap.error("--3d --text needs one word to draw (--3d --text Hi), got '%s'" % args.text)
            args.text = args.text.strip()
        if args.motion is not None:
            if args.foam is not None or args.text is not None:
                ap.error("--3d --motion moves one 3D bubble's target: 3D foams and words on a moving "
                         "target are not followed yet (give --foam/--text or --motion, not both)")
            given = [x for x in (args.three_d, args.motion, args.target) if x]
            if len(set(given)) > 1:
                ap.error("give the --3d --motion target once, got %s" % ", ".join("'%s'" % x for x in given))
            args.three_d = given[0] if given else ""
        args.target = None if args.text is not None else (args.three_d or args.target or bf.DEFAULT_TARGET_3D)
        if args.foam is not None and args.foam < 1:
            ap.error("--3d --foam needs a number of bubbles of at least 1 (--foam 12), got %d" % args.foam)
    elif args.motion is not None:
        if args.motion and args.target is not None and args.motion != args.target:
            ap.error("give the --motion target once (--motion TARGET), got '%s' and '%s'"
                     % (args.motion, args.target))
        args.target = args.motion or args.target or bf.DEFAULT_TARGET
        if args.foam is not None and args.foam < 1:
            ap.error("--foam needs a number of bubbles of at least 1 (--foam 6 --motion), got %d" % args.foam)
        args.interpolation = (args.interpolation or "smooth").lower()
        if args.interpolation not in ("smooth", "linear"):
            ap.error("--interpolation for --motion is smooth or linear, got '%s'" % args.interpolation)
    else:
        if args.interpolation is not None:
            ap.error("--interpolation applies to --morph (hold, linear) and --motion (smooth, linear)")
        if args.foam is not None and args.foam < 1:
            ap.error("--foam needs a number of bubbles of at least 1 (--foam 8), got %d" % args.foam)
        if args.text is not None:
            if args.target is not None:
                ap.error("--text draws its own target (the word), got the extra argument '%s'"
                         % args.target)
            if not args.text.strip():
                ap.error("--text needs a word to draw (--text Hi), got an empty one")
            if "|" in args.text:
                ap.error("--text takes one word; '|' separates the words of a Text Target "
                         "sequence, which this demo does not run (got '%s')" % args.text)
            args.text = args.text.strip()
        args.target = bf.DEFAULT_TARGET if args.target is None else args.target
    if args.size < 16:
        ap.error("--size must be at least 16 pixels, got %d" % args.size)
    return args


def still_field(image, preset):
    """Image To Driver Field of a still image with the preset's field settings
    (field.vti of the temporal demos: the first keyframe's field)."""
    field = simple.ImageToDriverField(Input=image)
    field.MaskArray = ["POINTS", "TargetMask"]
    for k, v in bf.PRESETS[preset]["field"].items():
        setattr(field, k, v)
    return field


def metrics_row(metrics, t):
    """The one-row table of a Bubble Shape Metrics proxy at time t, a dict."""
    metrics.UpdatePipeline(t)
    table = servermanager.Fetch(metrics)
    out = {}
    for i in range(table.GetNumberOfColumns()):
        col = table.GetColumn(i)
        out[table.GetColumnName(i)] = col.GetValue(0) if col.GetNumberOfTuples() else float("nan")
    return out


def prepare_out(out):
    """The output folder with frames/, without a previous run's frames and
    bubble/*.vtp (a longer run before would leave extra ones behind)."""
    os.makedirs(os.path.join(out, "frames"), exist_ok=True)
    for sub, pattern in (("frames", r"frame_\d{4,}\.png$"), ("bubble", r"bubble_\d+_\d+\.vtp$")):
        folder = os.path.join(out, sub)
        if os.path.isdir(folder):
            for name in os.listdir(folder):
                if re.match(pattern, name):
                    os.remove(os.path.join(folder, name))
    return out


def render_frame(view, flow, t, out, k, size):
    """Frame k at time t: the picture, and the bubble's loops (None: stopped)."""
    view.ViewTime = t
    flow.UpdatePipeline(t)
    # SaveScreenshot renders the view itself (an extra Render would draw twice)
    simple.SaveScreenshot(os.path.join(out, "frames", "frame_%04d.png" % k), view,
                          ImageResolution=[size, size])
    loops = bf.loops_of(bf.fetch(flow, t))
    if not loops:
        sys.stderr.write("demo: the simulation stopped at t = %g (see the error above)\n" % t)
        return None
    return loops


def write_movie(frames, movie, rate=15):
    """bubble.avi from the frames already drawn (FFMPEG, as SaveAnimation
    writes it; the frames are not rendered a second time)."""
    from vtkmodules.vtkIOFFMPEG import vtkFFMPEGWriter
    from vtkmodules.vtkIOImage import vtkPNGReader
    writer = vtkFFMPEGWriter()
    writer.SetFileName(movie)
    writer.SetRate(rate)
    reader = vtkPNGReader()
    for k, frame in enumerate(frames):
        reader.SetFileName(frame)
        reader.Modified()
        reader.Update()
        if k == 0:
            writer.SetInputConnection(reader.GetOutputPort())
            writer.Start()
        writer.Write()
    writer.End()
    if writer.GetError() or not os.path.isfile(movie) or os.path.getsize(movie) == 0:
        raise RuntimeError("vtkFFMPEGWriter failed on %s" % movie)


def write_series_outputs(view, flow, out, size, nframes):
    """final.png, bubble.pvd (+ bubble/*.vtp) and bubble.avi (the frames
    frame_0000.png ... in order). Returns the movie's name or None."""
    t0 = time.time()
    simple.SaveScreenshot(os.path.join(out, "final.png"), view, ImageResolution=[size, size])
    simple.SaveData(os.path.join(out, "bubble.pvd"), proxy=flow, WriteTimeSteps=1,
                    DataMode="Binary")
    movie = write_animation(out, nframes)
    if movie:
        bf.log("wrote final.png, bubble.pvd and bubble.avi in %.1f s" % (time.time() - t0))
    return movie


class _StderrToFile:
    """Sends this process's standard error (file descriptor 2, where FFmpeg's
    libraries print "[swscaler @ ...] deprecated pixel format used" once per
    frame) to a log file while the movie is encoded, so the demo's own
    output stays its progress and its result."""

    def __init__(self, path):
        self.path = path

    def __enter__(self):
        sys.stderr.flush()
        self.log = open(self.path, "wb")
        self.saved = os.dup(2)
        os.dup2(self.log.fileno(), 2)
        return self

    def __exit__(self, *exc):
        sys.stderr.flush()
        os.dup2(self.saved, 2)
        os.close(self.saved)
        self.log.close()
        return False


def write_animation(out, nframes):
    """bubble.avi from out/frames/frame_NNNN.png (its file name), or None with
    a message when the movie cannot be written (the other outputs stay).
    FFmpeg's own messages go to out/ffmpeg.log."""
    movie = os.path.join(out, "bubble.avi")
    log = os.path.join(out, "ffmpeg.log")
    try:
        with _StderrToFile(log):
            write_movie([os.path.join(out, "frames", "frame_%04d.png" % k)
                         for k in range(nframes)], movie, rate=15)
    except Exception as e:  # keep the rest of the outputs
        sys.stderr.write("demo: could not write the animation: %s (FFmpeg's messages: %s)\n"
                         % (e, log))
        return None
    return os.path.basename(movie)


def goal_words(result):
    missed = [k for k, ok in sorted(result["goals_met"].items()) if not ok]
    return "goals met" if not missed else "missed: " + ", ".join(missed)


def run_morph(args):
    """--morph A,B,C: the bubble through keyframed targets (a .series file)."""
    images = [os.path.abspath(x) for x in args.images]
    for given in args.images:
        problem = bf.check_image(given)
        if problem:
            sys.stderr.write("demo: %s\n" % problem)
            return 2
    out = prepare_out(os.path.abspath(args.out))
    start = time.time()

    ext = os.path.splitext(images[0])[1].lower() or ".png"
    series = os.path.join(out, "morph%s.series" % ext)
    interpolation = {"hold": "Hold", "linear": "Linear"}[args.interpolation]
    p = bf.build_morph_pipeline(images, series, args.hold, args.blend, interpolation,
                                preset=args.preset)
    for kf in p.keyframes:
        kf["target"].UpdatePipeline()
        if kf["target"].GetDataInformation().GetNumberOfPoints() == 0:
            sys.stderr.write("demo: could not read '%s' as an image (see the error above)\n"
                             % kf["image"])
            return 2
    # Through the series, keyframe by keyframe: images of different sizes are
    # refused by the reader (its error names both files and sizes).
    for kf in p.keyframes:
        p.reader.UpdatePipeline(kf["start"])
        if p.reader.GetDataInformation().GetNumberOfPoints() == 0:
            sys.stderr.write("demo: the morph cannot use keyframe %d, '%s' (see the reader's error "
                             "above; the images of a morph must share their size)\n"
                             % (kf["index"], kf["image"]))
            return 2
    field0 = still_field(p.keyframes[0]["target"], args.preset)
    field0.UpdatePipeline()
    if field0.GetDataInformation().GetNumberOfPoints() == 0:
        sys.stderr.write("demo: no driver field for '%s' (see the error above)\n" % images[0])
        return 2
    simple.SaveData(os.path.join(out, "field.vti"), proxy=field0, DataMode="Binary")

    times = p.times
    bf.log("morph through %s (%s, hold %g, blend %g), %d frames to t = %g"
           % (", ".join(os.path.basename(x) for x in images), interpolation, args.hold, args.blend,
              len(times), times[-1]))

    # The picture's target is the temporal target as the flow sees it: the
    # held image, or with Linear the blended signed distance (its zero level
    # is the morphing outline) of a second reader of the same series.
    display = p.extra["display"]
    if interpolation == "Linear":
        display_field = simple.ImageToDriverField(Input=display)
        display_field.MaskArray = ["POINTS", "TargetMask"]  # (its array domain may pick another)
        shown = simple.TemporalInterpolator(Input=display_field)
        view = make_view(p, [args.size, args.size], shown, "SignedDistance",
                         [-0.5, 0.78, 0.78, 0.78, 0.5, 1.0, 1.0, 1.0])
    else:
        view = make_view(p, [args.size, args.size], display)

    judged = {}
    for kf in p.keyframes:
        kf["frame_time"] = bf.frame_time_at_or_before(times, kf["time"])
        judged.setdefault(kf["frame_time"], []).append(kf)
    centroids = []
    every = max(1, len(times) // 10)
    for k, t in enumerate(times):
        loops = render_frame(view, p.flow, t, out, k, args.size)
        if loops is None:
            return 1
        centroids.append(bf.area_centroid(loops[0])[0])
        for kf in judged.get(t, []):
            kf["result"] = bf.keyframe_result(bf.metrics_against(p.flow, kf["target"], t))
            r = kf["result"]
            bf.log("keyframe %d (%s) at t = %g: IoU %.4f, Hausdorff %.2f px, area error %.2e: %s"
                   % (kf["index"], os.path.basename(kf["image"]), t, r["iou"], r["hausdorff_px"],
                      r["area_error"], goal_words(r)))
        if k % every == 0 or k == len(times) - 1:
            bf.log("frame %d/%d  t = %.2f  %.1f s" % (k, len(times) - 1, t, time.time() - start))
    movie = write_series_outputs(view, p.flow, out, args.size, len(times))

    keyframes = []
    for kf in p.keyframes:
        # jitter: RMS centroid speed over the last quarter of the hold
        window = [(c, t) for c, t in zip(centroids, times)
                  if kf["end"] - 0.25 * args.hold - 1e-9 <= t <= kf["frame_time"] + 1e-9]
        pixel = kf["target"].PixelSize
        entry = {"index": kf["index"], "target": kf["image"], "start": kf["start"],
                 "end": kf["end"], "time": kf["frame_time"],
                 "jitter_px_per_time": bf.jitter([c for c, _ in window], [t for _, t in window],
                                                 fraction=1.0) / pixel}
        entry.update(kf["result"])
        keyframes.append(entry)
    last = keyframes[-1]
    metrics = {
        "mode": "morph",
        "targets": images,
        "series": os.path.basename(series),
        "interpolation": args.interpolation,
        "hold": args.hold,
        "blend": args.blend,
        "preset": args.preset,
        "frames": len(times),
        "simulated_time": times[-1],
        "goals": {"iou_min": bf.KEYFRAME_GOALS["iou"],
                  "hausdorff_px_max": bf.KEYFRAME_GOALS["hausdorff_px"]},
        "keyframes": keyframes,
        "all_goals_met": all(kf["met"] for kf in keyframes),
        # the last keyframe's, as the default demo reports its one target
        "iou": last["iou"],
        "hausdorff_px": last["hausdorff_px"],
        "mean_distance_px": last["mean_distance_px"],
        "area_error": last["area_error"],
        "max_corner_gap_px": last["max_corner_gap_px"],
        "jitter_px_per_time": last["jitter_px_per_time"],
        "wall_time_s": time.time() - start,
        "animation": movie,
    }
    bf.write_json(os.path.join(out, "metrics.json"), metrics)
    bf.log("done in %.1f s: %d of %d keyframes meet the goals (IoU >= %g, Hausdorff <= %g px) -> %s"
           % (metrics["wall_time_s"], sum(kf["met"] for kf in keyframes), len(keyframes),
              bf.KEYFRAME_GOALS["iou"], bf.KEYFRAME_GOALS["hausdorff_px"], out))
    return 0


def run_motion(args):
    """--motion [TARGET]: a target moved along a keyframed path by Target Motion."""
    problem = bf.check_image(args.target)
    if problem:
        sys.stderr.write("demo: %s\n" % problem)
        return 2
    out = prepare_out(os.path.abspath(args.out))
    start = time.time()

    interpolation = {"smooth": "Smooth", "linear": "Linear"}[args.interpolation]
    bubbles = args.foam or 0
    p = bf.build_motion_pipeline(args.target, interpolation=interpolation, preset=args.preset,
                                 bubbles=bubbles)
    image, mask = p.extra["image"], p.extra["mask"]
    image.UpdatePipeline()
    if image.GetDataInformation().GetNumberOfPoints() == 0:
        sys.stderr.write("demo: could not read '%s' as an image (see the error above)\n" % args.target)
        return 2
    field0 = still_field(image, args.preset)
    field0.UpdatePipeline()
    if field0.GetDataInformation().GetNumberOfPoints() == 0:
        sys.stderr.write("demo: no driver field for '%s' (see the error above)\n" % args.target)
        return 2
    # the field the flow moves: the target at the first keyframe (still here)
    simple.SaveData(os.path.join(out, "field.vti"), proxy=field0, DataMode="Binary")

    times = p.times
    capture = p.keyframes[0]["time"]
    bf.log("target %s moving (%s) from t = %g to %g, %d frames"
           % (os.path.basename(args.target), interpolation, capture, p.keyframes[-1]["time"],
              len(times)))
    view = make_view(p, [args.size, args.size], mask, bubbles=bubbles)
    probe = simple.BubbleShapeMetrics(Input=p.flow, Target=mask)

    judged = {}
    for kf in p.keyframes:
        kf["frame_time"] = bf.frame_time_at_or_before(times, kf["time"])
        judged.setdefault(kf["frame_time"], []).append(kf)
    track = {"time": [], "iou": [], "centroid_lag_px": []}
    lags, target_centres = [], []
    every = max(1, len(times) // 10)
    pixel = image.PixelSize
    for k, t in enumerate(times):
        loops = render_frame(view, p.flow, t, out, k, args.size)
        if loops is None:
            return 1
        (bx, by) = bf.union_centroid(loops) if bubbles else bf.area_centroid(loops[0])[0]
        row = metrics_row(probe, t)
        (cx, cy), offset, angle, scale = bf.motion_pose(mask, t)
        lag = (bx - cx, by - cy)
        lags.append(lag)
        target_centres.append((cx, cy))
        track["time"].append(t)
        track["iou"].append(row.get("IoU"))
        track["centroid_lag_px"].append(math.hypot(*lag) / pixel)
        for kf in judged.get(t, []):
            r = bf.keyframe_result(row)
            r["centroid_lag_px"] = math.hypot(*lag) / pixel
            kf["result"] = r
            bf.log("keyframe %d at t = %g (offset %.1f, %.1f, angle %.1f deg): IoU %.4f, Hausdorff "
                   "%.2f px, centroid lag %.3f px: %s"
                   % (kf["index"], t, offset[0], offset[1], math.degrees(angle), r["iou"],
                      r["hausdorff_px"], r["centroid_lag_px"], goal_words(r)))
        if k % every == 0 or k == len(times) - 1:
            bf.log("frame %d/%d  t = %.2f  IoU %.4f  lag %.3f px  %.1f s"
                   % (k, len(times) - 1, t, row.get("IoU"), math.hypot(*lag), time.time() - start))
    simple.Delete(probe)
    movie = write_series_outputs(view, p.flow, out, args.size, len(times))

    after = [i for i, t in enumerate(times) if t >= capture - 1e-9]
    worst_iou = min(after, key=lambda i: track["iou"][i])
    worst_lag = max(after, key=lambda i: track["centroid_lag_px"][i])
    speeds = [math.hypot(target_centres[i][0] - target_centres[i - 1][0],
                         target_centres[i][1] - target_centres[i - 1][1]) / (times[i] - times[i - 1])
              for i in range(1, len(times)) if times[i] > times[i - 1]]
    tracking = {
        "from_time": capture,
        "to_time": times[-1],
        "min_iou": track["iou"][worst_iou],
        "min_iou_time": times[worst_iou],
        "max_centroid_lag_px": track["centroid_lag_px"][worst_lag],
        "max_centroid_lag_time": times[worst_lag],
        "mean_centroid_lag_px": sum(track["centroid_lag_px"][i] for i in after) / len(after),
        "max_target_speed_px_per_time": (max(speeds) if speeds else 0.0) / pixel,
        "goals": {"iou_min": bf.KEYFRAME_GOALS["iou"], "centroid_lag_px_max": 0.5},
    }
    tracking["goals_met"] = {"iou": bool(tracking["min_iou"] >= bf.KEYFRAME_GOALS["iou"]),
                             "centroid_lag_px": bool(tracking["max_centroid_lag_px"] <= 0.5)}
    tracking["met"] = all(tracking["goals_met"].values())
    keyframes = []
    for kf in p.keyframes:
        entry = {k: v for k, v in kf.items() if k in ("index", "offset", "angle_deg", "scale")}
        entry["time"] = kf["frame_time"]
        entry.update(kf["result"])
        keyframes.append(entry)
    # jitter relative to the target: RMS speed of the centroid lag over the
    # last 20 % of the frames (the target itself moves until the end)
    n = len(times)
    first = max(1, int(math.floor(n * 0.8)))
    rel = [math.hypot(lags[i][0] - lags[i - 1][0], lags[i][1] - lags[i - 1][1]) / (times[i] - times[i - 1])
           for i in range(first, n) if times[i] > times[i - 1]]
    final = keyframes[-1]
    metrics = {
        "mode": "motion",
        "target": os.path.abspath(args.target),
        "requested_bubbles": bubbles or 1,
        "interpolation": args.interpolation,
        "preset": args.preset,
        "capture_time": capture,
        "track_keyframes": {k: v for k, v in p.extra["track"].items()},
        "frames": n,
        "simulated_time": times[-1],
        "goals": {"iou_min": bf.KEYFRAME_GOALS["iou"],
                  "hausdorff_px_max": bf.KEYFRAME_GOALS["hausdorff_px"]},
        "keyframes": keyframes,
        "tracking": tracking,
        "track": track,
        "all_goals_met": all(kf["met"] for kf in keyframes) and tracking["met"],
        "iou": final["iou"],
        "hausdorff_px": final["hausdorff_px"],
        "mean_distance_px": final["mean_distance_px"],
        "area_error": final["area_error"],
        "max_corner_gap_px": final["max_corner_gap_px"],
        "jitter_px_per_time": (math.sqrt(sum(v * v for v in rel) / len(rel)) if rel else 0.0) / pixel,
        "wall_time_s": time.time() - start,
        "animation": movie,
    }
    if bubbles > 0:
        # a foam: the union judged as above, plus every bubble's own area
        areas = bf.bubble_areas(bf.fetch(p.flow, times[-1]))
        metrics["bubbles"] = len(areas)
        metrics["bubble_areas"] = [{"bubble": k, "area": a, "target_area": ta,
                                    "area_error": abs(a - ta) / ta if ta else float("nan")}
                                   for k, (a, ta) in enumerate(areas)]
        metrics["max_bubble_area_error"] = max(e["area_error"] for e in metrics["bubble_areas"]) \
            if areas else float("nan")
    bf.write_json(os.path.join(out, "metrics.json"), metrics)
    bf.log("done in %.1f s: %d of %d keyframes meet the goals; tracking after t = %g: min IoU %.4f, "
           "max centroid lag %.3f px -> %s"
           % (metrics["wall_time_s"], sum(kf["met"] for kf in keyframes), len(keyframes), capture,
              tracking["min_iou"], tracking["max_centroid_lag_px"], out))
    return 0


def main(argv):
    try:
        args = parse_args(argv)
    except SystemExit as e:  # argparse's usage errors (exit status 2) and --help (0)
        return e.code if isinstance(e.code, int) else 2
    if args.morph is not None:
        return run_morph(args)
    if args.three_d is not None and args.motion is not None:
        import demo3d_motion
        return demo3d_motion.run(args)
    if args.motion is not None:
        return run_motion(args)
    if args.three_d is not None:  # with --foam N: connected 3D bubbles
        import demo3d
        return demo3d.run_3d(args)
    if args.foam is not None:
        return run_foam(args)
    if args.text is not None:
        return run_text(args)
    return run_single(args)


def run_single(args):
    """The default demo: one still target, one bubble."""
    problem = bf.check_image(args.target)
    if problem:
        sys.stderr.write("demo: %s\n" % problem)
        return 2
    p = bf.build_pipeline(args.target, preset=args.preset)
    return run_still(args, p, os.path.basename(args.target),
                     "could not read '%s' as an image" % args.target,
                     {"target": os.path.abspath(args.target)})


def run_foam(args):
    """--foam N [TARGET]: N bubbles filling the target, started shrunk so they
    grow into it; judged by the union of the bubbles."""
    problem = bf.check_image(args.target)
    if problem:
        sys.stderr.write("demo: %s\n" % problem)
        return 2
    p = bf.build_foam_pipeline(args.target, args.foam, preset=args.preset)
    return run_still(args, p, "%s, a foam of %d bubbles (seed scale %g)"
                     % (os.path.basename(args.target), args.foam, bf.FOAM_SEED_SCALE),
                     "could not read '%s' as an image" % args.target,
                     {"mode": "foam", "target": os.path.abspath(args.target),
                      "requested_bubbles": args.foam, "seed_scale": bf.FOAM_SEED_SCALE},
                     bubbles=args.foam)


def run_text(args):
    """--text WORD: the word drawn by Text Target with its counters open, one
    bubble per letter without holes and a small foam around each letter with
    holes; judged by the union against the glyph mask, and each counter open."""
    import text_foam
    p = bf.build_text_pipeline(args.text, preset=args.preset)
    p.foam_seed.UpdatePipeline()
    areas = bf.fetch(p.foam_seed).GetFieldData().GetArray("TargetArea")
    bubbles = areas.GetNumberOfTuples() if areas is not None else 0

    def judge_holes(metrics, loops):
        holes = text_foam.hole_cover(bf.fetch(p.reader), loops)
        metrics["holes"] = holes
        metrics["max_hole_covered_fraction"] = max([h["covered_fraction"] for h in holes] or [0.0])
        metrics["goals"]["hole_covered_fraction_max"] = text_foam.HOLE_COVER_MAX
        metrics["goals_met"]["holes_open"] = bool(
            metrics["max_hole_covered_fraction"] <= text_foam.HOLE_COVER_MAX)
        metrics["all_goals_met"] = all(metrics["goals_met"].values())
        bf.log("%d counters, the worst covered by bubbles on %.2f %% of its pixels"
               % (len(holes), 100.0 * metrics["max_hole_covered_fraction"]))

    return run_still(args, p, "the word '%s' (%d bubbles)" % (args.text, bubbles),
                     "Text Target could not draw '%s'" % args.text,
                     {"mode": "text", "word": args.text}, bubbles=max(1, bubbles),
                     judge=judge_holes)


def run_still(args, p, what, unreadable, info, bubbles=0, judge=None):
    """One still target: the default demo, --foam and --text. `p` is the built
    pipeline, `unreadable` the message when its target is empty, `info` goes
    into metrics.json; `bubbles` > 0 colours each bubble and reports the
    bubbles' areas; `judge(metrics, loops)` adds judgements of the last
    frame's loops."""
    out = prepare_out(os.path.abspath(args.out))
    start = time.time()
    for proxy, problem in ((p.reader, unreadable), (p.field, "no driver field for %s" % what),
                           (p.seed, "no seed bubbles for %s" % what)):
        proxy.UpdatePipeline()
        if proxy.GetDataInformation().GetNumberOfPoints() == 0:
            sys.stderr.write("demo: %s (see the error above)\n" % problem)
            return 2
    times = p.times
    bf.log("target %s, %d frames to t = %g" % (what, len(times), times[-1]))

    simple.SaveData(os.path.join(out, "field.vti"), proxy=p.field, DataMode="Binary")

    view = make_view(p, [args.size, args.size], bubbles=bubbles)
    centroids = []
    every = max(1, len(times) // 10)
    for k, t in enumerate(times):
        loops = render_frame(view, p.flow, t, out, k, args.size)
        if loops is None:
            return 1
        centroids.append(bf.union_centroid(loops))
        if k % every == 0 or k == len(times) - 1:
            bf.log("frame %d/%d  t = %.2f  %.1f s" % (k, len(times) - 1, t, time.time() - start))
    movie = write_series_outputs(view, p.flow, out, args.size, len(times))

    m = bf.shape_metrics(p, times[-1])
    pixel = p.reader.PixelSize
    metrics = dict(info)
    metrics.update({
        "preset": args.preset,
        "frames": len(times),
        "simulated_time": times[-1],
        "iou": m.get("IoU"),
        "hausdorff_px": m.get("HausdorffDistance"),
        "mean_distance_px": m.get("MeanDistance"),
        "area_error": m.get("AreaError"),
        "max_corner_gap_px": m.get("MaxCornerGap"),
        "jitter_px_per_time": bf.jitter(centroids, times) / pixel,
        "wall_time_s": time.time() - start,
        "animation": movie,
    })
    if bubbles > 0:
        # judged as one shape (the union), plus every bubble's own area
        areas = bf.bubble_areas(bf.fetch(p.flow, times[-1]))
        metrics["bubbles"] = len(areas)
        metrics["bubble_areas"] = [{"bubble": k, "area": a, "target_area": ta,
                                    "area_error": abs(a - ta) / ta if ta else float("nan")}
                                   for k, (a, ta) in enumerate(areas)]
        metrics["max_bubble_area_error"] = max(e["area_error"] for e in metrics["bubble_areas"]) \
            if areas else float("nan")
    # one bubble or the union of many, judged by the keyframe goals
    result = bf.keyframe_result(m)
    metrics["goals"] = {"iou_min": bf.KEYFRAME_GOALS["iou"],
                        "hausdorff_px_max": bf.KEYFRAME_GOALS["hausdorff_px"]}
    metrics["goals_met"] = result["goals_met"]
    metrics["all_goals_met"] = result["met"]
    if judge is not None:
        judge(metrics, loops)
    bf.write_json(os.path.join(out, "metrics.json"), metrics)
    bf.log("done in %.1f s: IoU %.4f, Hausdorff %.2f px, area error %.2e, jitter %.2e px/time, "
           "%s -> %s" % (metrics["wall_time_s"], metrics["iou"], metrics["hausdorff_px"],
                         metrics["area_error"], metrics["jitter_px_per_time"],
                         goal_words(metrics), out))
    return 0


if __name__ == "__main__":
    rc = main(sys.argv[1:])
    sys.stdout.flush()
    sys.stderr.flush()
    # pvpython's teardown of the Mesa/GLX contexts under Xvfb fails with
    # "GLXBadContext" after SaveAnimation and would turn a good run into exit
    # code 1; every file is written and closed by now, so leave directly.
    os._exit(rc)
