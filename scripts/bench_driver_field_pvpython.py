"""Times Image To Driver Field as a ParaView proxy in pvpython.

    pvpython scripts/bench_driver_field_pvpython.py [--sizes 1024,2048] [--runs 10]
        [--plugin PATH] [--json PATH]

For each size n: a PNG of a disk with a wavy edge (radius 3n/8, the mask of
Testing/Benchmarks/BenchDriverField.cxx) is written to a temporary folder
and read with Target Image Reader; Image To Driver Field follows with its
defaults (BandWidth 4, BlurSigma 3). BlurSigma then alternates between 3.0
and 2.9 (the same kernel size) and each change is timed:
  - set_ms: setting the property (pushed to the VTK object);
  - update_ms: proxy.UpdatePipeline() after it (the filter re-executes);
  - vtk_update_ms: the same filter's own vtkAlgorithm::Update() after the
    next property set (GetClientSideObject, builtin session);
the two updates alternate in one loop, so their ratio (the median of the
per-run ratios) is fair on a loaded machine. Testing/Benchmarks/
BenchDriverFieldFilter compares that Update() with the core call.
Medians (and minima) over --runs runs, after two untimed warm-up runs, are
printed in ms per size; --json PATH writes them with every run's time and
the load average before and after. Nothing renders: no display needed.

The plugin is build/lib/paraview-5.11/plugins/BubbleFlow/BubbleFlow.so of
the repository that holds this script (or --plugin PATH, or
$BUBBLEFLOW_PLUGIN).
"""
import argparse
import json
import os
import shutil
import statistics
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
DEFAULT_PLUGIN = os.environ.get("BUBBLEFLOW_PLUGIN") or os.path.join(
    ROOT, "build", "lib", "paraview-5.11", "plugins", "BubbleFlow", "BubbleFlow.so")
SIGMAS = (3.0, 2.9)


def parse_args():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="1024,2048",
                        help="comma-separated image sides in pixels (default 1024,2048)")
    parser.add_argument("--runs", type=int, default=10,
                        help="timed BlurSigma changes per size (default 10)")
    parser.add_argument("--plugin", default=DEFAULT_PLUGIN,
                        help="the BubbleFlow plugin .so (default %(default)s)")
    parser.add_argument("--json", metavar="PATH", help="also write the results to PATH as JSON")
    parser.add_argument("--markdown", metavar="PATH",
                        help="also write the table to PATH (what ./scripts/bench-all splices)")
    args = parser.parse_args()
    try:
        args.sizes = [int(s) for s in args.sizes.split(",") if s.strip()]
    except ValueError:
        parser.error("--sizes takes integers separated by commas, e.g. 1024,2048")
    if not args.sizes or min(args.sizes) < 16:
        parser.error("--sizes needs sides of at least 16 pixels")
    if args.runs < 1:
        parser.error("--runs must be at least 1")
    if not os.path.isfile(args.plugin):
        parser.error("no plugin at %s; build it (cmake --build build) or pass --plugin PATH"
                     % args.plugin)
    return args


def load_average():
    try:
        return list(os.getloadavg())
    except OSError:
        return None


def write_disk_png(path, n):
    """A black wavy disk (the target: dark is inside) on white, n x n pixels."""
    import numpy as np
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOImage import vtkPNGWriter

    j, i = np.mgrid[0:n, 0:n].astype(np.float64)
    c = 0.5 * n
    a = np.arctan2(j - c, i - c)
    r = 0.375 * n * (1.0 + 0.05 * np.sin(5.0 * a))
    inside = np.hypot(i - c, j - c) <= r
    pixels = np.where(inside, 0, 255).astype(np.uint8)
    image = vtkImageData()
    image.SetDimensions(n, n, 1)
    scalars = numpy_support.numpy_to_vtk(pixels.ravel(), deep=1)
    scalars.SetName("PNGImage")
    image.GetPointData().SetScalars(scalars)
    writer = vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputData(image)
    writer.Write()
    return int(inside.sum())


def summary(values):
    return {"median_ms": statistics.median(values), "min_ms": min(values),
            "runs_ms": values}


def bench_size(simple, folder, n, runs):
    png = os.path.join(folder, "disk_%d.png" % n)
    inside = write_disk_png(png, n)
    reader = simple.TargetImageReader(FileName=[png])
    field = simple.ImageToDriverField(Input=reader)
    field.BlurSigma = SIGMAS[0]
    field.UpdatePipeline()
    info = field.GetDataInformation()
    if info.GetNumberOfPoints() != n * n:
        raise RuntimeError("Image To Driver Field gave %d points for a %d x %d image"
                           % (info.GetNumberOfPoints(), n, n))
    area = field.FieldData["TargetArea"].GetRange()[0]
    if area != inside:
        raise RuntimeError("TargetArea %g, the PNG has %d inside pixels" % (area, inside))

    # Alternately, so both see the same machine load: a BlurSigma change then
    # UpdatePipeline, and a BlurSigma change then the VTK object's own
    # Update() (builtin session only; the plugin's classes are not
    # Python-wrapped, so the property is set through the proxy either way).
    algorithm = field.GetClientSideObject()
    clock = time.perf_counter
    set_ms, update_ms, vtk_update_ms = [], [], []
    sigma = 0
    for k in range(runs + 2):  # the first two are warm-up
        sigma = 1 - sigma
        t0 = clock()
        field.BlurSigma = SIGMAS[sigma]
        t1 = clock()
        field.UpdatePipeline()
        t2 = clock()
        if algorithm is not None:
            sigma = 1 - sigma
            field.BlurSigma = SIGMAS[sigma]
            t3 = clock()
            algorithm.Update()
            t4 = clock()
        if k >= 2:
            set_ms.append(1e3 * (t1 - t0))
            update_ms.append(1e3 * (t2 - t1))
            if algorithm is not None:
                vtk_update_ms.append(1e3 * (t4 - t3))

    simple.Delete(field)
    simple.Delete(reader)
    os.remove(png)
    result = {"size": n, "inside_pixels": inside, "set": summary(set_ms),
              "update": summary(update_ms)}
    if vtk_update_ms:
        result["vtk_update"] = summary(vtk_update_ms)
        result["update_over_vtk_update"] = statistics.median(
            u / v for u, v in zip(update_ms, vtk_update_ms))
    return result


def main():
    args = parse_args()
    from paraview import simple

    simple.LoadPlugin(args.plugin, remote=False, ns=simple.__dict__)
    load_before = load_average()
    folder = tempfile.mkdtemp(prefix="bubbleflow_bench_field_")
    results = []
    try:
        for n in args.sizes:
            results.append(bench_size(simple, folder, n, args.runs))
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    load_after = load_average()

    lines = ["Image To Driver Field in pvpython, BlurSigma %g <-> %g, median (min) of %d runs, ms:"
             % (SIGMAS[0], SIGMAS[1], args.runs), "",
             "| size | UpdatePipeline | property set | vtkAlgorithm::Update | UpdatePipeline / Update |",
             "|---|---|---|---|---|"]
    for r in results:
        vtk = r.get("vtk_update")
        lines.append("| %d² | %.2f (%.2f) | %.2f | %s | %s |" % (
            r["size"], r["update"]["median_ms"], r["update"]["min_ms"], r["set"]["median_ms"],
            "%.2f (%.2f)" % (vtk["median_ms"], vtk["min_ms"]) if vtk else "-",
            "%.2fx" % r["update_over_vtk_update"] if vtk else "-"))
    print("\n".join(lines))
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write("\n".join(lines) + "\n")

    def fmt(load):
        return " ".join("%.2f" % v for v in load) if load else "unknown"

    print("load average before: %s, after: %s" % (fmt(load_before), fmt(load_after)))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"plugin": os.path.abspath(args.plugin), "sigmas": list(SIGMAS),
                       "runs": args.runs, "load_before": load_before,
                       "load_after": load_after, "results": results}, f, indent=2)
            f.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
