"""@file demo3d.py
@brief ./scripts/demo --3d [TARGET]: a 3D bubble taking a 3D target;
./scripts/demo --3d --foam N [TARGET]: N connected 3D bubbles taking it;
./scripts/demo --3d --text WORD: a 3D word of connected bubbles
(bubbleflow_pipeline.build_text_pipeline_3d).

The target is a voxel volume (.vti with a TargetMask point array, such as
Data/Targets3D/*.vti) or a closed surface mesh (.stl, .obj, .ply, read by
Target Mesh Reader, which checks the file first, and voxelised by Surface To
Target Volume; a bad mesh ends with one "[bubbleflow] error: ..." line and
status 2); the pipeline is bubbleflow_pipeline's
build_pipeline_3d, the one a GUI user builds by hand. Writes the default
demo's outputs into --out: bubble.pvd (+ bubble/*.vtp, the surface per
frame), field.vti, frames/frame_NNNN.png (the bubble over the target's
translucent surface, a 3/4 perspective view), final.png, bubble.avi and
metrics.json (the shape metrics of the last frame against the goals, and
the volume error and vertex count of every frame). The bubble is drawn as
a soap film (issue 22): Bubble Flow's SimulateFilm on, the film thinning
as the bubble grows and spreading along it (FILM_* below), coloured by its
interference colour FilmColor; for renderers, mesh/bubble_NNNN.ply per
frame (colour and thickness per vertex) and final.gltf (the last frame
with its colours), see film_export.py and docs/export.md.

With --foam N the seed is Foam Seed On Target (N bubbles filling the
target, started at bf.FOAM_SEED_SCALE_3D of its size) and Bubble Flow runs
it as a 3D foam in Bubbles mode with the same soap film (the film carried
on every film of the foam, shared along the Plateau borders): the frames
show the bubbles in the film's interference colour, translucent so the
inner walls show, the exports (mesh/bubble_NNNN.ply, final.gltf) carry the
colours and thickness as for one bubble, and metrics.json judges the union
of the bubbles and lists every bubble's volume against its target.
"""
import math
import os
import sys
import time

import bubbleflow_pipeline as bf
import demo
import film_export

from paraview import servermanager, simple

# Issue 13's goals for a 3D target (lengths in voxels).
GOALS_3D = {"iou": 0.95, "hausdorff_vox": 2.0, "volume_error": 1e-3}

# The thin-film palette of the bubble preset (Data/Examples/bubbleflow_3d.py)
# at fractions of the mean curvature of the sphere of the target's volume:
# where the film bends more than that sphere it turns green and gold, flat
# faces and saddles violet.
FILM_PALETTE = [(0.6, (0.85, 0.55, 0.95)), (0.85, (0.35, 0.55, 0.95)), (1.0, (0.35, 0.85, 0.95)),
                (1.15, (0.55, 0.95, 0.55)), (1.5, (0.95, 0.85, 0.35))]
BACKGROUND = [0.08, 0.09, 0.12]
TARGET_GRAY = [0.78, 0.78, 0.78]
TARGET_OPACITY = 0.25
# The 3/4 view: from the +x, -y, +z octant, z up, so that three faces of a
# box (and the corners between them) show.
VIEW_DIRECTION = (0.72, -1.0, 0.62)
VIEW_ANGLE = 30.0
# The soap film of the demo. The seed grows into the target and its film
# thins by the area it gains, most where the bubble reaches into the
# target's far parts: it starts thick enough to be FILM_THICKNESS_AT_TARGET
# on average once the bubble has the target's area (white at first, the
# interference colours appearing as it grows), and spreads along the film
# (FilmDiffusion, in units of the radius of the target's sphere squared per
# time) so that the far parts are not stretched to black. No gravity: a
# film tens of micrometres thick drains as h^3, and any gravity that shows
# on the final film would pour the young seed's film to its bottom point
# within a frame.
FILM_THICKNESS_AT_TARGET = 500.0  # nm, the mean once the bubble fills the target
FILM_DIFFUSION_PER_RADIUS2 = 0.01
# The soap-film look: FilmColor as the colour (no colour map), a
# translucent film with a strong, tight highlight.
FILM_OPACITY = 0.45
FILM_SPECULAR = 1.0
FILM_SPECULAR_POWER = 100.0
# Connected bubbles: opaque enough for each bubble's colour, clear enough
# for the walls inside.
FOAM_OPACITY = 0.5
# The camera's distance as a multiple of the target's bounding sphere (over
# sin of half the view angle): 0.82 lets a compact target's sphere overfill
# the view a little; a word is long and thin, and at 0.82 its end letters
# leave the picture in the 3/4 view.
WORD_FIT = 0.95


def film_lut(target_volume):
    """The Curvature colour map scaled to the target's size."""
    radius = (3.0 * target_volume / (4.0 * math.pi)) ** (1.0 / 3.0) if target_volume > 0 else 1.0
    h = 2.0 / radius
    lut = simple.GetColorTransferFunction("Curvature")
    lut.RGBPoints = [c for f, rgb in FILM_PALETTE for c in (f * h,) + rgb]
    lut.AutomaticRescaleRangeMode = "Never"
    lut.RescaleTransferFunction(FILM_PALETTE[0][0] * h, FILM_PALETTE[-1][0] * h)
    return lut


def camera_3d(view, bounds, fit=0.82):
    """A perspective camera from VIEW_DIRECTION that fits the sphere about
    `bounds` (the target surface's) with a small margin."""
    c = [0.5 * (bounds[2 * i] + bounds[2 * i + 1]) for i in range(3)]
    r = 0.5 * math.sqrt(sum((bounds[2 * i + 1] - bounds[2 * i]) ** 2 for i in range(3)))
    n = math.sqrt(sum(d * d for d in VIEW_DIRECTION))
    dist = fit * r / math.sin(math.radians(0.5 * VIEW_ANGLE))
    view.CameraFocalPoint = c
    view.CameraPosition = [c[i] + dist * VIEW_DIRECTION[i] / n for i in range(3)]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.CameraViewAngle = VIEW_ANGLE
    view.CameraParallelProjection = 0
    view.CenterOfRotation = c


def make_view_3d(p, size, target_volume, foam_bubbles=0, fit=0.82):
    """The bubble (the preset's look; with foam_bubbles > 0 the foam's
    bubbles in their BubbleId colours) inside the target's surface (its
    TargetMask contour at 0.5, light gray, translucent) on a dark background."""
    view = demo.bare_view(size, BACKGROUND)

    surface = simple.Contour(Input=p.reader, ContourBy=["POINTS", "TargetMask"], Isosurfaces=[0.5],
                             ComputeScalars=0)
    target = simple.Show(surface, view)
    target.Representation = "Surface"
    target.ColorArrayName = ["POINTS", ""]  # (no scalars: ComputeScalars off)
    target.AmbientColor = TARGET_GRAY
    target.DiffuseColor = TARGET_GRAY
    target.Opacity = TARGET_OPACITY

    bubble = simple.Show(p.flow, view)
    bubble.Representation = "Surface"
    if foam_bubbles and p.flow.SimulateFilm:
        # Connected bubbles with their soap film: the preset's colour,
        # translucent so the inner walls show.
        simple.ColorBy(bubble, ("POINTS", "FilmColor"))
        bubble.MapScalars = 0
        bubble.Opacity = FOAM_OPACITY
        bubble.Specular = FILM_SPECULAR
        bubble.SpecularPower = FILM_SPECULAR_POWER
    elif foam_bubbles:
        # Connected bubbles: one colour each, translucent so the inner walls show.
        bf.colour_by_bubble(bubble, foam_bubbles)
        bubble.Opacity = FOAM_OPACITY
        bubble.Specular = FILM_SPECULAR
        bubble.SpecularPower = FILM_SPECULAR_POWER
    elif p.flow.SimulateFilm:
        simple.ColorBy(bubble, ("POINTS", "FilmColor"))
        bubble.MapScalars = 0  # the RGB as it is: the interference colour
        bubble.Opacity = FILM_OPACITY
        bubble.Specular = FILM_SPECULAR
        bubble.SpecularPower = FILM_SPECULAR_POWER
    else:
        simple.ColorBy(bubble, ("POINTS", "Curvature"))
        film_lut(target_volume)
        bubble.Opacity = 0.6
        bubble.Specular = 0.8
        bubble.SpecularPower = 60.0
    bubble.SetScalarBarVisibility(view, False)
    bubble.Interpolation = "Gouraud"

    surface.UpdatePipeline()
    camera_3d(view, surface.GetDataInformation().GetBounds(), fit)
    return view


def triangle_area(poly):
    """The area of a triangle surface (0 for anything else)."""
    from vtkmodules.util import numpy_support as ns
    if not poly or not poly.GetNumberOfPoints() or not poly.GetPolys().GetNumberOfCells():
        return 0.0
    x = ns.vtk_to_numpy(poly.GetPoints().GetData()).astype(float)
    tri = ns.vtk_to_numpy(poly.GetPolys().GetConnectivityArray()).reshape(-1, 3)
    a, b, c = x[tri[:, 0]], x[tri[:, 1]], x[tri[:, 2]]
    return 0.5 * float(((((b - a)[:, [1, 2, 0]] * (c - a)[:, [2, 0, 1]]
                         - (b - a)[:, [2, 0, 1]] * (c - a)[:, [1, 2, 0]]) ** 2).sum(axis=1) ** 0.5).sum())


def soap_film(p, target_volume):
    """The demo's soap film on the pipeline's Bubble Flow (FILM_* above):
    SimulateFilm, an InitialThickness that is FILM_THICKNESS_AT_TARGET once
    the seed has grown to the target's area, FilmDiffusion scaled to the
    target's size."""
    radius = (3.0 * target_volume / (4.0 * math.pi)) ** (1.0 / 3.0) if target_volume > 0 else 1.0
    p.flow.SimulateFilm = 1
    p.flow.FilmDiffusion = FILM_DIFFUSION_PER_RADIUS2 * radius * radius
    # The seed grows into the target and its film thins by the area it
    # gains: start it thick enough to be FILM_THICKNESS_AT_TARGET on average
    # once the bubble has the target's area.
    seed_area = triangle_area(bf.fetch(p.seed))
    surface = simple.Contour(Input=p.reader, ContourBy=["POINTS", "TargetMask"], Isosurfaces=[0.5],
                             ComputeScalars=0)
    target_area = triangle_area(bf.fetch(surface))
    simple.Delete(surface)
    if seed_area > 0 and target_area > 0:
        p.flow.InitialThickness = min(FILM_THICKNESS_AT_TARGET * target_area / seed_area, 1e5)


def film_value(poly, name):
    """A one-value field data array of a Bubble Flow output (NaN if none)."""
    a = poly.GetFieldData().GetArray(name)
    return a.GetValue(0) if a else float("nan")


def surface_state(poly):
    """(vertices, Volume, TargetVolume, volume centroid) of a Bubble Flow
    surface output."""
    fd = poly.GetFieldData()
    value = lambda name: fd.GetArray(name).GetValue(0) if fd.GetArray(name) else float("nan")
    n = poly.GetNumberOfPoints()
    centroid = (float("nan"),) * 3
    if n and poly.GetPolys().GetNumberOfCells():
        c, volume = bf.surface_centroid(poly)
        centroid = c if volume != 0 else centroid
    return n, value("Volume"), value("TargetVolume"), centroid


def bubble_volumes(poly):
    """[(volume, target volume)] per bubble of a Bubble Flow output (its
    field data Volume and TargetVolume)."""
    fd = poly.GetFieldData()
    v, t = fd.GetArray("Volume"), fd.GetArray("TargetVolume")
    if v is None or t is None:
        return []
    return [(v.GetValue(b), t.GetValue(b)) for b in range(min(v.GetNumberOfTuples(), t.GetNumberOfTuples()))]


def worst_volume_error(pairs):
    """The largest relative volume error over the bubbles."""
    return max(abs(v - t) / abs(t) for v, t in pairs) if pairs else float("nan")


def field_geometry(field):
    """The driver field's voxel edge (world units; cubic voxels), its
    dimensions and TargetVolume."""
    img = servermanager.Fetch(field)
    volume = img.GetFieldData().GetArray("TargetVolume")
    return img.GetSpacing()[0], img.GetDimensions(), volume.GetValue(0) if volume else 0.0


def shape_result(m):
    """Bubble Shape Metrics' 3D row (lengths already in voxels) as
    metrics.json entries, and the goals met."""
    get = lambda name: m.get(name, float("nan"))
    r = {"iou": get("IoU"),
         "hausdorff_vox": get("HausdorffDistance"),
         "mean_distance_vox": get("MeanDistance"),
         "volume_error": get("VolumeError"),
         "max_corner_gap_vox": get("MaxCornerGap")}
    met = {"iou": bool(r["iou"] >= GOALS_3D["iou"]),
           "hausdorff_vox": bool(r["hausdorff_vox"] <= GOALS_3D["hausdorff_vox"]),
           "volume_error": bool(r["volume_error"] <= GOALS_3D["volume_error"])}
    return r, met


def write_surface(poly, out, k, t, pvd):
    """Frame k's surface as bubble/bubble_0_K.vtp (the names ParaView's PVD
    writer gives), written while the frame is at hand: saving the series
    afterwards would compute every frame a second time."""
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter
    folder = os.path.join(out, "bubble")
    os.makedirs(folder, exist_ok=True)
    name = "bubble_0_%d.vtp" % k
    w = vtkXMLPolyDataWriter()
    w.SetFileName(os.path.join(folder, name))
    w.SetInputData(poly)
    w.SetDataModeToBinary()  # inline base64 (bf.XML_WRITE_OPTIONS: appended data breaks reading)
    w.SetCompressorTypeToZLib()
    if not w.Write():
        raise RuntimeError("could not write %s" % w.GetFileName())
    pvd.append((t, "bubble/" + name))


def write_pvd(path, entries):
    """The PVD collection of the surfaces written by write_surface."""
    with open(path, "w") as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="1.0" '
                'byte_order="LittleEndian" header_type="UInt64">\n  <Collection>\n')
        for t, name in entries:
            f.write('    <DataSet timestep="%.17g" part="0" file="%s"/>\n' % (t, name))
        f.write("  </Collection>\n</VTKFile>\n")


def write_outputs(view, out, size, nframes):
    """final.png and bubble.avi from the frames already drawn."""
    t0 = time.time()
    simple.SaveScreenshot(os.path.join(out, "final.png"), view, ImageResolution=[size, size])
    movie = demo.write_animation(out, nframes)
    if movie:
        bf.log("wrote final.png and bubble.avi in %.1f s" % (time.time() - t0))
    return movie


def fail(message):
    sys.stderr.write("demo: %s\n" % message)
    return 2


def build(args):
    """The 3D pipeline for args.target, or (None, message)."""
    ext = os.path.splitext(args.target)[1].lower() if args.target else ""
    if ext in bf.MESH_EXTENSIONS and not hasattr(simple, "SurfaceToTargetVolume"):
        bf.load_plugin()
        if not hasattr(simple, "SurfaceToTargetVolume"):
            return None, ("this build of the plugin has no Surface To Target Volume, needed for "
                          "the mesh '%s': rebuild it (./scripts/test)" % args.target)
    try:
        if getattr(args, "text", None):
            return bf.build_text_pipeline_3d(args.text, preset=args.preset), None
        if getattr(args, "foam", None):
            return bf.build_foam_pipeline_3d(args.target, args.foam, preset=args.preset), None
        return bf.build_pipeline_3d(args.target, preset=args.preset), None
    except RuntimeError as e:
        return None, str(e)


def check_inputs(args, p):
    """None when the target volume, its field and the seed are fine."""
    if getattr(args, "text", None) is not None:
        p.seed.UpdatePipeline()
        if p.seed.GetDataInformation().GetNumberOfPoints() == 0:
            return "Text Target or Foam Seed could not make the 3D word '%s' (see the error above)" % args.text
        return None
    what = os.path.basename(args.target)
    p.reader.UpdatePipeline()
    if p.reader.GetDataInformation().GetNumberOfPoints() == 0:
        return "could not read '%s' as a 3D target (see the error above)" % args.target
    ext = p.reader.GetDataInformation().GetExtent()
    if ext[5] - ext[4] < 1:
        return ("'%s' is a 2D image (one z slice): --3d needs a volume; run ./scripts/demo "
                "without --3d on a 2D target image" % args.target)
    if p.reader.PointData.GetArray("TargetMask") is None:
        return ("'%s' has no TargetMask point array: give a volume with TargetMask (1 inside, "
                "0 outside; see Data/Targets3D/README.md)" % args.target)
    for proxy, problem in ((p.field, "no driver field for %s" % what),
                           (p.seed, "no seed bubble for %s" % what)):
        proxy.UpdatePipeline()
        if proxy.GetDataInformation().GetNumberOfPoints() == 0:
            return "%s (see the error above)" % problem
    return None


def check_mesh(path):
    """None when the mesh file reads, else one line saying what is wrong
    (Target Mesh Reader's check, before any pipeline is built)."""
    bf.load_plugin()
    if not hasattr(simple, "TargetMeshReader"):
        return ("this build of the plugin has no Target Mesh Reader, needed for the mesh '%s': "
                "rebuild it (./scripts/test)" % path)
    return bf.check_mesh(path)


def run_3d(args):
    """--3d [TARGET]: one 3D bubble seeded inside a 3D target; with --foam N,
    N connected bubbles filling it."""
    word = getattr(args, "text", None)
    foam = getattr(args, "foam", None) or (word is not None)
    problem = None if word is not None else bf.check_target_3d(args.target)
    if problem:
        return fail(problem)
    if word is None and os.path.splitext(args.target)[1].lower() in bf.MESH_EXTENSIONS:
        problem = check_mesh(args.target)
        if problem:
            # A bad mesh (issue 21): one line, status 2, nothing built.
            sys.stderr.write("[bubbleflow] error: %s\n" % problem)
            return 2
    start = time.time()
    p, problem = build(args)
    if problem:
        return fail(problem)
    problem = check_inputs(args, p)
    if problem:
        return fail(problem)
    out = demo.prepare_out(os.path.abspath(args.out))
    times = p.times
    voxel, dims, target_volume = field_geometry(p.field)
    bf.log("3D target %s (%d x %d x %d voxels of %g), %d frames to t = %g"
           % ("'%s'" % word if word is not None else os.path.basename(args.target), dims[0], dims[1], dims[2],
              voxel, len(times), times[-1]))
    simple.SaveData(os.path.join(out, "field.vti"), proxy=p.field, **bf.XML_WRITE_OPTIONS)

    bubbles = len(bubble_volumes(bf.fetch(p.seed))) if foam else 0
    if word is not None:
        bf.log("the word '%s' extruded %d voxels deep: %d connected bubbles (one per letter, three "
               "around each counter), each letter started at %g of its size"
               % (word, bf.TEXT_3D["Depth"], bubbles, bf.FOAM_SEED_SCALE_3D))
    elif foam:
        bf.log("%d connected bubbles (Foam Seed On Target, asked for %d), started at %g of the size"
               % (bubbles, foam, bf.FOAM_SEED_SCALE_3D))
    soap_film(p, target_volume)
    view = make_view_3d(p, [args.size, args.size], target_volume, bubbles,
                        WORD_FIT if word is not None else 0.82)
    track = {"time": [], "vertices": [], "volume_error": []}
    pvd = []
    centroids = []
    liquid = []
    last = None
    every = max(1, len(times) // 10)
    for k, t in enumerate(times):
        view.ViewTime = t
        p.flow.UpdatePipeline(t)
        simple.SaveScreenshot(os.path.join(out, "frames", "frame_%04d.png" % k), view,
                              ImageResolution=[args.size, args.size])
        poly = bf.fetch(p.flow, t)
        n, volume, target_volume, centroid = surface_state(poly)
        pairs = bubble_volumes(poly) if foam else [(volume, target_volume)]
        if n == 0:
            sys.stderr.write("demo: the simulation stopped at t = %g (see the error above)\n" % t)
            return 1
        write_surface(poly, out, k, t, pvd)
        os.makedirs(os.path.join(out, "mesh"), exist_ok=True)
        film_export.write_ply(poly, os.path.join(out, "mesh", "bubble_%04d.ply" % k))
        liquid.append(film_value(poly, "LiquidVolume"))
        last = poly
        track["time"].append(t)
        track["vertices"].append(n)
        track["volume_error"].append(worst_volume_error(pairs))
        centroids.append(centroid)
        if k % every == 0 or k == len(times) - 1:
            bf.log("frame %d/%d  t = %.2f  %d vertices  volume error %.1e  %.1f s"
                   % (k, len(times) - 1, t, n, track["volume_error"][-1], time.time() - start))
    write_pvd(os.path.join(out, "bubble.pvd"), pvd)
    film_export.write_gltf(last, os.path.join(out, "final.gltf"))
    film = last.GetPointData().GetArray("FilmThickness")
    thickness = film.GetRange() if film is not None else None
    movie = write_outputs(view, out, args.size, len(times))

    probe = simple.BubbleShapeMetrics(Input=p.flow, Target=p.field)
    row = demo.metrics_row(probe, times[-1])
    # the solver's own volume (exact for the facets) when the table has none
    row.setdefault("VolumeError", track["volume_error"][-1])
    result, met = shape_result(row)
    simple.Delete(probe)
    metrics = {
        "mode": "3d-text" if word is not None else ("3d-foam" if foam else "3d"),
        "target": word if word is not None else os.path.abspath(args.target),
        "preset": args.preset,
        "voxels": list(dims),
        "voxel_size": voxel,
        "target_volume": target_volume,
        "frames": len(times),
        "simulated_time": times[-1],
        "vertices": track["vertices"][-1],
        "goals": {"iou_min": GOALS_3D["iou"], "hausdorff_vox_max": GOALS_3D["hausdorff_vox"],
                  "volume_error_max": GOALS_3D["volume_error"]},
        "goals_met": met,
        "all_goals_met": all(met.values()),
        "jitter_vox_per_time": bf.jitter(centroids, times) / voxel,
        "track": track,
        "wall_time_s": time.time() - start,
        "animation": movie,
    }
    if foam:
        pairs = bubble_volumes(last)
        metrics.update({
            "requested_bubbles": None if word is not None else foam, "bubble_count": len(pairs),
            "seed_scale": bf.FOAM_SEED_SCALE_3D,
            "worst_bubble_volume_error": worst_volume_error(pairs),
            "bubbles": [{"id": b, "volume": v, "target_volume": t, "volume_error": abs(v - t) / abs(t)}
                        for b, (v, t) in enumerate(pairs)],
            "exports": {"ply_frames": len(times), "gltf": "final.gltf", "film": thickness is not None}})
    if thickness is not None:
        metrics["film"] = {"initial_thickness_nm": p.flow.InitialThickness, "diffusion": p.flow.FilmDiffusion,
                           "thickness_nm_min": thickness[0],
                           "thickness_nm_max": thickness[1],
                           "liquid_relative_change_max": max(abs(v / liquid[0] - 1.0) for v in liquid),
                           "ply_frames": len(liquid), "gltf": "final.gltf"}
    metrics.update(result)
    bf.write_json(os.path.join(out, "metrics.json"), metrics)
    if foam:
        bf.log("%d bubbles, worst bubble volume error %.1e; wrote final.gltf and mesh/bubble_NNNN.ply"
               % (len(pairs), metrics["worst_bubble_volume_error"]))
    if thickness is not None:
        bf.log("film %.0f to %.0f nm, liquid kept to %.1e; wrote final.gltf and mesh/bubble_NNNN.ply"
               % (thickness[0], thickness[1], metrics["film"]["liquid_relative_change_max"]))
    bf.log("done in %.1f s: IoU %.4f, Hausdorff %.2f vox, mean distance %.2f vox, volume error "
           "%.1e, %d vertices: %s -> %s"
           % (metrics["wall_time_s"], result["iou"], result["hausdorff_vox"],
              result["mean_distance_vox"], result["volume_error"], metrics["vertices"],
              demo.goal_words(metrics), out))
    return 0
