"""README's 2D foam pictures (scripts/gallery.py writes them; a module of its
own so gallery.py stays focused):

  word.png         the word WORD2D drawn by Text Target with its counters open
                   (FillHoles off), taken by a foam: one bubble per letter
                   without holes, three around each counter (the pipeline of
                   ./scripts/demo --text, bubbleflow_pipeline.build_text_pipeline,
                   each letter shrunk about its own centroid); the seed beside
                   the foam at the last frame, labelled with t, the bubbles,
                   the union's IoU and the worst counter's covered fraction.
                   The union's IoU (>= 0.97) and every counter open
                   (text_foam.HOLE_COVER_MAX) are checked before it is written.
  foam_motion.png  a foam of FOAM_MOTION_BUBBLES bubbles (Foam Seed On Target,
                   SeedScale 0.9) on the star moved by Target Motion with the
                   keyframes of motion.png (gallery.MOTION_KEYFRAMES), as
                   ./scripts/demo --foam N --motion: MOTION_FRAMES frames over
                   the move, the gray target the moving mask, each labelled
                   with t and the union's IoU with the moving mask (>= 0.97
                   checked at every frame).
"""
import os
import time

import bubbleflow_pipeline as bf
import demo
import text_foam

from paraview import simple

WORD2D = "BOB"
WORD2D_CELL = 400
FOAM_MOTION_BUBBLES = 6
GOAL_IOU = 0.97


def _bubble_count(poly):
    ids = poly.GetCellData().GetArray("BubbleId")
    if ids is None:
        return 0
    return len({int(ids.GetValue(k)) for k in range(ids.GetNumberOfTuples())})


def make_word2d(g, out, tmp):
    """word.png (g: the gallery module, for its layout and helpers)."""
    start = time.time()
    p = bf.build_text_pipeline(WORD2D)
    p.flow.UpdatePipelineInformation()
    times = list(p.flow.TimestepValues)
    if not times:
        raise RuntimeError("Bubble Flow has no frames for the word %s (see the error above)" % WORD2D)
    first = bf.fetch(p.flow, times[0])
    bubbles = _bubble_count(first)
    if bubbles == 0:
        raise RuntimeError("Foam Seed made no foam for the word %s (see the error above)" % WORD2D)
    view = demo.make_view(p, [WORD2D_CELL, WORD2D_CELL], bubbles=bubbles)
    glyphs = bf.fetch(p.reader)
    cells, labels = [], []
    for j, t in enumerate((times[0], times[-1])):
        loops = bf.loops_of(bf.fetch(p.flow, t))
        if not loops:
            raise RuntimeError("the word's flow stopped before t = %g" % t)
        iou = g.metric_at(p.flow, p.field, t)
        cover = max([h["covered_fraction"] for h in text_foam.hole_cover(glyphs, loops)] or [0.0])
        cells.append(g.shoot(view, t, os.path.join(tmp, "word_%02d.png" % j), WORD2D_CELL))
        labels.append("t = %g  IoU %.3f, counters %.0f %% covered" % (t, iou, 100.0 * cover))
        bf.log("word: t = %g  IoU %.4f, worst counter covered %.2f %%" % (t, iou, 100.0 * cover))
    if not iou >= GOAL_IOU or cover > text_foam.HOLE_COVER_MAX:
        raise RuntimeError("the word %s was not taken with its counters open (IoU %.3f, a counter "
                           "%.1f %% covered at t = %g)" % (WORD2D, iou, 100.0 * cover, times[-1]))
    dest = os.path.join(out, "word.png")
    title = "the word %s, counters open: %d bubbles, three around each counter" % (WORD2D, bubbles)
    w, h = g.compose(cells, labels, WORD2D_CELL, title, dest, len(cells))
    simple.Delete(view)
    for proxy in (p.flow, p.seed, p.foam_seed, p.field, p.reader):
        simple.Delete(proxy)
    bf.log("word: pair (%.1f s)" % (time.time() - start))
    return dest, "%d x %d, %d frames" % (w, h, len(cells))


def make_foam_motion(g, out, tmp):
    """foam_motion.png: Target Image Reader -> Target Motion -> Image To
    Driver Field -> Foam Seed On Target -> Bubble Flow (Bubbles)."""
    start = time.time()
    reader = simple.TargetImageReader(FileName=g.MOTION_TARGET)
    motion = simple.TargetMotion(Input=reader, **g.MOTION_KEYFRAMES)
    field = simple.ImageToDriverField(Input=motion)
    seed = simple.FoamSeedOnTarget(Input=field, NumberOfBubbles=FOAM_MOTION_BUBBLES,
                                   SeedScale=bf.FOAM_SEED_SCALE)
    flow = simple.BubbleFlow(Input=seed, DriverField=field, NumberOfFrames=g.MOTION_FLOW_FRAMES)
    flow.OutputMode = "Bubbles"
    flow.UpdatePipelineInformation()
    times = list(flow.TimestepValues)
    keys = g.MOTION_KEYFRAMES["KeyframeTimes"]
    if not times or times[-1] < keys[-1]:
        raise RuntimeError("the moving foam's flow does not cover the motion (frames up to %s)"
                           % (times[-1] if times else "none"))
    moving = simple.TargetMotion(Input=reader, **g.MOTION_KEYFRAMES)  # the moving mask (see make_motion)
    t0, t1 = keys[1], keys[-1]
    picks = [t0 + (t1 - t0) * i / float(g.MOTION_FRAMES - 1) for i in range(g.MOTION_FRAMES)]
    picks = [min(times, key=lambda x: abs(x - t)) for t in picks]
    view = demo.make_view(bf.Pipeline(motion, None, None, flow), [g.STRIP_CELL, g.STRIP_CELL],
                          bubbles=FOAM_MOTION_BUBBLES)
    g.zoom(view, g.STRIP_ZOOM)
    cells, labels, worst = [], [], 1.0
    for k, t in enumerate(picks):
        if _bubble_count(bf.fetch(flow, t)) != FOAM_MOTION_BUBBLES:
            raise RuntimeError("the moving foam's simulation stopped before t = %g" % t)
        cells.append(g.shoot(view, t, os.path.join(tmp, "foam_motion_%02d.png" % k), g.STRIP_CELL))
        iou = g.metric_at(flow, moving, t)
        worst = min(worst, iou)
        labels.append("t = %g   IoU %.3f" % (t, iou))
        bf.log("foam motion: t = %g  union IoU with the moving star %.4f" % (t, iou))
    if not worst >= GOAL_IOU:
        raise RuntimeError("the moving foam lost the star (union IoU %.3f)" % worst)
    dest = os.path.join(out, "foam_motion.png")
    w, h = g.compose(cells, labels, g.STRIP_CELL, "a foam of %d bubbles on the moving star "
                     "(t = %g ... %g): contact and walls kept" % (FOAM_MOTION_BUBBLES, t0, t1),
                     dest, len(cells))
    simple.Delete(view)
    for proxy in (flow, seed, field, moving, motion, reader):
        simple.Delete(proxy)
    bf.log("foam motion: strip (%.1f s)" % (time.time() - start))
    return dest, "%d x %d, %d frames" % (w, h, len(cells))
