"""A 3D bubble following a moving target volume, as docs/moving-targets.md
tells a user to run it, from a working directory of its own with the user's
environment (demo_run.py):

    <source>/scripts/demo --3d --motion --out DIR     (Data/Targets3D/jack.vti)

then looks at what the user gets: the --3d outputs (bubble.pvd and one .vtp
per frame, field.vti, a picture per frame, final.png, bubble.avi,
final.gltf, one PLY per frame), the soap film (its liquid kept, 10 nm to
3 um thick), metrics.json's verdict (mode 3d-motion,
three keyframes each with IoU >= 0.95, Hausdorff <= 2 voxels and volume
error <= 1e-3 against the moving mask; through the motion from the capture
on, IoU >= 0.95 every frame and the centroid within 1 voxel of the moving
mask's; the bubble's volume within 1e-9 of its target every frame: issue
20's goals), the bubble itself (the last frame's surface read back: its
centroid moved the target's 8 voxels along x from the capture, within half
a voxel), the pictures (the last frame differs from the capture's), and the
argument errors of --3d --motion with --foam and on a mesh.
"""
import json
import math
import os
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

import demo_run

WORK = os.path.join(os.environ.get("BUBBLEFLOW_TEST_TEMP_DIR", "/tmp"), "demo_motion3d")
CWD = os.path.join(WORK, "cwd")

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


def surface_centroid(path):
    """The volume centroid of a closed triangle surface (.vtp)."""
    r = vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    poly = r.GetOutput()
    x = vtk_to_numpy(poly.GetPoints().GetData()).astype(float)
    tri = vtk_to_numpy(poly.GetPolys().GetConnectivityArray()).reshape(-1, 3)
    a, b, c = x[tri[:, 0]], x[tri[:, 1]], x[tri[:, 2]]
    v = np.einsum("ij,ij->i", a, np.cross(b, c)) / 6.0
    return (v[:, None] * (a + b + c) / 4.0).sum(axis=0) / v.sum()


out = os.path.join(WORK, "out")
rc, text, seconds = demo_run.run_demo(["--3d", "--motion"], out, CWD)
check(rc == 0, "--3d --motion: exit status 0 (got %d) in %.0f s" % (rc, seconds))
m = {}
path = os.path.join(out, "metrics.json")
if check(os.path.isfile(path), "metrics.json written"):
    with open(path) as f:
        m = json.load(f)
n = m.get("frames", 0)
check(m.get("mode") == "3d-motion" and m.get("target", "").endswith("jack.vti"),
      "metrics: mode 3d-motion on jack.vti (%s, %s)" % (m.get("mode"), m.get("target")))
kfs = m.get("keyframes", [])
check(len(kfs) == 3, "three keyframes judged (%d)" % len(kfs))
for kf in kfs:
    check(kf.get("iou", 0) >= 0.95 and kf.get("hausdorff_vox", 1e9) <= 2.0 and kf.get("volume_error", 1) <= 1e-3
          and kf.get("met") is True,
          "keyframe %s at t = %s (offset %s, %.2f deg): IoU %.4f >= 0.95, Hausdorff %.2f <= 2 voxels, "
          "volume error %.1e <= 1e-3" % (kf.get("index"), kf.get("time"), kf.get("offset"), kf.get("angle_deg", 0),
                                         kf.get("iou", float("nan")), kf.get("hausdorff_vox", float("nan")),
                                         kf.get("volume_error", float("nan"))))
tr = m.get("tracking", {})
check(tr.get("min_iou", 0) >= 0.95 and tr.get("max_hausdorff_vox", 1e9) <= 2.0,
      "through the motion (t >= %s): IoU >= 0.95 every frame (min %.4f at t = %s), Hausdorff <= 2 (max %.2f)"
      % (tr.get("from_time"), tr.get("min_iou", float("nan")), tr.get("min_iou_time"),
         tr.get("max_hausdorff_vox", float("nan"))))
check(tr.get("max_centroid_lag_vox", 1e9) <= 1.0,
      "the bubble's centroid within 1 voxel of the moving mask's (max %.3f at t = %s)"
      % (tr.get("max_centroid_lag_vox", float("nan")), tr.get("max_centroid_lag_time")))
vol = m.get("track", {}).get("volume_error", [])
check(len(vol) == n and n > 1 and max(vol) <= 1e-9,
      "the bubble's volume within 1e-9 of its target every frame (%d frames, worst %s)"
      % (len(vol), max(vol) if vol else None))
film = m.get("film", {})
check(film.get("liquid_relative_change_max", 1) <= 1e-9,
      "the soap film's liquid is kept to 1e-9 over the run (%s)" % film.get("liquid_relative_change_max"))
check(10.0 <= film.get("thickness_nm_min", 0) < film.get("thickness_nm_max", 0) <= 3000.0,
      "the last film is between 10 nm and 3 um and not uniform (%s to %s nm)"
      % (film.get("thickness_nm_min"), film.get("thickness_nm_max")))
check(m.get("all_goals_met") is True, "all goals met (%s)" % m.get("all_goals_met"))

for name in ("bubble.pvd", "field.vti", "final.png", "bubble.avi", "final.gltf"):
    check(os.path.isfile(os.path.join(out, name)) and os.path.getsize(os.path.join(out, name)) > 0,
          "%s written" % name)
frames = sorted(os.listdir(os.path.join(out, "frames"))) if os.path.isdir(os.path.join(out, "frames")) else []
plys = sorted(os.listdir(os.path.join(out, "mesh"))) if os.path.isdir(os.path.join(out, "mesh")) else []
check(len(frames) == n and len(plys) == n, "one picture and one PLY per frame (%d, %d, %d frames)"
      % (len(frames), len(plys), n))

# The bubble moved with the target: 8 voxels along x from the capture.
times = m.get("track", {}).get("time", [])
capture = m.get("capture_time", 30.0)
k0 = max([i for i, t in enumerate(times) if t <= capture + 1e-9] or [0])
first, last = (os.path.join(out, "bubble", "bubble_0_%d.vtp" % k) for k in (k0, n - 1))
if check(os.path.isfile(first) and os.path.isfile(last), "the surfaces at the capture and the end"):
    shift = surface_centroid(last) - surface_centroid(first)
    check(abs(shift[0] - 8.0) <= 0.5 and math.hypot(shift[1], shift[2]) <= 0.5,
          "the bubble moved with the jack: centroid shift (%.2f, %.2f, %.2f), 8 voxels along x within 0.5"
          % tuple(shift))
if len(frames) == n and n > k0:
    a = read_png(os.path.join(out, "frames", frames[k0]))
    b = read_png(os.path.join(out, "frames", frames[-1]))
    changed = int((np.abs(a - b).max(axis=2) > 24).sum())
    check(changed > 2000, "the last picture shows the moved bubble (%d pixels changed from the capture's)" % changed)

rc, text, _ = demo_run.run_demo(["--3d", "--motion", "--foam", "3"], os.path.join(WORK, "bad"), CWD)
check(rc == 2 and "not followed yet" in text,
      "--3d --motion --foam 3: exit status 2 (got %d) and a message with 'not followed yet'" % rc)
os.makedirs(CWD, exist_ok=True)
with open(os.path.join(CWD, "shape.stl"), "w") as f:
    f.write("solid shape\nendsolid shape\n")
rc, text, _ = demo_run.run_demo(["--3d", "--motion", "shape.stl"], os.path.join(WORK, "bad"), CWD)
check(rc == 2 and "moves a target volume" in text and "Surface To Target Volume" in text,
      "--3d --motion shape.stl: exit status 2 (got %d) and a message naming a volume and Surface To "
      "Target Volume" % rc)

if failures:
    print("%d failure(s)" % len(failures))
    sys.exit(1)
print("all checks passed")
