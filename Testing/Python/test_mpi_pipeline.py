"""pvbatch on 1, 2 or 3 ranks: the full pipeline gives the one-rank field and
final loop. Writes a summary JSON; compares it with the reference when one
is given and exists (the 1-rank run writes it)."""
import argparse
import json
import os
import sys

import bubbleflow_pipeline as bf
from paraview import servermanager

ap = argparse.ArgumentParser()
ap.add_argument("--out", required=True)
ap.add_argument("--reference")
args = ap.parse_args()

bf.load_plugin()
target = os.path.join(bf.ROOT, "Data", "Targets", "crescent.png")
p = bf.build_pipeline(target, flow_overrides={"NumberOfFrames": 30})

ranks = servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
p.field.UpdatePipeline()
# Each rank's piece of the field, placed into the whole image by its extent:
# the assembled field must equal the one-rank field value for value.
whole = [None] * (256 * 256)
whole_phi = [None] * (256 * 256)
for r in range(ranks):
    piece = servermanager.Fetch(p.field, r) if ranks > 1 else servermanager.Fetch(p.field)
    if piece is None or piece.GetNumberOfPoints() == 0:
        continue
    ext = piece.GetExtent()
    rho = piece.GetPointData().GetArray("DriverField")
    phi = piece.GetPointData().GetArray("SignedDistance")
    nx = ext[1] - ext[0] + 1
    for k in range(piece.GetNumberOfPoints()):
        i, j = ext[0] + k % nx, ext[2] + k // nx
        whole[j * 256 + i] = rho.GetValue(k)
        whole_phi[j * 256 + i] = phi.GetValue(k)
summary = {
    "ranks": ranks,
    "field_points": sum(1 for v in whole if v is not None),
    "field": whole,
    "phi": whole_phi,
}
t = p.times[-1]
poly = bf.fetch(p.flow, t)
loops = bf.loops_of(poly)
summary["loops"] = len(loops)
summary["final_loop"] = [list(q) for q in loops[0]] if loops else []

os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
with open(args.out, "w") as f:
    json.dump(summary, f)
print("ranks %d: %d loop(s), %d points" % (ranks, len(loops), len(summary["final_loop"])))

ok = len(loops) == 1 and summary["field_points"] == 256 * 256
if args.reference and os.path.abspath(args.reference) != os.path.abspath(args.out):
    with open(args.reference) as f:
        ref = json.load(f)
    if ref["field"] != summary["field"] or ref["phi"] != summary["phi"]:
        print("FAIL: the field differs from the one-rank field")
        ok = False
    if ref["final_loop"] != summary["final_loop"]:
        print("FAIL: the final loop differs from the one-rank loop (%d vs %d points)"
              % (len(summary["final_loop"]), len(ref["final_loop"])))
        ok = False
# Under mpiexec, ending the script normally lets pvbatch finalize MPI; an
# explicit sys.exit(0) would make mpiexec report an abnormal termination.
if not ok:
    sys.exit(1)
print("same field and final loop as one rank" if args.reference else "reference written")
