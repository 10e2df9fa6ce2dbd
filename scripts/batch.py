"""Usage: pvbatch scripts/batch.py [--out DIR] [--preset NAME] [--size PX] IMAGE_OR_FOLDER...

BubbleFlow on many target images, one after the other, with the plugin's
pipeline exactly as the GUI builds it (scripts/bubbleflow_pipeline.py):
Target Image Reader -> Image To Driver Field -> Bubble Seed (on the target)
-> Bubble Flow. A folder argument stands for the images in it (png, jpg,
jpeg, bmp, tif, tiff, pgm, ppm, pbm; not recursive, sorted by name).

For every image NAME.ext it writes into DIR/NAME/ (default DIR: out/batch):
  bubble.pvd (+ bubble/ folder)  every frame of the flow, ParaView's PVD/VTP
                                 writers, inline binary XML
  final.png                      the last frame, drawn as scripts/demo.py does
                                 (light gray target, blue bubble)
  metrics.json                   Bubble Shape Metrics at the last time (IoU,
                                 Hausdorff and mean distance, area error,
                                 corner gap), plus frames and wall time

Rendering needs an X display: on a headless machine run it under Xvfb:

    xvfb-run -a -s "-screen 0 1280x1024x24" pvbatch scripts/batch.py \
        --out /tmp/shapes Data/Targets/star.png Data/Targets/heart.png
    xvfb-run -a -s "-screen 0 1280x1024x24" pvbatch scripts/batch.py Data/Targets

The plugin is build/lib/paraview-5.11/plugins/BubbleFlow/BubbleFlow.so, or
$BUBBLEFLOW_PLUGIN, or <$BUBBLEFLOW_BUILD>/lib/... (pvpython works as well
as pvbatch). An image that fails (missing, empty, unreadable, no shape) is
reported with its reason and skipped; the others still run. Exit status: 0
when every image succeeded, 1 when any failed, 2 for bad arguments.
"""
import argparse
import os
import sys
import time
import traceback

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bubbleflow_pipeline as bf  # noqa: E402
import demo  # noqa: E402  (make_view: the demo's picture)

from paraview import simple  # noqa: E402

IMAGE_EXTENSIONS = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".pgm", ".ppm", ".pbm")


class ImageFailed(Exception):
    """One image could not be processed; the message says why."""


def collect(args):
    """(image path, output name) pairs from files and folders, in order.
    Returns (jobs, problems)."""
    jobs, problems, used = [], [], set()
    for a in args:
        if os.path.isdir(a):
            found = sorted(os.path.join(a, f) for f in os.listdir(a)
                           if f.lower().endswith(IMAGE_EXTENSIONS)
                           and os.path.isfile(os.path.join(a, f)))
            if not found:
                problems.append((a, "folder '%s' holds no target image (%s)"
                                 % (a, " ".join(IMAGE_EXTENSIONS))))
            paths = found
        else:
            paths = [a]
        for p in paths:
            stem, ext = os.path.splitext(os.path.basename(p))
            name = stem or "image"
            if name in used:  # star.png and star.jpg: star, star_jpg
                name = "%s_%s" % (stem, ext.lstrip(".").lower())
            k = 2
            base = name
            while name in used:
                name = "%s_%d" % (base, k)
                k += 1
            used.add(name)
            jobs.append((p, name))
    return jobs, problems


def delete_all(proxies):
    for proxy in proxies:
        if proxy is not None:
            try:
                simple.Delete(proxy)
            except Exception:
                pass


def run_one(path, outdir, preset, size):
    """Runs one image; returns its metrics dict or raises ImageFailed."""
    problem = bf.check_image(path)
    if problem:
        raise ImageFailed(problem)
    start = time.time()
    p = bf.build_pipeline(path, preset=preset)
    view = None
    try:
        p.reader.UpdatePipeline()
        if p.reader.GetDataInformation().GetNumberOfPoints() == 0:
            raise ImageFailed("could not read '%s' as an image (not a supported format, or "
                              "corrupt; see the reader's error above)" % path)
        p.field.UpdatePipeline()
        area = p.field.GetDataInformation().GetFieldDataInformation().GetArrayInformation("TargetArea")
        if p.field.GetDataInformation().GetNumberOfPoints() == 0:
            raise ImageFailed("no driver field for '%s' (see the error above)" % path)
        if area is not None and area.GetComponentRange(0)[1] <= 0:
            raise ImageFailed("'%s' holds no shape: no pixel darker than the threshold (a light "
                              "shape on a dark background needs InvertMask)" % path)
        times = p.times
        last = times[-1]
        final = bf.fetch(p.flow, last)
        if not bf.loops_of(final):
            raise ImageFailed("the simulation of '%s' produced no bubble at t = %g (see the error "
                              "above)" % (path, last))

        os.makedirs(outdir, exist_ok=True)
        simple.SaveData(os.path.join(outdir, "bubble.pvd"), proxy=p.flow, WriteTimeSteps=1,
                        **bf.XML_WRITE_OPTIONS)

        view = demo.make_view(p, [size, size])
        view.ViewTime = last
        p.flow.UpdatePipeline(last)
        simple.Render(view)
        simple.SaveScreenshot(os.path.join(outdir, "final.png"), view, ImageResolution=[size, size])

        m = bf.shape_metrics(p, last)
        metrics = {
            "target": os.path.abspath(path),
            "preset": preset,
            "frames": len(times),
            "simulated_time": last,
            "iou": m.get("IoU"),
            "hausdorff_px": m.get("HausdorffDistance"),
            "mean_distance_px": m.get("MeanDistance"),
            "area_error": m.get("AreaError"),
            "max_corner_gap_px": m.get("MaxCornerGap"),
            "corner_count": m.get("CornerCount"),
            "wall_time_s": time.time() - start,
        }
        bf.write_json(os.path.join(outdir, "metrics.json"), metrics)
        return metrics
    finally:
        if view is not None:
            delete_all([view])
        delete_all([p.flow, p.seed, p.field, p.reader])


def main(argv):
    ap = argparse.ArgumentParser(
        prog="batch.py",
        description="Run BubbleFlow on a list of target images (files or folders).")
    ap.add_argument("images", nargs="+", metavar="IMAGE_OR_FOLDER")
    ap.add_argument("--out", default=os.path.join(bf.ROOT, "out", "batch"),
                    help="output folder, one sub-folder per image (default out/batch)")
    ap.add_argument("--preset", default="default", choices=sorted(bf.PRESETS))
    ap.add_argument("--size", type=int, default=512, help="final.png size in pixels (default 512)")
    try:
        args = ap.parse_args(argv)
    except SystemExit as e:
        return 2 if e.code else 0
    if args.size < 16:
        sys.stderr.write("batch: --size must be at least 16\n")
        return 2

    try:
        bf.load_plugin()
    except RuntimeError as e:
        sys.stderr.write("batch: %s\n" % e)
        return 1

    jobs, problems = collect(args.images)
    failed = list(problems)
    for folder, why in problems:
        sys.stderr.write("batch: FAILED %s: %s\n" % (folder, why))
    out = os.path.abspath(args.out)
    for k, (path, name) in enumerate(jobs):
        bf.log("[%d/%d] %s -> %s" % (k + 1, len(jobs), path, os.path.join(out, name)))
        try:
            m = run_one(path, os.path.join(out, name), args.preset, args.size)
            bf.log("      IoU %.4f  Hausdorff %.2f px  area error %.2e  (%.1f s)"
                   % (m["iou"], m["hausdorff_px"], m["area_error"], m["wall_time_s"]))
        except ImageFailed as e:
            failed.append((path, str(e)))
            sys.stderr.write("batch: FAILED %s: %s\n" % (path, e))
        except Exception as e:  # keep going with the other images
            failed.append((path, "unexpected error: %s" % e))
            traceback.print_exc()
            sys.stderr.write("batch: FAILED %s: unexpected error: %s\n" % (path, e))
        sys.stderr.flush()

    done = len(jobs) - (len(failed) - len(problems))
    bf.log("%d of %d image(s) done, %d failed -> %s" % (done, len(jobs), len(failed), out))
    if failed:
        sys.stderr.write("batch: %d failure(s):\n" % len(failed))
        for path, why in failed:
            sys.stderr.write("  %s: %s\n" % (path, why))
    return 1 if failed else 0


if __name__ == "__main__":
    rc = main(sys.argv[1:])
    sys.stdout.flush()
    sys.stderr.flush()
    # pvbatch/pvpython under Xvfb can fail tearing down the GLX context
    # ("GLXBadContext") and return 1 after a good run; every file is closed.
    os._exit(rc)
