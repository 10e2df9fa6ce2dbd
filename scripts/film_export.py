"""@file film_export.py
@brief Bubble Flow surfaces for renderers (issue 22): a glTF of one frame
with its film colours, and a PLY per frame with colours and thickness.

- glTF (write_gltf): VTK's vtkGLTFWriter, the surface as the one mesh of
  one node, its FilmColor as the vertex colour COLOR_0. VTK 9.2 writes an
  unsigned-byte COLOR_0 without the "normalized": true the glTF 2.0 spec
  requires of it (and vtkGLTFReader then reads no colours at all), so the
  flag is added to the file afterwards.
- PLY (write_ply): binary little-endian, written here because vtkPLYWriter
  writes colours but no other point array. Per vertex: x y z (float32),
  red green blue (uchar, the film colour), film_thickness (float32, nm);
  triangles as a uchar-counted int32 list. Blender's and Houdini's PLY
  importers read the positions, faces and colours (Blender: a colour
  attribute "Col"); the thickness is an extra vertex property for a
  renderer's shader. PLY over OBJ: one self-describing binary file per
  frame, colours per vertex without a sidecar, about a third of an OBJ's
  size.
"""
import json

from vtkmodules.util import numpy_support
import numpy as np


def _points(poly):
    return numpy_support.vtk_to_numpy(poly.GetPoints().GetData()).astype(np.float32)


def _triangles(poly):
    polys = poly.GetPolys()
    conn = numpy_support.vtk_to_numpy(polys.GetConnectivityArray()).astype(np.int64)
    offsets = numpy_support.vtk_to_numpy(polys.GetOffsetsArray()).astype(np.int64)
    if len(offsets) > 1 and np.any(np.diff(offsets) != 3):
        raise ValueError("the surface has polygons that are not triangles")
    return conn.reshape(-1, 3).astype(np.int32)


def _colors(poly, name="FilmColor"):
    a = poly.GetPointData().GetArray(name)
    if a is None or a.GetNumberOfComponents() != 3 or a.GetDataType() != 3:  # VTK_UNSIGNED_CHAR
        return None
    return numpy_support.vtk_to_numpy(a).astype(np.uint8)


def write_ply(poly, path):
    """One frame as binary PLY (see the file comment); the colour and the
    thickness only when the surface has FilmColor and FilmThickness."""
    xyz = _points(poly)
    tri = _triangles(poly)
    rgb = _colors(poly)
    h = poly.GetPointData().GetArray("FilmThickness")
    h = numpy_support.vtk_to_numpy(h).astype(np.float32) if h is not None else None
    n = len(xyz)
    fields = [("x", "<f4"), ("y", "<f4"), ("z", "<f4")]
    header = ["ply", "format binary_little_endian 1.0",
              "comment BubbleFlow surface: film colour (sRGB) and film_thickness (nm)",
              "element vertex %d" % n, "property float x", "property float y", "property float z"]
    if rgb is not None:
        fields += [("red", "u1"), ("green", "u1"), ("blue", "u1")]
        header += ["property uchar red", "property uchar green", "property uchar blue"]
    if h is not None:
        fields += [("film_thickness", "<f4")]
        header += ["property float film_thickness"]
    header += ["element face %d" % len(tri), "property list uchar int vertex_indices", "end_header"]
    vertices = np.empty(n, dtype=fields)
    vertices["x"], vertices["y"], vertices["z"] = xyz[:, 0], xyz[:, 1], xyz[:, 2]
    if rgb is not None:
        vertices["red"], vertices["green"], vertices["blue"] = rgb[:, 0], rgb[:, 1], rgb[:, 2]
    if h is not None:
        vertices["film_thickness"] = h
    faces = np.empty(len(tri), dtype=[("count", "u1"), ("v", "<i4", (3,))])
    faces["count"] = 3
    faces["v"] = tri
    with open(path, "wb") as f:
        f.write(("\n".join(header) + "\n").encode("ascii"))
        f.write(vertices.tobytes())
        f.write(faces.tobytes())


def write_gltf(poly, path):
    """One frame as a glTF 2.0 file (data inline), colours from FilmColor
    when the surface has it."""
    from vtkmodules.vtkCommonDataModel import vtkMultiBlockDataSet, vtkPolyData
    from vtkmodules.vtkIOGeometry import vtkGLTFWriter
    surface = vtkPolyData()
    surface.ShallowCopy(poly)
    colored = _colors(poly) is not None
    if colored:
        surface.GetPointData().SetActiveScalars("FilmColor")
    # vtkGLTFWriter reads a scene: blocks (renderers) of blocks (actors).
    actor = vtkMultiBlockDataSet()
    actor.SetNumberOfBlocks(1)
    actor.SetBlock(0, surface)
    scene = vtkMultiBlockDataSet()
    scene.SetNumberOfBlocks(1)
    scene.SetBlock(0, actor)
    w = vtkGLTFWriter()
    w.SetInputData(scene)
    w.SetFileName(path)
    w.SetInlineData(True)
    w.SetSaveNormal(True)
    w.SetSaveActivePointColor(colored)
    w.Write()
    with open(path) as f:
        doc = json.load(f)
    for mesh in doc.get("meshes", []):
        for prim in mesh.get("primitives", []):
            k = prim.get("attributes", {}).get("COLOR_0")
            if k is not None and doc["accessors"][k].get("componentType") in (5121, 5123):
                doc["accessors"][k]["normalized"] = True
    with open(path, "w") as f:
        json.dump(doc, f)
