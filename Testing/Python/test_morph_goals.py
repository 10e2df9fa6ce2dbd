"""pvpython: a morph through three shipped targets meets the single-target
goals at the end of every keyframe's hold, with Hold and with Linear (issue
10, part 3).

The pipeline is the demo's (`./scripts/demo --morph`, built by
bubbleflow_pipeline.build_morph_pipeline): a NAME.png.series file lists each
target at the start and at the end of its hold (hold 40, blend 10 time units:
times 0, 40, 50, 90, 100, 140), Target Image Reader reads it, Image To Driver
Field -> Bubble Flow with TargetInterpolation Hold or Linear, the seed placed
on the first target. Two sequences: square -> circle -> star (corners, a
round shape, thin tips; every change both grows and shrinks the shape
somewhere) and the issue's circle -> star -> heart (the star's tips stick out
of the heart: the curve pinches them off). At the end of each hold, Bubble
Shape Metrics against a reader of that keyframe's own file:

- IoU >= 0.97 and Hausdorff <= 3 px (the goals), area error <= 0.1 %;
- the same bubble does not meet the goals against the next keyframe (the
  targets differ enough for the metric to tell them apart);
- in the middle of a blend, Hold still shows the previous keyframe (goals met
  against it) while Linear is between the two (goals met against neither).
"""
import os
import shutil
import sys
import time

import bubbleflow_pipeline as bf
from paraview import simple

failures = []


def check(cond, what):
    print(("ok:   " if cond else "FAIL: ") + what)
    if not cond:
        failures.append(what)
    return cond


SEQUENCES = (("square", "circle", "star"), ("circle", "star", "heart"))
TARGETS = os.path.join(bf.ROOT, "Data", "Targets")
GOAL_IOU = bf.KEYFRAME_GOALS["iou"]
GOAL_HD = bf.KEYFRAME_GOALS["hausdorff_px"]
check(GOAL_IOU == 0.97 and GOAL_HD == 3.0, "the keyframe goals are IoU >= 0.97, Hausdorff <= 3 px")

tmp = os.path.join(os.environ.get("BUBBLEFLOW_TEST_TEMP_DIR", "/tmp"), "morph_goals")
shutil.rmtree(tmp, ignore_errors=True)
os.makedirs(tmp)
bf.load_plugin()


def judge(p, kf, t):
    return bf.keyframe_result(bf.metrics_against(p.flow, kf["target"], t))


start = time.time()
for SEQUENCE, mode in [(q, m) for q in SEQUENCES for m in ("Hold", "Linear")]:
    IMAGES = [os.path.join(TARGETS, n + ".png") for n in SEQUENCE]
    series = os.path.join(tmp, "morph_%s_%s.png.series" % ("_".join(SEQUENCE), mode.lower()))
    print("--- %s, %s" % (" -> ".join(SEQUENCE), mode))
    p = bf.build_morph_pipeline(IMAGES, series, interpolation=mode)
    check(p.flow.TargetInterpolation == mode, "%s: Bubble Flow's TargetInterpolation is %s" % (mode, mode))
    p.reader.UpdatePipelineInformation()
    series_times = list(p.reader.TimestepValues)
    check(series_times == [0.0, 40.0, 50.0, 90.0, 100.0, 140.0],
          "%s: the .series gives the reader times 0, 40, 50, 90, 100, 140, got %s" % (mode, series_times))
    times = p.times
    check(abs(times[-1] - 140.0) < 1e-9 and len(times) == 141,
          "%s: the flow's frames cover the morph (t = 0 .. 140, 141 frames), got %d to %g"
          % (mode, len(times), times[-1]))
    check([kf["end"] for kf in p.keyframes] == [40.0, 90.0, 140.0],
          "%s: the holds end at 40, 90, 140" % mode)

    kfs = p.keyframes
    for k, kf in enumerate(kfs):
        name = SEQUENCE[k]
        t = kf["end"]
        r = judge(p, kf, t)
        print("%s: keyframe %d (%s) at t = %g: IoU %.4f, Hausdorff %.2f px, area error %.1e"
              % (mode, k, name, t, r["iou"], r["hausdorff_px"], r["area_error"]))
        check(r["iou"] >= GOAL_IOU, "%s: %s at the end of its hold: IoU %.4f >= %.2f"
              % (mode, name, r["iou"], GOAL_IOU))
        check(r["hausdorff_px"] <= GOAL_HD, "%s: %s at the end of its hold: Hausdorff %.2f <= %g px"
              % (mode, name, r["hausdorff_px"], GOAL_HD))
        check(r["area_error"] <= 1e-3, "%s: %s at the end of its hold: area error %.1e <= 0.1 %%"
              % (mode, name, r["area_error"]))
        check(r["met"], "%s: keyframe_result says the goals are met for %s" % (mode, name))
        if k + 1 == len(kfs):
            continue
        nxt = kfs[k + 1]
        other = judge(p, nxt, t)
        check(not other["met"] and other["iou"] < GOAL_IOU,
              "%s: at t = %g the bubble is %s, not %s (IoU with %s %.4f < %.2f)"
              % (mode, t, name, SEQUENCE[k + 1], SEQUENCE[k + 1], other["iou"], GOAL_IOU))
        mid = 0.5 * (kf["end"] + nxt["start"])
        before, after = judge(p, kf, mid), judge(p, nxt, mid)
        print("%s: mid-blend t = %g: IoU %.4f with %s, %.4f with %s"
              % (mode, mid, before["iou"], name, after["iou"], SEQUENCE[k + 1]))
        if mode == "Hold":
            check(before["met"], "Hold: at t = %g (between the holds) the bubble still holds %s "
                  "(IoU %.4f)" % (mid, name, before["iou"]))
        else:
            check(not before["met"] and not after["met"],
                  "Linear: at t = %g the bubble is between %s and %s (IoU %.4f and %.4f, goals "
                  "met with neither)" % (mid, name, SEQUENCE[k + 1], before["iou"], after["iou"]))
    for proxy in [p.flow, p.seed, p.field, p.reader, p.extra["display"]] + [kf["target"] for kf in kfs]:
        simple.Delete(proxy)
print("%d morphs in %.1f s" % (2 * len(SEQUENCES), time.time() - start))

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all morph goal checks passed")
