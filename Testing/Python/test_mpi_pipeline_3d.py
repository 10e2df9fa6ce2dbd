"""pvbatch on 1 or 2 ranks with a 3D target: the pipeline gives the one-rank
3D driver field and bubble surface. Writes a summary JSON; compares it with
the reference when one is given and differs from --out (the 1-rank run
writes it).

The target is the shipped jack (concave edges, thin arms), run to t = 5
(the seed is growing into the arms). The comparison is exact, bit for bit
(the surface's points through JSON's round-trip repr of each double, the
field through a digest of its float32 bytes): every rank computes the
field from the whole volume and runs the solver on the same whole field,
and Fetch gathers the surface rank 0 computed, so no reduction order
depends on the rank count. A tolerance would only hide a rank working
on a partial volume.
"""
import argparse
import hashlib
import json
import os
import sys

import numpy

import bubbleflow_pipeline as bf
from paraview import servermanager
from vtkmodules.util.numpy_support import vtk_to_numpy

END_TIME = 5.0
# inside voxels of jack.vti (Data/Targets3D/README.md), voxel volume 1
JACK_VOXELS = 47104

ap = argparse.ArgumentParser()
ap.add_argument("--out", required=True)
ap.add_argument("--reference")
args = ap.parse_args()

bf.load_plugin()
target = os.path.join(bf.ROOT, "Data", "Targets3D", "jack.vti")
p = bf.build_pipeline_3d(target, flow_overrides={"NumberOfFrames": int(END_TIME)})

ranks = servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()

# Each rank's piece of the field, placed into the whole volume by its
# extent: the assembled field must equal the one-rank field value for value
# (a digest of the float32 bytes), and every piece must carry the whole
# target's TargetVolume (a field computed from its piece alone gets the
# piece's share and a wrong signed distance near the cut).
p.field.UpdatePipeline()
dims = (96, 96, 96)
arrays = {name: numpy.full(dims[::-1], numpy.nan, dtype=numpy.float32)
          for name in ("DriverField", "SignedDistance")}
volumes = []
for r in range(ranks):
    piece = servermanager.Fetch(p.field, r) if ranks > 1 else servermanager.Fetch(p.field)
    if piece is None or piece.GetNumberOfPoints() == 0:
        continue
    e = piece.GetExtent()
    shape = (e[5] - e[4] + 1, e[3] - e[2] + 1, e[1] - e[0] + 1)
    for name, whole in arrays.items():
        values = vtk_to_numpy(piece.GetPointData().GetArray(name)).reshape(shape)
        whole[e[4]:e[5] + 1, e[2]:e[3] + 1, e[0]:e[1] + 1] = values
    volumes.append(piece.GetFieldData().GetArray("TargetVolume").GetValue(0))
summary = {
    "ranks": ranks,
    "field_points": int(numpy.count_nonzero(~numpy.isnan(arrays["DriverField"]))),
    "field_digest": {name: hashlib.sha256(a.tobytes()).hexdigest() for name, a in arrays.items()},
    "piece_target_volumes": volumes,
}

t = p.times[-1]
surface = bf.fetch(p.flow, t)
fd = surface.GetFieldData()
summary["time"] = fd.GetArray("SimulationTime").GetValue(0)
summary["volume"] = fd.GetArray("Volume").GetValue(0)
summary["points"] = [list(surface.GetPoint(i)) for i in range(surface.GetNumberOfPoints())]
polys = surface.GetPolys()
summary["triangles"] = polys.GetNumberOfCells()

os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
with open(args.out, "w") as f:
    json.dump(summary, f)
print("ranks %d: t = %g, %d points, %d triangles, volume %.10g; field pieces' TargetVolume %s"
      % (ranks, summary["time"], len(summary["points"]), summary["triangles"], summary["volume"],
         summary["piece_target_volumes"]))

ok = True
if summary["field_points"] != 96 ** 3:
    print("FAIL: the ranks' field pieces cover %d of the 96^3 voxels" % summary["field_points"])
    ok = False
if any(v != JACK_VOXELS for v in volumes):
    print("FAIL: a field piece's TargetVolume is not the jack's %d voxels: %s" % (JACK_VOXELS, volumes))
    ok = False
if abs(summary["time"] - END_TIME) > 1e-9 or summary["triangles"] == 0:
    print("FAIL: no surface at t = %g (got t = %g, %d triangles)"
          % (END_TIME, summary["time"], summary["triangles"]))
    ok = False
if args.reference and os.path.abspath(args.reference) != os.path.abspath(args.out):
    with open(args.reference) as f:
        ref = json.load(f)
    for key in ("field_points", "field_digest", "time", "volume", "triangles"):
        if ref[key] != summary[key]:
            print("FAIL: %s differs from one rank: %r vs %r" % (key, summary[key], ref[key]))
            ok = False
    if ref["points"] != summary["points"]:
        n = min(len(ref["points"]), len(summary["points"]))
        worst = max([max(abs(a - b) for a, b in zip(ref["points"][i], summary["points"][i]))
                     for i in range(n)] or [float("nan")])
        print("FAIL: the surface differs from the one-rank surface (%d vs %d points, "
              "largest coordinate difference %.3g over the first %d)"
              % (len(summary["points"]), len(ref["points"]), worst, n))
        ok = False
# Under mpiexec, ending the script normally lets pvbatch finalize MPI; an
# explicit sys.exit(0) would make mpiexec report an abnormal termination.
if not ok:
    sys.exit(1)
print("same 3D field and surface as one rank" if args.reference and
      os.path.abspath(args.reference) != os.path.abspath(args.out) else "reference written")
