"""Connected 3D bubbles taking a target with a hole, as docs/3d.md tells a
user to run it, from a working directory of its own with the user's
environment (demo_run.py):

    <source>/scripts/demo --3d --foam 12 <source>/Data/Targets3D/torus.vti --out DIR
    <source>/scripts/demo --3d --text BOB --out DIR

then looks at what the user gets: the default demo's outputs (bubble.pvd
and one .vtp per frame, field.vti, a picture per frame, final.png,
bubble.avi, metrics.json, final.gltf, one PLY per frame), metrics.json's
verdict (mode 3d-foam, 12 bubbles, the union's IoU >= 0.95 and Hausdorff
<= 2 voxels, every bubble's volume within 1e-9 of its target in every
frame: issue 19's goals), the last frame read back (12 bubbles by BubbleId,
the torus's hole open: no bubble crosses the ring's axis), the soap film
(metrics.json: the liquid kept to 1e-9 frame to frame, no film below the
10 nm floor, the exports with colours), the pictures (the bubbles in
several saturated interference colours, growing), and the argument errors of
--3d --foam 0 and --3d --text with a target. The 3D word: mode 3d-text, the
union's goals, 15 bubbles (one per letter, three around each of the five
counters of B, O, B), and every counter open: no vertex of the last frame
lies more than a pixel inside a counter of the word's glyphs (Text Target at
the demo's size, Depth 0).
"""
import json
import os
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

import demo_run

WORK = os.path.join(os.environ.get("BUBBLEFLOW_TEST_TEMP_DIR", "/tmp"), "demo_foam3d")
CWD = os.path.join(WORK, "cwd")
TORUS = os.path.join(demo_run.SOURCE, "Data", "Targets3D", "torus.vti")
# The torus of Data/Targets3D: ring radius 28 about (47.5, 47.5), tube 10.
AXIS = (47.5, 47.5)
HOLE_RADIUS = 28.0 - 10.0

failures = []


def check(cond, what):
    print(("ok:   " if cond else "FAIL: ") + what)
    sys.stdout.flush()
    if not cond:
        failures.append(what)
    return cond


def read_png(path):
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    nx, ny, _ = img.GetDimensions()
    return vtk_to_numpy(img.GetPointData().GetScalars()).reshape(ny, nx, -1)[:, :, :3].astype(int)


def saturated(px):
    """Pixels of a saturated colour (the bubbles; the target is gray)."""
    return (px.max(axis=2) - px.min(axis=2)) > 60


out = os.path.join(WORK, "out")
rc, text, seconds = demo_run.run_demo(["--3d", "--foam", "12", TORUS], out, CWD)
check(rc == 0, "--3d --foam 12 torus.vti: exit status 0 (got %d) in %.0f s" % (rc, seconds))
m = {}
path = os.path.join(out, "metrics.json")
if check(os.path.isfile(path), "metrics.json written"):
    with open(path) as f:
        m = json.load(f)
n = m.get("frames", 0)
check(m.get("mode") == "3d-foam" and m.get("bubble_count") == 12 and m.get("requested_bubbles") == 12,
      "metrics: mode 3d-foam with 12 bubbles (%s, %s)" % (m.get("mode"), m.get("bubble_count")))
check(m.get("iou", 0) >= 0.95 and m.get("hausdorff_vox", 1e9) <= 2.0 and m.get("all_goals_met") is True,
      "the union takes the torus: IoU %.4f >= 0.95, Hausdorff %.2f <= 2 voxels, goals met %s"
      % (m.get("iou", float("nan")), m.get("hausdorff_vox", float("nan")), m.get("all_goals_met")))
errors = [b.get("volume_error", 1) for b in m.get("bubbles", [])]
check(len(errors) == 12 and max(errors) <= 1e-9,
      "every bubble's volume within 1e-9 of its target at the end (worst %s)" % (max(errors) if errors else None))
track = m.get("track", {}).get("volume_error", [])
check(len(track) == n and n > 1 and max(track) <= 1e-9,
      "the worst bubble volume error of every frame <= 1e-9 (%d frames, worst %s)"
      % (len(track), max(track) if track else None))
film = m.get("film", {})
check(m.get("exports", {}).get("film") is True and film.get("liquid_relative_change_max", 1.0) <= 1e-9
      and film.get("thickness_nm_min", 0.0) >= 10.0,
      "the soap film on the foam: liquid kept to %s (<= 1e-9) frame to frame, thickness %s to %s nm (>= 10)"
      % (film.get("liquid_relative_change_max"), film.get("thickness_nm_min"), film.get("thickness_nm_max")))
for name in ("bubble.pvd", "field.vti", "final.png", "bubble.avi", "final.gltf"):
    check(os.path.isfile(os.path.join(out, name)) and os.path.getsize(os.path.join(out, name)) > 0,
          "%s written" % name)
frames = sorted(f for f in os.listdir(os.path.join(out, "frames"))) if os.path.isdir(os.path.join(out, "frames")) else []
plys = sorted(os.listdir(os.path.join(out, "mesh"))) if os.path.isdir(os.path.join(out, "mesh")) else []
check(len(frames) == n and len(plys) == n, "one picture and one PLY per frame (%d, %d, %d frames)"
      % (len(frames), len(plys), n))

last = os.path.join(out, "bubble", "bubble_0_%d.vtp" % (n - 1))
if check(os.path.isfile(last), "the last frame's surface %s" % os.path.basename(last)):
    r = vtkXMLPolyDataReader()
    r.SetFileName(last)
    r.Update()
    poly = r.GetOutput()
    ids = poly.GetCellData().GetArray("BubbleId")
    check(ids is not None and len(set(vtk_to_numpy(ids).tolist())) == 12,
          "the last frame holds 12 bubbles by BubbleId")
    xyz = vtk_to_numpy(poly.GetPoints().GetData())
    rho = np.hypot(xyz[:, 0] - AXIS[0], xyz[:, 1] - AXIS[1])
    check(rho.min() >= HOLE_RADIUS - 2.0,
          "the hole stays open: no film comes nearer the ring's axis than %.1f (nearest %.2f)"
          % (HOLE_RADIUS - 2.0, rho.min()))

if len(frames) == n and n > 1:
    first = saturated(read_png(os.path.join(out, "frames", frames[0])))
    end = read_png(os.path.join(out, "frames", frames[-1]))
    colours = {tuple((c // 32).tolist()) for c in end[saturated(end)]}
    check(saturated(end).sum() > first.sum() and len(colours) >= 6,
          "the bubbles grow (%d to %d coloured pixels) in several colours (%d hues)"
          % (first.sum(), saturated(end).sum(), len(colours)))

rc, text, _ = demo_run.run_demo(["--3d", "--foam", "0"], os.path.join(WORK, "bad"), CWD)
check(rc == 2 and "at least 1" in text, "--3d --foam 0: exit status 2 (got %d) and a message with 'at least 1'" % rc)
rc, text, _ = demo_run.run_demo(["--3d", TORUS, "--text", "Hi"], os.path.join(WORK, "bad"), CWD)
check(rc == 2 and "extra argument" in text,
      "--3d TARGET --text Hi: exit status 2 (got %d) and a message with 'extra argument'" % rc)


def counters(word):
    """The counters of `word` as Text Target draws it at the 3D demo's size
    (Depth 0): background pixels not connected to the image's border."""
    import paraview.simple as simple
    import bubbleflow_pipeline as bf
    bf.load_plugin()
    t = simple.TextTarget(Text=word, FontSize=bf.TEXT_3D["FontSize"], Padding=bf.TEXT_3D["Padding"])
    t.UpdatePipeline()
    img = bf.fetch(t)
    nx, ny, _ = img.GetDimensions()
    inside = vtk_to_numpy(img.GetPointData().GetArray("TargetMask")).reshape(ny, nx) > 0
    outside = np.zeros_like(inside)
    stack = [(j, i) for j in range(ny) for i in (0, nx - 1)] + [(j, i) for i in range(nx) for j in (0, ny - 1)]
    while stack:
        j, i = stack.pop()
        if 0 <= j < ny and 0 <= i < nx and not inside[j, i] and not outside[j, i]:
            outside[j, i] = True
            stack += [(j + 1, i), (j - 1, i), (j, i + 1), (j, i - 1)]
    return ~inside & ~outside


out = os.path.join(WORK, "text")
rc, text, seconds = demo_run.run_demo(["--3d", "--text", "BOB"], out, CWD)
check(rc == 0, "--3d --text BOB: exit status 0 (got %d) in %.0f s" % (rc, seconds))
m = {}
if os.path.isfile(os.path.join(out, "metrics.json")):
    with open(os.path.join(out, "metrics.json")) as f:
        m = json.load(f)
check(m.get("mode") == "3d-text" and m.get("target") == "BOB" and m.get("bubble_count") == 15,
      "metrics: mode 3d-text, the word BOB, 15 bubbles (%s, %s, %s)"
      % (m.get("mode"), m.get("target"), m.get("bubble_count")))
check(m.get("iou", 0) >= 0.95 and m.get("hausdorff_vox", 1e9) <= 2.0 and m.get("all_goals_met") is True
      and max(m.get("track", {}).get("volume_error", [1])) <= 1e-9,
      "the bubbles take the 3D word: IoU %.4f, Hausdorff %.2f voxels, volumes within 1e-9 in every frame"
      % (m.get("iou", float("nan")), m.get("hausdorff_vox", float("nan"))))
n = m.get("frames", 0)
last = os.path.join(out, "bubble", "bubble_0_%d.vtp" % (n - 1))
if check(os.path.isfile(last), "the 3D word's last frame %s" % os.path.basename(last)):
    holes = counters("BOB")
    # a pixel's margin: the counters' edge pixels may hold the films that bound them
    core = holes.copy()
    for dj, di in ((1, 0), (-1, 0), (0, 1), (0, -1)):
        core &= np.roll(holes, (dj, di), axis=(0, 1))
    r = vtkXMLPolyDataReader()
    r.SetFileName(last)
    r.Update()
    xyz = vtk_to_numpy(r.GetOutput().GetPoints().GetData())
    i = np.clip(np.rint(xyz[:, 0]).astype(int), 0, holes.shape[1] - 1)
    j = np.clip(np.rint(xyz[:, 1]).astype(int), 0, holes.shape[0] - 1)
    check(holes.sum() > 500 and not core[j, i].any(),
          "the five counters stay open: no vertex inside a counter (%d counter pixels, %d vertices in "
          "them)" % (holes.sum(), int(core[j, i].sum())))

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all 3D foam demo checks passed")
