"""The demo's modes as README documents them, run from a working
directory of their own with the user's environment (no plugin or Python path
from the test; scripts/demo starts its own Xvfb and pvpython and checks the
build):

    <source>/scripts/demo --morph circle.png,star.png,heart.png --out DIR
    <source>/scripts/demo --motion --out DIR
    <source>/scripts/demo --foam 6 --out DIR
    <source>/scripts/demo --foam 6 --motion --out DIR
    <source>/scripts/demo --text Hello --out DIR
    <source>/scripts/demo --3d --out DIR          (Data/Targets3D/jack.vti)
    <source>/scripts/demo --3d egg.stl --out DIR  (an STL written here by ParaView)

then looks at what they wrote: every output of the default demo (bubble.pvd
and one .vtp per frame, field.vti, frames/frame_NNNN.png one per frame,
final.png, bubble.avi with as many frames, metrics.json), the morph's .series
file, one metrics entry per keyframe with the goals met (IoU >= 0.97,
Hausdorff <= 3 px; for the motion also the tracking summary: IoU >= 0.97 with
the moving mask after the capture phase, centroid lag <= 0.5 px), and that
the frames show the temporal target with the blue bubble (in the morph the
picture at the end of each hold overlaps that keyframe's image best; in the
motion the gray area follows the offsets). The foam and the word: the union
of the bubbles meets the same goals, every bubble keeps its target area,
the frames show each bubble in a saturated colour of its own, the word's
counters (e, o) stay open (bubbles cover at most 2 % of each), and argument
errors (--foam 0, an empty --text, --foam with --morph) end with status 2
and a message saying what is wrong. The 3D runs: the outputs, the goals of
issue 13 (IoU >= 0.95, Hausdorff <= 2 voxels, volume error <= 0.1 %), the
bubble's colours growing over the gray target, and the refusals of a
missing 3D target and of an image given to --3d.

A build tree other than <source>/build is passed to the demo as BF_BUILD
(as Testing/Pictures does), so it runs this tree's plugin.
"""
import json
import os
import shutil
import subprocess
import sys
import time

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

from demo_run import user_environment  # the user's environment (shared with the other demo tests)

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEMO = os.path.join(SOURCE, "scripts", "demo")
TARGETS = os.path.join(SOURCE, "Data", "Targets")
WORK = os.path.join(os.environ.get("BUBBLEFLOW_TEST_TEMP_DIR", "/tmp"), "demo_modes")

failures = []


def check(cond, what):
    print(("ok:   " if cond else "FAIL: ") + what)
    sys.stdout.flush()
    if not cond:
        failures.append(what)
    return cond


def run_demo(args, out, out_arg=None):
    """Runs scripts/demo ARGS --out OUT from a directory of its own (WORK/cwd;
    out_arg: OUT as written on the command line, relative to it); returns
    (exit status, output, seconds). One retry when Xvfb could not start
    (concurrent xvfb-run -a calls can race for a display)."""
    cwd = os.path.join(WORK, "cwd")
    os.makedirs(cwd, exist_ok=True)
    cmd = [DEMO] + args + ["--out", out_arg or out]
    print("$ cd %s && %s" % (cwd, " ".join(cmd)))
    sys.stdout.flush()
    for attempt in range(2):
        shutil.rmtree(out, ignore_errors=True)
        start = time.time()
        proc = subprocess.run(cmd, cwd=cwd, env=user_environment(), stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, universal_newlines=True, timeout=240)
        seconds = time.time() - start
        text = proc.stdout
        if proc.returncode != 0 and "Xvfb failed to start" in text and attempt == 0:
            print("Xvfb did not start, once more")
            continue
        break
    print("\n".join(text.splitlines()[-25:]))
    if proc.returncode == 0:
        noise = [ln for ln in text.splitlines()
                 if "swscaler" in ln or "deprecated pixel format" in ln]
        check(not noise, "%s: no FFmpeg messages among the demo's output (%d lines)"
              % (" ".join(args), len(noise)))
        log = os.path.join(out, "ffmpeg.log")
        check(not os.path.isfile(os.path.join(out, "bubble.avi")) or os.path.isfile(log),
              "%s: FFmpeg's messages are kept in %s" % (" ".join(args), log))
    return proc.returncode, text, seconds


def read_png(path):
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    nx, ny, _ = img.GetDimensions()
    a = vtk_to_numpy(img.GetPointData().GetScalars())
    return a.reshape(ny, nx, -1)[:, :, :3].astype(int)


def gray_and_blue(path):
    """Pixel masks of the target's light gray (0.78) and the bubble's blue."""
    px = read_png(path)
    r, g, b = px[:, :, 0], px[:, :, 1], px[:, :, 2]
    gray = (abs(r - 199) <= 12) & (abs(g - 199) <= 12) & (abs(b - 199) <= 12)
    blue = (b >= 150) & (r <= 120) & (b - r >= 80)
    return gray, blue


def bubble_colours(path):
    """Pixels of saturated colour (the bubbles of a foam or a word) and the
    number of distinct hues among them (colours within 24 of each other and
    with at least 50 pixels count once)."""
    px = read_png(path)
    sat = (px.max(axis=2) - px.min(axis=2)) > 80
    colours = (px[sat] // 24).reshape(-1, 3)
    if len(colours) == 0:
        return sat, 0
    _, counts = np.unique(colours, axis=0, return_counts=True)
    return sat, int((counts >= 50).sum())


def avi_frames(path):
    ffprobe = shutil.which("ffprobe")
    if not ffprobe:
        return None
    out = subprocess.run([ffprobe, "-v", "error", "-count_frames", "-select_streams", "v:0",
                          "-show_entries", "stream=nb_read_frames", "-of", "csv=p=0", path],
                         stdout=subprocess.PIPE, universal_newlines=True).stdout.strip()
    try:
        return int(out.split(",")[0])
    except ValueError:
        return -1


def check_outputs(label, out, metrics, bubbles=0):
    """The default demo's outputs, one frame per simulated frame; with
    `bubbles` > 0 the final picture shows that many bubble colours instead
    of the one blue bubble."""
    n = metrics.get("frames", 0)
    for name in ("bubble.pvd", "field.vti", "final.png", "bubble.avi", "metrics.json"):
        path = os.path.join(out, name)
        check(os.path.isfile(path) and os.path.getsize(path) > 0, "%s: %s written" % (label, name))
    frames = sorted(f for f in os.listdir(os.path.join(out, "frames")) if f.endswith(".png")) \
        if os.path.isdir(os.path.join(out, "frames")) else []
    check(len(frames) == n and n > 0 and frames[-1] == "frame_%04d.png" % (n - 1),
          "%s: frames/ has one picture per frame (%d, metrics say %d)" % (label, len(frames), n))
    vtps = [f for f in os.listdir(os.path.join(out, "bubble")) if f.endswith(".vtp")] \
        if os.path.isdir(os.path.join(out, "bubble")) else []
    check(len(vtps) == n, "%s: bubble/ has one .vtp per frame (%d)" % (label, len(vtps)))
    if os.path.isfile(os.path.join(out, "bubble.pvd")):
        with open(os.path.join(out, "bubble.pvd")) as f:
            check(f.read().count("<DataSet ") == n, "%s: bubble.pvd lists %d time steps" % (label, n))
    check(metrics.get("animation") == "bubble.avi", "%s: metrics name the animation" % label)
    count = avi_frames(os.path.join(out, "bubble.avi"))
    if count is None:
        print("(no ffprobe: the AVI's frames are not counted)")
    else:
        check(count == n, "%s: bubble.avi has %s frames, one per frame (%d)" % (label, count, n))
    gray, blue = gray_and_blue(os.path.join(out, "final.png"))
    if bubbles > 0:
        sat, hues = bubble_colours(os.path.join(out, "final.png"))
        check(gray.sum() > 10000 and sat.sum() > 1000 and hues >= min(bubbles, 3),
              "%s: final.png shows the gray target (%d px) and the bubbles in saturated colours "
              "(%d px, %d colours for %d bubbles)" % (label, gray.sum(), sat.sum(), hues, bubbles))
    else:
        check(gray.sum() > 10000 and blue.sum() > 1000,
              "%s: final.png shows the gray target (%d px) and the blue bubble (%d px)"
              % (label, gray.sum(), blue.sum()))
    return frames


def load_metrics(label, out):
    path = os.path.join(out, "metrics.json")
    if not check(os.path.isfile(path), "%s: metrics.json exists" % label):
        return {}
    with open(path) as f:
        return json.load(f)


def check_keyframe_goals(label, keyframes):
    for kf in keyframes:
        check(kf.get("iou", 0) >= 0.97 and kf.get("hausdorff_px", 1e9) <= 3.0 and kf.get("met") is True,
              "%s: keyframe %s at t = %s meets the goals (IoU %.4f, Hausdorff %.2f px)"
              % (label, kf.get("index"), kf.get("time"), kf.get("iou", float("nan")),
                 kf.get("hausdorff_px", float("nan"))))


def covered(frame):
    """The picture's target and bubble (gray or blue pixels)."""
    gray, blue = gray_and_blue(frame)
    return gray | blue


def target_in_picture(image, size=512):
    """A 256x256 target image's shape (dark pixels) where the demo's view
    draws it: the camera spans the image's bounds (0..255) plus 2 %."""
    px = read_png(image)
    shape = px.mean(axis=2) < 128
    span = 255 * 1.02
    u = 127.5 + (np.arange(size) + 0.5 - 0.5 * size) * (span / size)
    idx = np.rint(u).astype(int)
    ok = (idx >= 0) & (idx < shape.shape[0])
    out = np.zeros((size, size), dtype=bool)
    sub = shape[np.ix_(idx[ok], idx[ok])]
    out[np.ix_(np.nonzero(ok)[0], np.nonzero(ok)[0])] = sub
    return out


def iou(a, b):
    return (a & b).sum() / float((a | b).sum())


shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
walls = {}

# --- ./scripts/demo, and ./scripts/demo my_shape.png --out my_out ---------------
# The main job on the default target (out/ of the repository is the user's
# default; here --out keeps the checkout clean), then README's "your own
# image" command as written, relative paths from the user's folder.
out = os.path.join(WORK, "default")
rc, text, walls["default"] = run_demo([], out)
check(rc == 0, "default demo: exit status 0 (got %d)" % rc)
m = load_metrics("default demo", out)
check_outputs("default demo", out, m)
check(m.get("all_goals_met") is True and os.path.basename(str(m.get("target", ""))) == "star.png",
      "default demo: the star, every goal met (IoU %s)" % m.get("iou"))
check("goals met" in text and "IoU" in text,
      "default demo: prints its result (IoU, goals) among its progress")
cwd = os.path.join(WORK, "cwd")
os.makedirs(cwd, exist_ok=True)
shutil.copy(os.path.join(TARGETS, "heart.png"), os.path.join(cwd, "my_shape.png"))
out = os.path.join(cwd, "my_out")
rc, text, walls["my_shape"] = run_demo(["my_shape.png"], out, out_arg="my_out")
check(rc == 0, "my_shape.png --out my_out: exit status 0 (got %d)" % rc)
m = load_metrics("my_shape.png", out)
check_outputs("my_shape.png", out, m)
check(m.get("all_goals_met") is True, "my_shape.png: every goal met (IoU %s)" % m.get("iou"))

# --- ./scripts/demo --morph ---------------------------------------------------
names = ("circle", "star", "heart")
images = [os.path.join(TARGETS, n + ".png") for n in names]
out = os.path.join(WORK, "morph")
rc, text, walls["morph"] = run_demo(["--morph", ",".join(images)], out)
check(rc == 0, "--morph: exit status 0 (got %d)" % rc)
m = load_metrics("--morph", out)
if m:
    check(m.get("mode") == "morph" and m.get("interpolation") == "linear",
          "--morph: metrics say mode morph, interpolation linear (the default)")
    check(m.get("targets") == images, "--morph: metrics list the three targets in order")
    kfs = m.get("keyframes", [])
    check(len(kfs) == 3, "--morph: one metrics entry per keyframe (%d)" % len(kfs))
    check([kf.get("time") for kf in kfs] == [40.0, 90.0, 140.0],
          "--morph: judged at the end of each hold (t = 40, 90, 140), got %s"
          % [kf.get("time") for kf in kfs])
    check([kf.get("target") for kf in kfs] == images, "--morph: each entry names its target")
    check_keyframe_goals("--morph", kfs)
    check(m.get("all_goals_met") is True, "--morph: all_goals_met")
    check(m.get("frames") == 141 and m.get("simulated_time") == 140.0,
          "--morph: 141 frames to t = 140 (hold 40, blend 10)")
    series = os.path.join(out, m.get("series") or "missing")
    if check(os.path.isfile(series), "--morph: the .series file is in the output folder"):
        with open(series) as f:
            files = json.load(f).get("files", [])
        check([(os.path.basename(e["name"]), e["time"]) for e in files] ==
              [("circle.png", 0), ("circle.png", 40), ("star.png", 50), ("star.png", 90),
               ("heart.png", 100), ("heart.png", 140)],
              "--morph: the .series holds each target from its start to the end of its hold: %s"
              % files)
    frames = check_outputs("--morph", out, m)
    if len(frames) == 141 and len(kfs) == 3:
        # the picture at the end of each hold shows that keyframe's target:
        # it overlaps that image best (the line adds a rim: IoU about 0.95)
        shapes = [target_in_picture(x) for x in images]
        for k, kf in enumerate(kfs):
            seen = covered(os.path.join(out, "frames", "frame_%04d.png" % int(kf["time"])))
            scores = [iou(seen, sh) for sh in shapes]
            others = max(sc for j, sc in enumerate(scores) if j != k)
            check(scores[k] >= 0.9 and scores[k] >= others + 0.05,
                  "--morph: frame at t = %g shows %s (picture IoU %s)"
                  % (kf["time"], names[k], ", ".join("%s %.3f" % (n, sc) for n, sc in zip(names, scores))))
        mid = covered(os.path.join(out, "frames", "frame_0045.png"))
        scores = [iou(mid, sh) for sh in shapes[:2]]
        check(max(scores) < 0.9, "--morph: mid-blend (t = 45) the picture is neither circle nor star "
              "(picture IoU %.3f, %.3f)" % tuple(scores))

# --- ./scripts/demo --motion ----------------------------------------------------
out = os.path.join(WORK, "motion")
rc, text, walls["motion"] = run_demo(["--motion"], out)
check(rc == 0, "--motion: exit status 0 (got %d)" % rc)
m = load_metrics("--motion", out)
if m:
    check(m.get("mode") == "motion" and m.get("interpolation") == "smooth" and
          os.path.basename(m.get("target", "")) == "star.png",
          "--motion: metrics say mode motion, smooth, star.png (the default)")
    kfs = m.get("keyframes", [])
    check(len(kfs) == 4, "--motion: one metrics entry per keyframe (%d)" % len(kfs))
    check([kf.get("time") for kf in kfs] == [30.0, 70.0, 110.0, 150.0],
          "--motion: keyframes at 30, 70, 110, 150 (after a capture phase of 30), got %s"
          % [kf.get("time") for kf in kfs])
    check_keyframe_goals("--motion", kfs)
    tr = m.get("tracking", {})
    check(tr.get("from_time") == 30.0, "--motion: tracking from the end of the capture phase")
    check(tr.get("min_iou", 0) >= 0.97, "--motion: min IoU with the moving mask after capture %.4f >= 0.97"
          % tr.get("min_iou", float("nan")))
    check(tr.get("max_centroid_lag_px", 1e9) <= 0.5, "--motion: max centroid lag %.3f px <= 0.5"
          % tr.get("max_centroid_lag_px", float("nan")))
    check(1.0 <= tr.get("max_target_speed_px_per_time", 0) <= 2.5,
          "--motion: the target moves slowly (at most %.2f px per time unit)"
          % tr.get("max_target_speed_px_per_time", float("nan")))
    check(m.get("all_goals_met") is True, "--motion: all_goals_met")
    check(len(m.get("track", {}).get("iou", [])) == m.get("frames"), "--motion: IoU tracked every frame")
    frames = check_outputs("--motion", out, m)
    if len(frames) == m.get("frames") and len(kfs) == 4:
        # the gray target moves with the offsets: the 512-px picture spans the
        # 256-px image's bounds (255 wide) plus 2 %
        per_px = 512 / (255 * 1.02)
        xs = []
        for kf in kfs:
            gray, blue = gray_and_blue(os.path.join(out, "frames", "frame_%04d.png" % int(kf["time"])))
            cov = gray | blue
            xs.append(np.nonzero(cov)[1].mean())
        shifts = [(x - xs[0]) / per_px for x in xs]
        want = [kf["offset"][0] for kf in kfs]
        print("--motion: covered area's x centre moved %s image px (offsets %s)"
              % (["%.1f" % s for s in shifts], want))
        check(all(abs(s - w) <= 2.0 for s, w in zip(shifts, want)),
              "--motion: the frames show the moving target (shifts within 2 px of the offsets)")

# --- ./scripts/demo --foam and --text: many bubbles, judged as one shape -----------
def check_many(label, m, bubbles):
    check(m.get("bubbles") == bubbles, "%s: %s bubbles in the last frame (want %d)"
          % (label, m.get("bubbles"), bubbles))
    check(m.get("iou", 0) >= 0.97 and m.get("hausdorff_px", 1e9) <= 3.0 and m.get("all_goals_met") is True,
          "%s: the union of the bubbles meets the goals (IoU %.4f >= 0.97, Hausdorff %.2f px <= 3)"
          % (label, m.get("iou", float("nan")), m.get("hausdorff_px", float("nan"))))
    check(len(m.get("bubble_areas", [])) == bubbles and m.get("max_bubble_area_error", 1) < 1e-6,
          "%s: every bubble keeps its target area (worst relative error %.2e)"
          % (label, m.get("max_bubble_area_error", float("nan"))))


# --- ./scripts/demo --foam 6 --motion: a foam on the moving target ------------------
out = os.path.join(WORK, "foam_motion")
rc, text, walls["foam motion"] = run_demo(["--foam", "6", "--motion"], out)
check(rc == 0, "--foam 6 --motion: exit status 0 (got %d)" % rc)
m = load_metrics("--foam 6 --motion", out)
if m:
    check(m.get("mode") == "motion" and m.get("requested_bubbles") == 6 and
          os.path.basename(m.get("target", "")) == "star.png",
          "--foam 6 --motion: metrics say mode motion, 6 bubbles, star.png (the default)")
    check(m.get("bubbles") == 6, "--foam 6 --motion: 6 bubbles in the last frame (got %s)" % m.get("bubbles"))
    kfs = m.get("keyframes", [])
    check(len(kfs) == 4, "--foam 6 --motion: one metrics entry per keyframe (%d)" % len(kfs))
    check_keyframe_goals("--foam 6 --motion", kfs)
    tr = m.get("tracking", {})
    check(tr.get("min_iou", 0) >= 0.97, "--foam 6 --motion: min union IoU with the moving mask after "
          "capture %.4f >= 0.97" % tr.get("min_iou", float("nan")))
    check(tr.get("max_centroid_lag_px", 1e9) <= 0.5, "--foam 6 --motion: max centroid lag of the union "
          "%.3f px <= 0.5" % tr.get("max_centroid_lag_px", float("nan")))
    check(len(m.get("bubble_areas", [])) == 6 and m.get("max_bubble_area_error", 1) < 1e-6,
          "--foam 6 --motion: every bubble keeps its target area (worst relative error %.2e)"
          % m.get("max_bubble_area_error", float("nan")))
    check(m.get("all_goals_met") is True, "--foam 6 --motion: all_goals_met")
    check_outputs("--foam 6 --motion", out, m, bubbles=6)

out = os.path.join(WORK, "foam")
rc, text, walls["foam"] = run_demo(["--foam", "6"], out)
check(rc == 0, "--foam 6: exit status 0 (got %d)" % rc)
m = load_metrics("--foam 6", out)
if m:
    check(m.get("mode") == "foam" and m.get("requested_bubbles") == 6 and
          os.path.basename(m.get("target", "")) == "star.png" and 0 < m.get("seed_scale", 0) < 1,
          "--foam 6: metrics say mode foam, 6 bubbles, star.png (the default), a seed scale below 1")
    check_many("--foam 6", m, 6)
    frames = check_outputs("--foam 6", out, m, bubbles=6)
    if frames:
        # the seed foam is shrunk: its bubbles grow, the coloured films spread out
        first, _ = bubble_colours(os.path.join(out, "frames", frames[0]))
        last, _ = bubble_colours(os.path.join(out, "frames", frames[-1]))
        spread = [np.ptp(np.nonzero(x)[1]) if x.any() else 0 for x in (first, last)]
        check(spread[0] < 0.97 * spread[1], "--foam 6: the foam grows (films span %d px wide in "
              "the first frame, %d in the last)" % tuple(spread))

def counter_cover(out, frame):
    """The counters of the word's glyph mask (field.vti's TargetMask, counters
    open) and the fraction of each covered by the bubbles of bubble/ at
    `frame` (pixel centres, matplotlib's point-in-path: not the demo's own
    code)."""
    sys.path.insert(0, os.path.join(SOURCE, "scripts"))
    import text_foam
    from matplotlib.path import Path
    from vtkmodules.vtkCommonCore import vtkIdList
    from vtkmodules.vtkIOXML import vtkXMLImageDataReader, vtkXMLPolyDataReader
    r = vtkXMLImageDataReader()
    r.SetFileName(os.path.join(out, "field.vti"))
    r.Update()
    img = r.GetOutput()
    nx, ny, _ = img.GetDimensions()
    mask = vtk_to_numpy(img.GetPointData().GetArray("TargetMask")).reshape(ny, nx) > 0.5
    p = vtkXMLPolyDataReader()
    p.SetFileName(os.path.join(out, "bubble", "bubble_0_%d.vtp" % frame))
    p.Update()
    poly = p.GetOutput()
    pts = vtk_to_numpy(poly.GetPoints().GetData())[:, :2]
    paths = []
    lines = poly.GetLines()
    lines.InitTraversal()
    ids = vtkIdList()
    while lines.GetNextCell(ids):
        paths.append(Path(pts[[ids.GetId(i) for i in range(ids.GetNumberOfIds())]]))
    o, h = img.GetOrigin(), img.GetSpacing()
    cover = []
    for hole in text_foam.holes_of(mask):
        j, i = np.nonzero(hole)
        xy = np.column_stack([o[0] + i * h[0], o[1] + j * h[1]])
        inside = np.zeros(len(xy), dtype=bool)
        for path in paths:
            inside |= path.contains_points(xy)
        cover.append(inside.mean())
    return cover


# A word with counters (e and o) and letters without (H, l, l): one bubble
# for each of those, three around each counter, the counters left open.
out = os.path.join(WORK, "text")
rc, text, walls["text"] = run_demo(["--text", "Hello"], out)
check(rc == 0, "--text Hello: exit status 0 (got %d)" % rc)
m = load_metrics("--text Hello", out)
if m:
    check(m.get("mode") == "text" and m.get("word") == "Hello", "--text Hello: metrics say mode text, word Hello")
    check_many("--text Hello", m, 3 + 2 * 3)  # H, l, l one each; e and o three each
    frames = check_outputs("--text Hello", out, m, bubbles=9)
    holes = m.get("holes", [])
    check(len(holes) == 2 and m.get("goals_met", {}).get("holes_open") is True,
          "--text Hello: metrics judge 2 counters open (%s)" % holes)
    if frames:
        cover = counter_cover(out, len(frames) - 1)
        check(len(cover) == 2 and max(cover) <= 0.02,
              "--text Hello: the last frame's bubbles leave both counters open (covered %s; "
              "at most 2 %%)" % ["%.4f" % c for c in cover])


# --- ./scripts/demo --3d: the default 3D target, and an STL of the user's ------------
def check_film_exports(label, out, m, n):
    """The soap film (issue 22): its liquid kept, and the renderer exports,
    final.gltf and mesh/bubble_NNNN.ply, read back by VTK's own readers with
    the last frame's points, colours and thickness."""
    from vtkmodules.util import numpy_support as ns
    from vtkmodules.vtkIOGeometry import vtkGLTFReader
    from vtkmodules.vtkIOPLY import vtkPLYReader
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    film = m.get("film", {})
    check(film.get("liquid_relative_change_max", 1) <= 1e-9,
          "%s: the film's liquid is kept to 1e-9 over the run (%s)"
          % (label, film.get("liquid_relative_change_max")))
    check(10.0 <= film.get("thickness_nm_min", 0) < film.get("thickness_nm_max", 0) <= 3000.0,
          "%s: the last film is between 10 nm and 3 um and not uniform (%s to %s nm)"
          % (label, film.get("thickness_nm_min"), film.get("thickness_nm_max")))
    plys = sorted(f for f in os.listdir(os.path.join(out, "mesh"))) \
        if os.path.isdir(os.path.join(out, "mesh")) else []
    check(len(plys) == n and all(f.endswith(".ply") for f in plys),
          "%s: one PLY per frame in mesh/ (%d, %d frames)" % (label, len(plys), n))
    vtp = os.path.join(out, "bubble", "bubble_0_%d.vtp" % (n - 1))
    if not plys or not os.path.isfile(vtp):
        return
    r = vtkXMLPolyDataReader()
    r.SetFileName(vtp)
    r.Update()
    last = r.GetOutput()
    xyz = ns.vtk_to_numpy(last.GetPoints().GetData())
    rgb = ns.vtk_to_numpy(last.GetPointData().GetArray("FilmColor")).astype(float)
    h = ns.vtk_to_numpy(last.GetPointData().GetArray("FilmThickness"))
    scale = float(np.abs(xyz).max())
    # PLY: vtkPLYReader gives the points and the colours ("RGB")
    ply = vtkPLYReader()
    ply.SetFileName(os.path.join(out, "mesh", plys[-1]))
    ply.Update()
    p = ply.GetOutput()
    same = p.GetNumberOfPoints() == len(xyz) and p.GetNumberOfCells() == last.GetNumberOfCells()
    check(same, "%s: %s has the last frame's %d points and %d triangles (read %d, %d)"
          % (label, plys[-1], len(xyz), last.GetNumberOfCells(), p.GetNumberOfPoints(),
             p.GetNumberOfCells()))
    if same:
        dx = np.abs(ns.vtk_to_numpy(p.GetPoints().GetData()) - xyz).max()
        colors = p.GetPointData().GetArray("RGB")
        dc = np.abs(ns.vtk_to_numpy(colors).astype(float) - rgb).max() if colors else 1e9
        check(dx <= 1e-6 * scale and dc == 0, "%s: the PLY's points (to %.1e) and colours "
              "(to %s) are the frame's" % (label, dx, dc))
        # the thickness, an extra vertex property VTK's reader skips: read it here
        with open(os.path.join(out, "mesh", plys[-1]), "rb") as f:
            data = f.read()
        head = data[:data.index(b"end_header\n") + len(b"end_header\n")]
        names = [line.split()[-1] for line in head.decode().splitlines()
                 if line.startswith("property float") or line.startswith("property uchar")]
        check(names[:7] == ["x", "y", "z", "red", "green", "blue", "film_thickness"],
              "%s: the PLY's vertex properties are x y z red green blue film_thickness (%s)"
              % (label, names[:7]))
        vertex = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("r", "u1"), ("g", "u1"),
                           ("b", "u1"), ("h", "<f4")])
        got = np.frombuffer(data, dtype=vertex, count=len(xyz), offset=len(head))
        dh = np.abs(got["h"] - h).max() / h.max()
        check(dh <= 1e-6, "%s: the PLY's film_thickness is the frame's (to %.1e)" % (label, dh))
    # glTF: vtkGLTFReader gives the mesh and its COLOR_0 (normalised to [0, 1])
    g = vtkGLTFReader()
    g.SetFileName(os.path.join(out, "final.gltf"))
    g.Update()
    it = g.GetOutput().NewIterator()
    it.InitTraversal()
    mesh = None if it.IsDoneWithTraversal() else it.GetCurrentDataObject()
    ok = mesh is not None and mesh.GetNumberOfPoints() == len(xyz)
    check(ok, "%s: final.gltf holds the last frame's %d points (read %s)"
          % (label, len(xyz), mesh.GetNumberOfPoints() if mesh else None))
    if ok:
        dx = np.abs(ns.vtk_to_numpy(mesh.GetPoints().GetData()) - xyz).max()
        c = mesh.GetPointData().GetArray("COLOR_0")
        dc = np.abs(255.0 * ns.vtk_to_numpy(c)[:, :3] - rgb).max() if c and c.GetNumberOfTuples() \
            else 1e9
        check(dx <= 1e-6 * scale and dc <= 0.5, "%s: final.gltf's points (to %.1e) and colours "
              "(to %.2f of 255) are the last frame's" % (label, dx, dc))


def check_3d(label, out, m, target):
    check(m.get("mode") == "3d" and m.get("target") == target,
          "%s: metrics say mode 3d, target %s" % (label, target))
    check(m.get("iou", 0) >= 0.95 and m.get("hausdorff_vox", 1e9) <= 2.0
          and m.get("volume_error", 1) <= 1e-3 and m.get("all_goals_met") is True,
          "%s: the bubble meets the 3D goals (IoU %.4f >= 0.95, Hausdorff %.2f <= 2 voxels, "
          "volume error %.1e <= 1e-3)" % (label, m.get("iou", float("nan")),
                                          m.get("hausdorff_vox", float("nan")),
                                          m.get("volume_error", float("nan"))))
    check(m.get("mean_distance_vox", 1e9) <= 1.0 and m.get("vertices", 0) > 100,
          "%s: mean distance %.2f voxels, %s vertices" % (label, m.get("mean_distance_vox",
                                                                        float("nan")),
                                                         m.get("vertices")))
    n = m.get("frames", 0)
    for name in ("bubble.pvd", "field.vti", "final.png", "bubble.avi", "metrics.json"):
        path = os.path.join(out, name)
        check(os.path.isfile(path) and os.path.getsize(path) > 0, "%s: %s written" % (label, name))
    frames = sorted(f for f in os.listdir(os.path.join(out, "frames")) if f.endswith(".png")) \
        if os.path.isdir(os.path.join(out, "frames")) else []
    check(len(frames) == n and n > 0, "%s: one picture per frame (%d, metrics say %d)"
          % (label, len(frames), n))
    if os.path.isfile(os.path.join(out, "bubble.pvd")):
        with open(os.path.join(out, "bubble.pvd")) as f:
            check(f.read().count("<DataSet ") == n, "%s: bubble.pvd lists %d surfaces" % (label, n))
    check(len(m.get("track", {}).get("volume_error", [])) == n and
          max(m["track"]["volume_error"] or [1]) <= 1e-3,
          "%s: the volume error of every frame is tracked and <= 1e-3" % label)
    check_film_exports(label, out, m, n)
    if len(frames) == n and n > 1:
        # the coloured bubble grows inside the gray target (R = G = B nearly)
        def bubble_px(frame):
            px = read_png(os.path.join(out, "frames", frame))
            drawn = np.any(np.abs(px - px[0, 0]) > 12, axis=2)
            return int((drawn & (px.max(axis=2) - px.min(axis=2) > 16)).sum()), int(drawn.sum())
        (first, _), (last, drawn) = bubble_px(frames[0]), bubble_px(frames[-1])
        check(last > 4 * first and last > 0.9 * drawn and drawn > 10000,
              "%s: the bubble grows to fill the target's picture (%d bubble px first, %d of %d "
              "drawn px last)" % (label, first, last, drawn))


jack = os.path.join(SOURCE, "Data", "Targets3D", "jack.vti")
out = os.path.join(WORK, "3d")
rc, text, walls["3d"] = run_demo(["--3d"], out)
check(rc == 0, "--3d: exit status 0 (got %d)" % rc)
m = load_metrics("--3d", out)
if m:
    check_3d("--3d", out, m, jack)

# A user's mesh: an ellipsoid written as STL (VTK's sphere, scaled), given
# by a name relative to the working directory.
def write_egg_stl(path):
    from vtkmodules.vtkCommonTransforms import vtkTransform
    from vtkmodules.vtkFiltersGeneral import vtkTransformPolyDataFilter
    from vtkmodules.vtkFiltersSources import vtkSphereSource
    from vtkmodules.vtkIOGeometry import vtkSTLWriter
    sphere = vtkSphereSource()
    sphere.SetRadius(20.0)
    sphere.SetThetaResolution(40)
    sphere.SetPhiResolution(30)
    scale = vtkTransform()
    scale.Scale(1.4, 1.0, 0.7)
    egg = vtkTransformPolyDataFilter()
    egg.SetInputConnection(sphere.GetOutputPort())
    egg.SetTransform(scale)
    writer = vtkSTLWriter()
    writer.SetInputConnection(egg.GetOutputPort())
    writer.SetFileName(path)
    writer.SetFileTypeToBinary()
    return writer.Write() == 1


cwd = os.path.join(WORK, "cwd")
os.makedirs(cwd, exist_ok=True)
stl = os.path.join(cwd, "egg.stl")
check(write_egg_stl(stl), "wrote the ellipsoid %s" % stl)
out = os.path.join(WORK, "3d-stl")
rc, text, walls["3d-stl"] = run_demo(["--3d", "egg.stl"], out)
check(rc == 0, "--3d egg.stl: exit status 0 (got %d)" % rc)
m = load_metrics("--3d egg.stl", out)
if m:
    check_3d("--3d egg.stl", out, m, stl)

for args, words in ((["--3d", "missing.vti"], "does not exist"),
                    (["--3d", os.path.join(TARGETS, "star.png")], "extension '.png'"),
                    (["--3d", jack, "--morph", "a.png,b.png"], "different demos")):
    rc, text, _ = run_demo(args, os.path.join(WORK, "bad"))
    check(rc == 2 and words in text, "%s: exit status 2 (got %d) and a message with '%s'"
          % (" ".join(args), rc, words))

for args, words in ((["--foam", "0"], "at least 1"), (["--foam", "0", "--motion"], "at least 1"),
                    (["--text", " "], "empty"),
                    (["--foam", "3", "--morph", "a.png,b.png"], "different demos"),
                    (["--text", "Hi", "star.png"], "extra argument")):
    rc, text, _ = run_demo(args, os.path.join(WORK, "bad"))
    check(rc == 2 and words in text, "%s: exit status 2 (got %d) and a message with '%s'"
          % (" ".join(args), rc, words))

print("wall times: %s" % ", ".join("%s %.1f s" % kv for kv in sorted(walls.items())))
if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all demo mode checks passed")
