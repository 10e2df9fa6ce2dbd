"""@file demo3d_motion.py
@brief ./scripts/demo --3d --motion [TARGET.vti]: a 3D bubble following a
target volume moved by Target Motion (issue 20 section 4).

The chain a GUI user builds (Data/Examples/bubbleflow_motion3d.py): the
volume -> Target Motion (x, y, z KeyframeOffsets, KeyframeAngles about
RotationAxis, Linear) -> Image To Driver Field -> Bubble Flow, with Bubble
Seed On Target (Dimension 3) on the still volume's field. The bubble takes
the still volume over MOTION_3D's capture phase, then follows it while it
translates and turns; a second Target Motion with the same keyframes is the
moving mask the bubble is judged against, at each keyframe (GOALS_3D) and
at every frame after the capture (IoU, centroid lag in voxels). Writes the
outputs of --3d (bubble.pvd + bubble/*.vtp, field.vti, frames/, final.png,
bubble.avi, mesh/bubble_NNNN.ply, final.gltf, metrics.json with mode
"3d-motion", keyframes, tracking, track), the bubble drawn and exported as
the soap film of --3d (demo3d.soap_film).
"""
import math
import os
import time

import bubbleflow_pipeline as bf
import demo
import demo3d
import film_export

from paraview import simple

# The path: still until CAPTURE (the seed grows into the target), then
# 1 voxel per time unit along x while turning 0.02 rad (1.146 degrees) per
# time unit about (1, 1, 1) through the volume centroid for 8 time units,
# held 6 time units more. Linear: the speed is constant on the leg.
# Cxx.MovingTarget3D measured IoU 0.97-0.98 at this speed on a jack with
# arms 12 voxels wide; the default jack's arms are 16.
MOTION_3D = {
    "capture": 30.0,
    "duration": 8.0,
    "rest": 6.0,
    "speed": (1.0, 0.0, 0.0),
    "rate_rad": 0.02,
    "axis": (1.0, 1.0, 1.0),
}
# The centroid of the bubble against that of the moving mask, in voxels.
CENTROID_LAG_VOX_MAX = 1.0


def motion_track(m=MOTION_3D):
    """Target Motion's keyframe properties of the path."""
    t0, d = m["capture"], m["duration"]
    end = t0 + d
    offsets = [0.0, 0.0, 0.0] + [s * d for s in m["speed"]] * 2
    angle = math.degrees(m["rate_rad"] * d)
    return {"KeyframeTimes": [t0, end, end + m["rest"]], "KeyframeOffsets": offsets,
            "KeyframeAngles": [0.0, angle, angle], "RotationAxis": list(m["axis"]),
            "Interpolation": "Linear"}


def build(path, preset="default", m=MOTION_3D):
    """(Pipeline with reader = the moving mask, track): volume -> Target
    Motion -> Image To Driver Field -> Bubble Flow, the seed on the still
    volume's field."""
    bf.load_plugin()
    track = motion_track(m)
    still = bf.target_volume(path)
    motion = simple.TargetMotion(Input=still, **track)
    cfg = bf.PRESETS[preset]
    field = simple.ImageToDriverField(Input=motion)
    field.MaskArray = ["POINTS", "TargetMask"]
    still_field = simple.ImageToDriverField(Input=still)
    still_field.MaskArray = ["POINTS", "TargetMask"]
    for f in (field, still_field):
        for k, v in cfg["field"].items():
            setattr(f, k, v)
    seed = simple.BubbleSeedOnTarget(Input=still_field, Dimension=3)
    flow = simple.BubbleFlow(Input=seed, DriverField=field)
    for k, v in cfg["flow"].items():
        setattr(flow, k, v)
    end = track["KeyframeTimes"][-1]
    flow.NumberOfFrames = int(math.ceil(end / bf.frame_interval(flow) - 1e-9))
    flow.UpdatePipelineInformation()
    mask = simple.TargetMotion(Input=still, **track)
    p = bf.Pipeline(mask, field, seed, flow)
    p.still = still
    p.still_field = still_field
    return p, track


def mask_centroid(mask, t):
    """The moving mask's voxel centroid at time t (world units)."""
    from vtkmodules.util import numpy_support as ns
    img = bf.fetch(mask, t)
    nx, ny, nz = img.GetDimensions()
    m = ns.vtk_to_numpy(img.GetPointData().GetArray("TargetMask")).reshape(nz, ny, nx) > 0.5
    k, j, i = m.nonzero()
    o, s = img.GetOrigin(), img.GetSpacing()
    return (o[0] + s[0] * i.mean(), o[1] + s[1] * j.mean(), o[2] + s[2] * k.mean())


def run(args):
    """--3d --motion [TARGET.vti]."""
    problem = bf.check_target_3d(args.target)
    if problem:
        return demo3d.fail(problem)
    if os.path.splitext(args.target)[1].lower() not in bf.VOLUME_EXTENSIONS:
        return demo3d.fail("--3d --motion moves a target volume (.vti with TargetMask), got '%s': "
                           "voxelise a mesh with Surface To Target Volume and save it as .vti first"
                           % args.target)
    start = time.time()
    p, track = build(args.target, args.preset)
    problem = demo3d.check_inputs(args, bf.Pipeline(p.still, p.still_field, p.seed, p.flow))
    if problem:
        return demo3d.fail(problem)
    out = demo.prepare_out(os.path.abspath(args.out))
    times = p.times
    voxel, dims, target_volume = demo3d.field_geometry(p.still_field)
    capture = track["KeyframeTimes"][0]
    bf.log("3D target %s (%d x %d x %d voxels) moving from t = %g to %g (%g voxel/time along %s, "
           "%g rad/time about %s), %d frames"
           % (os.path.basename(args.target), dims[0], dims[1], dims[2], capture, track["KeyframeTimes"][1],
              math.hypot(*MOTION_3D["speed"]), MOTION_3D["speed"], MOTION_3D["rate_rad"], MOTION_3D["axis"],
              len(times)))
    simple.SaveData(os.path.join(out, "field.vti"), proxy=p.still_field, **bf.XML_WRITE_OPTIONS)

    demo3d.soap_film(p, target_volume)
    view = demo3d.make_view_3d(p, [args.size, args.size], target_volume, 0, 0.9)
    probe = simple.BubbleShapeMetrics(Input=p.flow, Target=p.reader)
    keyframe_at = {}
    for k, kt in enumerate(track["KeyframeTimes"]):
        keyframe_at.setdefault(bf.frame_time_at_or_before(times, kt), []).append((k, kt))
    tr = {"time": [], "iou": [], "hausdorff_vox": [], "centroid_lag_vox": [], "volume_error": [],
          "vertices": []}
    keyframes, pvd, centroids, liquid, last = [], [], [], [], None
    every = max(1, len(times) // 10)
    for k, t in enumerate(times):
        view.ViewTime = t
        p.flow.UpdatePipeline(t)
        simple.SaveScreenshot(os.path.join(out, "frames", "frame_%04d.png" % k), view,
                              ImageResolution=[args.size, args.size])
        poly = bf.fetch(p.flow, t)
        n, volume, tvol, centroid = demo3d.surface_state(poly)
        if n == 0:
            return demo3d.fail("the simulation stopped at t = %g (see the error above)" % t)
        demo3d.write_surface(poly, out, k, t, pvd)
        os.makedirs(os.path.join(out, "mesh"), exist_ok=True)
        film_export.write_ply(poly, os.path.join(out, "mesh", "bubble_%04d.ply" % k))
        last = poly
        liquid.append(demo3d.film_value(poly, "LiquidVolume"))
        row = demo.metrics_row(probe, t)
        c = mask_centroid(p.reader, t)
        lag = math.sqrt(sum((centroid[i] - c[i]) ** 2 for i in range(3))) / voxel
        tr["time"].append(t)
        tr["iou"].append(row.get("IoU"))
        tr["hausdorff_vox"].append(row.get("HausdorffDistance"))
        tr["centroid_lag_vox"].append(lag)
        tr["volume_error"].append(abs(volume - tvol) / abs(tvol))
        tr["vertices"].append(n)
        centroids.append(centroid)
        for index, kt in keyframe_at.get(t, []):
            # The volume goal on the solver's volume against its target (the
            # still volume: a rigid motion keeps it); the table's VolumeError
            # compares with the moved mask's voxel count, which a turn
            # resamples (kept as mask_volume_difference).
            mask_diff = row.get("VolumeError", float("nan"))
            row["VolumeError"] = tr["volume_error"][-1]
            r, met = demo3d.shape_result(row)
            r.update({"index": index, "keyframe_time": kt, "time": t, "centroid_lag_vox": lag,
                      "mask_volume_difference": mask_diff,
                      "offset": track["KeyframeOffsets"][3 * index:3 * index + 3],
                      "angle_deg": track["KeyframeAngles"][index], "goals_met": met,
                      "met": all(met.values())})
            keyframes.append(r)
            bf.log("keyframe %d at t = %g (offset %s, angle %.2f deg): IoU %.4f, Hausdorff %.2f vox, "
                   "centroid lag %.3f vox: %s" % (index, t, r["offset"], r["angle_deg"], r["iou"],
                                                  r["hausdorff_vox"], lag, demo.goal_words(r)))
        if k % every == 0 or k == len(times) - 1:
            bf.log("frame %d/%d  t = %.2f  IoU %.4f  lag %.3f vox  %d vertices  %.1f s"
                   % (k, len(times) - 1, t, tr["iou"][-1], lag, n, time.time() - start))
    simple.Delete(probe)
    demo3d.write_pvd(os.path.join(out, "bubble.pvd"), pvd)
    film_export.write_gltf(last, os.path.join(out, "final.gltf"))
    movie = demo3d.write_outputs(view, out, args.size, len(times))
    film = last.GetPointData().GetArray("FilmThickness")
    film_range = film.GetRange() if film is not None else (float("nan"), float("nan"))

    after = [i for i, t in enumerate(times) if t >= capture - 1e-9]
    worst = min(after, key=lambda i: tr["iou"][i])
    worst_lag = max(after, key=lambda i: tr["centroid_lag_vox"][i])
    tracking = {
        "from_time": capture, "to_time": times[-1],
        "min_iou": tr["iou"][worst], "min_iou_time": times[worst],
        "max_hausdorff_vox": max(tr["hausdorff_vox"][i] for i in after),
        "max_centroid_lag_vox": tr["centroid_lag_vox"][worst_lag],
        "max_centroid_lag_time": times[worst_lag],
        "max_volume_error": max(tr["volume_error"]),
        "goals": {"iou_min": demo3d.GOALS_3D["iou"], "hausdorff_vox_max": demo3d.GOALS_3D["hausdorff_vox"],
                  "centroid_lag_vox_max": CENTROID_LAG_VOX_MAX},
    }
    tracking["goals_met"] = {
        "iou": bool(tracking["min_iou"] >= demo3d.GOALS_3D["iou"]),
        "hausdorff_vox": bool(tracking["max_hausdorff_vox"] <= demo3d.GOALS_3D["hausdorff_vox"]),
        "centroid_lag_vox": bool(tracking["max_centroid_lag_vox"] <= CENTROID_LAG_VOX_MAX)}
    tracking["met"] = all(tracking["goals_met"].values())
    final = keyframes[-1]
    metrics = {
        "mode": "3d-motion",
        "target": os.path.abspath(args.target),
        "preset": args.preset,
        "voxels": list(dims),
        "voxel_size": voxel,
        "target_volume": target_volume,
        "motion": {"speed_vox_per_time": math.sqrt(sum(s * s for s in MOTION_3D["speed"])),
                   "direction": list(MOTION_3D["speed"]), "rate_rad_per_time": MOTION_3D["rate_rad"],
                   "axis": list(MOTION_3D["axis"])},
        "capture_time": capture,
        "track_keyframes": track,
        "frames": len(times),
        "simulated_time": times[-1],
        "vertices": tr["vertices"][-1],
        "goals": {"iou_min": demo3d.GOALS_3D["iou"], "hausdorff_vox_max": demo3d.GOALS_3D["hausdorff_vox"],
                  "volume_error_max": demo3d.GOALS_3D["volume_error"]},
        "keyframes": keyframes,
        "tracking": tracking,
        "track": tr,
        "all_goals_met": all(kf["met"] for kf in keyframes) and tracking["met"],
        "iou": final["iou"], "hausdorff_vox": final["hausdorff_vox"],
        "mean_distance_vox": final["mean_distance_vox"], "volume_error": final["volume_error"],
        "jitter_vox_per_time": bf.jitter(centroids, times) / voxel,
        "film": {"initial_thickness_nm": p.flow.InitialThickness, "diffusion": p.flow.FilmDiffusion,
                 "thickness_nm_min": film_range[0], "thickness_nm_max": film_range[1],
                 "liquid_relative_change_max": max(abs(v / liquid[0] - 1.0) for v in liquid)
                 if liquid and liquid[0] else None},
        "exports": {"ply_frames": len(times), "gltf": "final.gltf"},
        "wall_time_s": time.time() - start,
        "animation": movie,
    }
    bf.write_json(os.path.join(out, "metrics.json"), metrics)
    bf.log("done in %.1f s: %d of %d keyframes meet the goals; tracking after t = %g: min IoU %.4f, "
           "max Hausdorff %.2f vox, max centroid lag %.3f vox, volume error <= %.1e -> %s"
           % (metrics["wall_time_s"], sum(kf["met"] for kf in keyframes), len(keyframes), capture,
              tracking["min_iou"], tracking["max_hausdorff_vox"], tracking["max_centroid_lag_vox"],
              tracking["max_volume_error"], out))
    return 0
