"""The main job: a target image in, the bubble's animation out.

Run through ./scripts/demo (which installs, builds and starts this under
pvpython and Xvfb). Usage: demo.py [TARGET_IMAGE] [--out DIR] [--preset NAME]
"""
import argparse
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bubbleflow_pipeline as bf  # noqa: E402

from paraview import simple  # noqa: E402


def make_view(p, size):
    view = simple.CreateView("RenderView")
    view.ViewSize = size
    view.OrientationAxesVisibility = 0
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    view.Background = [1.0, 1.0, 1.0]
    view.InteractionMode = "2D"

    # The target in light gray on white, behind the bubble.
    target = simple.Show(p.reader, view)
    target.Representation = "Slice"
    simple.ColorBy(target, ("POINTS", "TargetMask"))
    lut = simple.GetColorTransferFunction("TargetMask")
    lut.RGBPoints = [0.0, 1.0, 1.0, 1.0, 1.0, 0.78, 0.78, 0.78]
    lut.AutomaticRescaleRangeMode = "Never"
    lut.RescaleTransferFunction(0.0, 1.0)
    target.SetScalarBarVisibility(view, False)
    target.Position = [0.0, 0.0, -1.0]

    # The bubble curve in blue.
    bubble = simple.Show(p.flow, view)
    simple.ColorBy(bubble, None)
    bubble.AmbientColor = [0.05, 0.25, 0.85]
    bubble.DiffuseColor = [0.05, 0.25, 0.85]
    bubble.LineWidth = 3.0
    bubble.RenderLinesAsTubes = 0

    simple.Render(view)
    view.ResetCamera(False)
    info = p.reader.GetDataInformation()
    b = info.GetBounds()
    cx, cy = 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3])
    view.CameraPosition = [cx, cy, 1000.0]
    view.CameraFocalPoint = [cx, cy, 0.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.CameraParallelProjection = 1
    view.CameraParallelScale = 0.5 * max(b[1] - b[0], b[3] - b[2]) * 1.02
    return view


def main(argv):
    ap = argparse.ArgumentParser(description="Run BubbleFlow on a target image.")
    ap.add_argument("target", nargs="?", default=bf.DEFAULT_TARGET,
                    help="target image (PNG, JPEG, BMP, TIFF, PGM, PBM); default %(default)s")
    ap.add_argument("--out", default=os.path.join(bf.ROOT, "out"), help="output folder (default out/)")
    ap.add_argument("--preset", default="default", choices=sorted(bf.PRESETS))
    ap.add_argument("--size", type=int, default=512, help="picture size in pixels")
    args = ap.parse_args(argv)

    problem = bf.check_image(args.target)
    if problem:
        sys.stderr.write("demo: %s\n" % problem)
        return 2
    out = os.path.abspath(args.out)
    os.makedirs(os.path.join(out, "frames"), exist_ok=True)
    start = time.time()

    p = bf.build_pipeline(args.target, preset=args.preset)
    p.reader.UpdatePipeline()
    if p.reader.GetDataInformation().GetNumberOfPoints() == 0:
        sys.stderr.write("demo: could not read '%s' as an image (see the error above)\n" % args.target)
        return 2
    p.field.UpdatePipeline()
    if p.field.GetDataInformation().GetNumberOfPoints() == 0:
        sys.stderr.write("demo: no driver field for '%s' (see the error above)\n" % args.target)
        return 2
    times = p.times
    bf.log("target %s, %d frames to t = %g" % (os.path.basename(args.target), len(times), times[-1]))

    simple.SaveData(os.path.join(out, "field.vti"), proxy=p.field, DataMode="Binary")

    view = make_view(p, [args.size, args.size])
    centroids = []
    every = max(1, len(times) // 10)
    for k, t in enumerate(times):
        view.ViewTime = t
        p.flow.UpdatePipeline(t)
        simple.Render(view)
        simple.SaveScreenshot(os.path.join(out, "frames", "frame_%04d.png" % k), view,
                              ImageResolution=[args.size, args.size])
        loops = bf.loops_of(bf.fetch(p.flow, t))
        if not loops:
            sys.stderr.write("demo: the simulation stopped at t = %g (see the error above)\n" % t)
            return 1
        centroids.append(bf.area_centroid(loops[0])[0])
        if k % every == 0 or k == len(times) - 1:
            bf.log("frame %d/%d  t = %.2f  %.1f s" % (k, len(times) - 1, t, time.time() - start))
    simple.SaveScreenshot(os.path.join(out, "final.png"), view, ImageResolution=[args.size, args.size])

    # The whole series with ParaView's standard writers.
    simple.SaveData(os.path.join(out, "bubble.pvd"), proxy=p.flow, WriteTimeSteps=1,
                    DataMode="Binary")

    # A playable animation (FFMPEG AVI in this ParaView build).
    scene = simple.GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    scene.PlayMode = "Snap To TimeSteps"
    movie = os.path.join(out, "bubble.avi")
    try:
        simple.SaveAnimation(movie, view, ImageResolution=[args.size, args.size], FrameRate=15)
    except Exception as e:  # keep the rest of the outputs
        sys.stderr.write("demo: could not write the animation: %s\n" % e)
        movie = None

    m = bf.shape_metrics(p, times[-1])
    pixel = p.reader.PixelSize
    metrics = {
        "target": os.path.abspath(args.target),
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
        "animation": os.path.basename(movie) if movie else None,
    }
    bf.write_json(os.path.join(out, "metrics.json"), metrics)
    bf.log("done in %.1f s: IoU %.4f, Hausdorff %.2f px, area error %.2e, jitter %.2e px/time -> %s"
           % (metrics["wall_time_s"], metrics["iou"], metrics["hausdorff_px"], metrics["area_error"],
              metrics["jitter_px_per_time"], out))
    return 0


if __name__ == "__main__":
    rc = main(sys.argv[1:])
    sys.stdout.flush()
    sys.stderr.flush()
    # pvpython's teardown of the Mesa/GLX contexts under Xvfb fails with
    # "GLXBadContext" after SaveAnimation and would turn a good run into exit
    # code 1; every file is written and closed by now, so leave directly.
    os._exit(rc)
