"""Usage: pvbatch scripts/batch.py [--out DIR] [--preset NAME] [--size PX] IMAGE_OR_FOLDER...
       mpiexec -n N pvbatch scripts/batch.py [options] IMAGE_OR_FOLDER...

BubbleFlow on many target images, with the plugin's pipeline exactly as the
GUI builds it (scripts/bubbleflow_pipeline.py): Target Image Reader -> Image
To Driver Field -> Bubble Seed On Target -> Bubble Flow. A folder
argument stands for the images in it (png, jpg, jpeg, bmp, tif, tiff, pgm,
ppm, pbm; not recursive, sorted by name).

For every image NAME.ext it writes into DIR/NAME/ (default DIR: out/batch):
  bubble.pvd (+ bubble/ folder)  every frame of the flow, ParaView's PVD/VTP
                                 writers, inline binary XML
  final.png                      the last frame, drawn as scripts/demo.py does
                                 (light gray target, blue bubble)
  metrics.json                   Bubble Shape Metrics at the last time (IoU,
                                 Hausdorff and mean distance, area error,
                                 corner gap), plus frames, wall time and the
                                 rank and process id that simulated it
and for the whole batch, in input order, one row per image (failures too,
with the reason):
  DIR/metrics.json, DIR/metrics.csv, DIR/metrics.md (also printed at the end)

Several ranks: `mpiexec -n N pvbatch scripts/batch.py ...` (no --symmetric)
spreads the images over the ranks, statically and round-robin: image k of
the input list (k = 0, 1, ...) is simulated by rank k mod N alone, in its own
local ParaView session (no collective communication while it works), and
rank 0 gathers the rows. Each rank prints a progress line, with its rank
number, as it finishes each of its images; OpenCV runs one thread per rank.
As root mpiexec needs --allow-run-as-root, and more ranks than cores need
--oversubscribe. Gathering uses mpi4py (python3-mpi4py, which Debian's
python3-paraview depends on).

Rendering needs an X display: on a headless machine run it under Xvfb
(all ranks share the display):

    xvfb-run -a -s "-screen 0 1280x1024x24" pvbatch scripts/batch.py \
        --out /tmp/shapes Data/Targets/star.png Data/Targets/heart.png
    xvfb-run -a -s "-screen 0 1280x1024x24" mpiexec -n 2 pvbatch scripts/batch.py \
        --out /tmp/suite Data/Targets

The plugin is build/lib/paraview-5.11/plugins/BubbleFlow/BubbleFlow.so, or
$BUBBLEFLOW_PLUGIN, or <$BUBBLEFLOW_BUILD>/lib/... (pvpython works as well
as pvbatch, on one process). An image that fails (missing, empty,
unreadable, no shape) is reported with its reason and skipped; the others
still run, on every rank. Exit status: 0 when every image succeeded, 1 when
any failed (on any rank), 2 for bad arguments.
"""
import argparse
import contextlib
import csv
import gc
import json
import os
import sys
import time
import traceback

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bubbleflow_pipeline as bf  # noqa: E402
import demo  # noqa: E402  (make_view: the demo's picture)

from paraview import servermanager  # noqa: E402
from paraview import simple  # noqa: E402

IMAGE_EXTENSIONS = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".pgm", ".ppm", ".pbm")

# The per-image values of the batch table, in column order.
METRIC_FIELDS = ("frames", "simulated_time", "iou", "hausdorff_px", "mean_distance_px",
                 "area_error", "max_corner_gap_px", "corner_count")

# mpi4py message tags between rank 0 and the other ranks (MPI_COMM_WORLD).
REPLY_TAG = 31791    # a rank's rows, to rank 0
RELEASE_TAG = 31792  # rank 0 to a rank: every row is in, go back to ParaView's loop
POLL_S = 0.05        # idle ranks poll instead of spinning in a blocking MPI call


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


def run_one(path, outdir, preset, size, rank=0):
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
            # Which process simulated it: under mpiexec each image has one.
            "rank": rank,
            "pid": os.getpid(),
        }
        bf.write_json(os.path.join(outdir, "metrics.json"), metrics)
        return metrics
    finally:
        if view is not None:
            delete_all([view])
        delete_all([p.flow, p.seed, p.field, p.reader])


def run_share(jobs, rank, nranks, out, preset, size, rows):
    """Runs this rank's images (index k with k mod nranks == rank) and appends
    one table row per image to `rows` as it goes, so that the rows done so far
    survive an unexpected error."""
    for k in range(rank, len(jobs), nranks):
        path, name = jobs[k]
        tag = "rank %d: [%d/%d] %s" % (rank, k + 1, len(jobs), name)
        bf.log("%s <- %s" % (tag, path))
        row = {"index": k, "name": name, "target": path, "rank": rank, "pid": os.getpid(),
               "status": "failed", "error": None}
        row.update((f, None) for f in METRIC_FIELDS)
        start = time.time()
        try:
            m = run_one(path, os.path.join(out, name), preset, size, rank)
            row.update((f, m[f]) for f in METRIC_FIELDS)
            row["status"] = "done"
            bf.log("%s done: IoU %.4f  Hausdorff %.2f px  area error %.2e  (%.1f s)"
                   % (tag, m["iou"], m["hausdorff_px"], m["area_error"], m["wall_time_s"]))
        except ImageFailed as e:
            row["error"] = str(e)
        except Exception as e:  # keep going with the other images
            traceback.print_exc()
            row["error"] = "unexpected error: %s" % e
        row["wall_time_s"] = time.time() - start
        if row["error"]:
            sys.stderr.write("batch: rank %d: FAILED %s: %s\n" % (rank, path, row["error"]))
            sys.stderr.flush()
            bf.log("%s FAILED: %s" % (tag, row["error"]))
        rows.append(row)


# --- several ranks ------------------------------------------------------------
#
# Under `mpiexec pvbatch` (without --symmetric) only rank 0 runs this script;
# the other ranks sit in ParaView's server loop and execute what rank 0's
# session sends them, collectively: every UpdatePipeline runs on all ranks,
# rank r gets piece r, and the bubble (a single piece) is only on rank 0. So
# a ParaView session spanning the ranks cannot simulate different images on
# different ranks. Instead:
#   1. rank 0 starts the other ranks with one pipeline update of a
#      Programmable Source, the one ParaView object whose code runs on every
#      rank; its script calls satellite_share() on ranks > 0;
#   2. every rank runs its images in a new session of its own, made while
#      the global controller is a one-process vtkDummyController: its proxies
#      live on this process only, every update asks for piece 0 of 1 (the
#      whole image), views render without compositing, writers write one
#      piece. Nothing in it talks to the other ranks, so a failure there
#      cannot leave a collective call unmatched;
#   3. each rank sends its rows to rank 0 (mpi4py, point to point) and waits,
#      sleeping, until rank 0 has them all; rank 0 writes the table, then
#      ends ParaView's loop on the other ranks and finalizes MPI on all.
# The assignment is static round-robin by input index (image k on rank k mod
# N): it needs no coordination while the images run (a rank that fails
# cannot stall the others' share), it is reproducible from the command line
# alone, and images of the suite cost about the same (~2.5 s each), so
# dynamic balancing would gain little; round-robin rather than contiguous
# blocks also spreads a folder's similar (sorted) images over the ranks.
# --symmetric is refused: there every rank runs this script, and ParaView
# turns off the property domains process-wide, so proxies lose their
# data-dependent defaults (representation type, colouring: demo.make_view
# fails) and would not be the GUI's pipeline any more.

# Sessions keep a raw pointer to the controller they were made with: the
# dummy controllers must outlive them, so they are never freed.
_LOCAL_CONTROLLERS = []

SATELLITE_SCRIPT = """
import sys, time, traceback
from vtkmodules.vtkParallelCore import vtkMultiProcessController
_bf_rank = vtkMultiProcessController.GetGlobalController().GetLocalProcessId()
if _bf_rank > 0:
    from mpi4py import MPI
    try:
        sys.path.insert(0, %(scripts)r)
        import batch
        _bf_reply = batch.satellite_share(%(payload)r)
    except BaseException:
        _bf_reply = {"rank": _bf_rank, "rows": [], "error": traceback.format_exc()}
    # Always answer, or rank 0 would wait forever. The reply goes out only
    # when rank 0 is done with its own share, and a blocking MPI call spins
    # on a core meanwhile: poll and sleep instead, for the reply and then for
    # rank 0's release (rather than spinning in ParaView's loop).
    _bf_request = MPI.COMM_WORLD.isend(_bf_reply, dest=0, tag=%(reply_tag)d)
    while not _bf_request.Test():
        time.sleep(%(poll)r)
    while not MPI.COMM_WORLD.Iprobe(source=0, tag=%(release_tag)d):
        time.sleep(%(poll)r)
    MPI.COMM_WORLD.recv(source=0, tag=%(release_tag)d)
"""


def global_controller():
    from vtkmodules.vtkParallelCore import vtkMultiProcessController
    return vtkMultiProcessController.GetGlobalController()


@contextlib.contextmanager
def local_session():
    """A new builtin session that runs on this process only (see above), made
    the active one for paraview.simple; the previous one is restored after."""
    from vtkmodules.vtkParallelCore import vtkMultiProcessController, vtkDummyController
    world = vtkMultiProcessController.GetGlobalController()
    alone = vtkDummyController()
    _LOCAL_CONTROLLERS.append(alone)
    previous = servermanager.ActiveConnection
    connection = None
    vtkMultiProcessController.SetGlobalController(alone)
    try:
        connection = servermanager.Connect()
        # What paraview.simple does for a new session: time keeper, animation
        # scene (SaveData with WriteTimeSteps uses them), settings.
        servermanager.ParaViewPipelineController().InitializeSession(connection.Session)
        simple.SetActiveConnection(connection)
        yield connection
    finally:
        # Close it while the dummy controller is still the global one: its
        # views and writers must not reach for the other ranks on the way out.
        if connection is not None:
            simple.SetActiveConnection(previous)
            servermanager.Disconnect(connection)
            connection = None
            gc.collect()
        vtkMultiProcessController.SetGlobalController(world)


def limit_opencv_threads():
    """cv::setNumThreads(1) in this process. The filters leave OpenCV's pool
    as the application set it; N ranks on N cores each with a pool of N
    threads would oversubscribe the machine N times (and with --oversubscribe
    mpiexec does not bind ranks to cores, so the pool sees every core; and
    OpenCV 4.6 with TBB ignores OPENCV_FOR_THREADS_NUM). pvbatch has no cv2
    module: call the C++ function in the libopencv_core the plugin loaded.
    Returns None, or why it could not."""
    import ctypes
    try:
        with open("/proc/self/maps") as f:
            libs = [line.split()[-1] for line in f if "libopencv_core.so" in line]
        if not libs:
            return "OpenCV is not loaded; its thread count is unchanged"
        lib = ctypes.CDLL(libs[0])
        set_threads = lib._ZN2cv13setNumThreadsEi  # cv::setNumThreads(int), Itanium ABI name
        set_threads.argtypes = [ctypes.c_int]
        set_threads.restype = None
        set_threads(1)
        return None
    except (OSError, AttributeError) as e:
        return "could not limit OpenCV to one thread (%s)" % e


def satellite_share(payload):
    """Entry point on ranks > 0 (from SATELLITE_SCRIPT): runs this rank's
    images in a local session and returns the reply for rank 0. Never raises."""
    rank = global_controller().GetLocalProcessId()
    rows = []
    error = None
    # ParaView captures a Programmable Source's stdout and stderr and passes
    # them on when the script ends: write to the process's own streams
    # instead, so that each progress line appears when its image is done.
    captured = sys.stdout, sys.stderr
    sys.stdout = sys.__stdout__ or sys.stdout
    sys.stderr = sys.__stderr__ or sys.stderr
    try:
        job = json.loads(payload)
        if os.path.isdir(job["cwd"]):
            os.chdir(job["cwd"])  # image paths are as given on rank 0's command line
        os.environ["BUBBLEFLOW_PLUGIN"] = job["plugin"]
        jobs = [tuple(j) for j in job["jobs"]]
        if range(rank, len(jobs), job["ranks"]):
            with local_session():
                bf.load_plugin()
                note = limit_opencv_threads()
                if note:
                    sys.stderr.write("batch: rank %d: %s\n" % (rank, note))
                run_share(jobs, rank, job["ranks"], job["out"], job["preset"], job["size"], rows)
    except BaseException:
        error = traceback.format_exc()
        sys.stderr.write("batch: rank %d stopped:\n%s" % (rank, error))
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        sys.stdout, sys.stderr = captured
    return {"rank": rank, "rows": rows, "error": error}


def start_satellites(payload):
    """Starts satellite_share() on ranks 1..N-1 (see above) and returns at once.
    Returns the Programmable Source proxy, to delete after the gather."""
    script = SATELLITE_SCRIPT % {"scripts": os.path.dirname(os.path.abspath(__file__)),
                                 "payload": payload, "reply_tag": REPLY_TAG,
                                 "release_tag": RELEASE_TAG, "poll": POLL_S}
    session = servermanager.ActiveConnection.Session
    source = simple.ProgrammableSource(OutputDataSetType="vtkTable", Script=script)
    # An update is three messages to the other ranks: prepare progress,
    # execute, clean up progress. ParaView broadcasts each with a barrier, so
    # the third would wait until the other ranks finished their whole share.
    # Preparing progress here first makes the update's own prepare/clean-up
    # nested no-ops: the execute message goes out and rank 0 goes on with its
    # own share. The matching clean-up is in stop_satellites().
    session.PrepareProgress()
    # ParaView runs Programmable Source scripts in __main__, after importing
    # vtk's numpy algorithms there (sum, max, min, all, abs...): on rank 0
    # that is this script's namespace. Put it back as it was.
    import __main__
    namespace = vars(__main__)
    saved = dict(namespace)
    try:
        source.UpdatePipeline()
    finally:
        for name in [n for n in namespace if n not in saved]:
            del namespace[name]
        namespace.update(saved)
    return source


def gather(comm, nranks):
    """Rows from ranks 1..N-1 (waiting for each), then releases them, whatever
    happened: a rank left waiting would hang the shutdown. Returns (rows,
    rank errors)."""
    rows, errors = [], []
    try:
        for r in range(1, nranks):
            try:
                while not comm.Iprobe(source=r, tag=REPLY_TAG):
                    time.sleep(POLL_S)
                reply = comm.recv(source=r, tag=REPLY_TAG)
                rows.extend(reply.get("rows", []))
                if reply.get("error"):
                    errors.append((r, reply["error"].strip().splitlines()[-1]))
            except Exception as e:
                errors.append((r, "unreadable reply (%s)" % e))
    finally:
        for r in range(1, nranks):
            comm.send(None, dest=r, tag=RELEASE_TAG)
    return rows, errors


def stop_satellites(source):
    servermanager.ActiveConnection.Session.CleanupPendingProgress()
    delete_all([source])


def exit_process(rc, nranks, symmetric):
    """Ends the process with status rc, also under mpiexec: the other ranks
    leave ParaView's loop and every rank finalizes MPI, so mpiexec reports
    rc (0 or 1) instead of an abnormal termination."""
    sys.stdout.flush()
    sys.stderr.flush()
    controller = global_controller()
    if controller is not None and controller.IsA("vtkMPIController"):
        if nranks > 1 and not symmetric:
            # What deleting the session would do; after it the other ranks
            # finalize: a barrier on MPI_COMM_WORLD, then MPI_Finalize.
            controller.TriggerBreakRMIs()
        controller.Barrier()
        controller.Finalize()
    # pvbatch/pvpython under Xvfb can fail tearing down the GLX context
    # ("GLXBadContext") and return 1 after a good run; every file is closed.
    os._exit(rc)


# --- the table ------------------------------------------------------------------

def write_table(out, rows, problems, nranks, wall):
    """DIR/metrics.json, .csv and .md; returns the Markdown text."""
    os.makedirs(out, exist_ok=True)
    failed = [r for r in rows if r["status"] != "done"]
    summary = {
        "ranks": nranks,
        "assignment": "round-robin: image k (0-based, input order) on rank k mod %d" % nranks,
        "images": len(rows),
        "done": len(rows) - len(failed),
        "failed": len(failed),
        "problems": [{"argument": a, "error": why} for a, why in problems],
        "wall_time_s": wall,
        "targets": rows,
    }
    bf.write_json(os.path.join(out, "metrics.json"), summary)

    columns = ("index", "name", "status", "rank") + METRIC_FIELDS + ("wall_time_s", "target", "error")
    with open(os.path.join(out, "metrics.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for r in rows:
            w.writerow(["" if r.get(c) is None else r.get(c) for c in columns])

    def num(v, fmt):
        return "-" if v is None else fmt % v

    lines = ["| # | image | rank | status | IoU | Hausdorff px | mean px | area err | corner gap px "
             "| frames | wall s | error |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append("| %d | %s | %d | %s | %s | %s | %s | %s | %s | %s | %.1f | %s |" % (
            r["index"] + 1, r["name"], r["rank"], r["status"], num(r["iou"], "%.4f"),
            num(r["hausdorff_px"], "%.2f"), num(r["mean_distance_px"], "%.2f"),
            num(r["area_error"], "%.1e"), num(r["max_corner_gap_px"], "%.2f"),
            num(r["frames"], "%d"), r["wall_time_s"],
            (r["error"] or "").replace("|", "\\|")))
    text = "\n".join(lines) + "\n"
    with open(os.path.join(out, "metrics.md"), "w") as f:
        f.write(text)
    return text


def main(argv, nranks, symmetric):
    ap = argparse.ArgumentParser(
        prog="batch.py",
        description="Run BubbleFlow on a list of target images (files or folders); under "
                    "mpiexec the images are spread over the ranks (image k on rank k mod N).")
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
    if nranks > 1 and symmetric:
        sys.stderr.write("batch: run it without --symmetric: `mpiexec -n %d pvbatch batch.py ...` "
                         "hands the images out to the ranks itself\n" % nranks)
        return 2

    try:
        bf.load_plugin()
    except RuntimeError as e:
        sys.stderr.write("batch: %s\n" % e)
        return 1
    comm = None
    if nranks > 1:
        try:
            from mpi4py import MPI
            comm = MPI.COMM_WORLD
        except ImportError as e:
            sys.stderr.write("batch: %d ranks need mpi4py to gather the results (%s); on Debian: "
                             "apt-get install python3-mpi4py\n" % (nranks, e))
            return 1

    start = time.time()
    jobs, problems = collect(args.images)
    for folder, why in problems:
        sys.stderr.write("batch: FAILED %s: %s\n" % (folder, why))
    out = os.path.abspath(args.out)
    if nranks > 1:
        bf.log("%d image(s) on %d ranks, round-robin (image k on rank k mod %d)"
               % (len(jobs), nranks, nranks))

    rows, rank_errors = [], []
    if nranks == 1:
        run_share(jobs, 0, 1, out, args.preset, args.size, rows)
    else:
        payload = json.dumps({"jobs": jobs, "ranks": nranks, "out": out, "preset": args.preset,
                              "size": args.size, "cwd": os.getcwd(), "plugin": bf.plugin_path()})
        source = start_satellites(payload)
        try:
            with local_session():
                note = limit_opencv_threads()
                if note:
                    sys.stderr.write("batch: rank 0: %s\n" % note)
                run_share(jobs, 0, nranks, out, args.preset, args.size, rows)
        except BaseException as e:  # rank 0 must still reach the gather
            traceback.print_exc()
            rank_errors.append((0, str(e) or e.__class__.__name__))
        more, errors = gather(comm, nranks)
        rows.extend(more)
        rank_errors.extend(errors)
        stop_satellites(source)

    # One row per image, in input order, also for images whose rank stopped.
    by_index = {}
    for r in rows:
        by_index.setdefault(r["index"], r)
    table = []
    for k, (path, name) in enumerate(jobs):
        if k not in by_index:
            row = {"index": k, "name": name, "target": path, "rank": k % nranks, "pid": None,
                   "status": "failed", "wall_time_s": 0.0,
                   "error": "rank %d returned no result for it (see its error above)" % (k % nranks)}
            row.update((f, None) for f in METRIC_FIELDS)
            by_index[k] = row
        table.append(by_index[k])
    text = write_table(out, table, problems, nranks, time.time() - start)

    failed = [(r["target"], r["error"]) for r in table if r["status"] != "done"] + list(problems)
    failed += [("rank %d" % r, why) for r, why in rank_errors]
    done = sum(1 for r in table if r["status"] == "done")
    sys.stdout.write(text)
    bf.log("%d of %d image(s) done, %d failed, on %d rank(s) in %.1f s -> %s (metrics.json, "
           "metrics.csv, metrics.md)" % (done, len(jobs), len(table) - done, nranks,
                                          time.time() - start, out))
    if failed:
        sys.stderr.write("batch: %d failure(s):\n" % len(failed))
        for path, why in failed:
            sys.stderr.write("  %s: %s\n" % (path, why))
    return 1 if failed else 0


if __name__ == "__main__":
    _controller = global_controller()
    _nranks = _controller.GetNumberOfProcesses() if _controller is not None else 1
    _symmetric = bool(servermanager.vtkProcessModule.GetProcessModule().GetSymmetricMPIMode())
    try:
        if _symmetric and _controller.GetLocalProcessId() > 0:
            rc = 2  # rank 0 explains; see main()
        else:
            rc = main(sys.argv[1:], _nranks, _symmetric)
    except BaseException:
        traceback.print_exc()
        rc = 1
    exit_process(rc, _nranks, _symmetric)
