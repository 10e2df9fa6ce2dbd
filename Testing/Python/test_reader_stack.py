"""pvpython: Target Image Reader's ReadAsImageStack, as ParaView's own image
readers (its proxy is ParaView's vtkImageFileSeriesReader, which hands the
file list to vtkTargetImageReader when the option is on):

- on: three PNG slices are one volume (w x h x 3, spacing PixelSize in z,
  each slice's mask where it belongs, TargetVolume, no TargetArea, no time
  steps), and Image To Driver Field turns it into a 3D field (DriverGradient
  with 3 components, TargetVolume, TargetGenus);
- off (default): the same list is a series in time, 2D per time, unchanged;
- toggling back and forth gives each behaviour again;
- slices of different sizes: an error naming both sizes, no output, no crash.
"""
import os
import shutil
import sys

import numpy as np
import bubbleflow_pipeline as bf
from paraview import simple
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.util.vtkConstants import VTK_STRING
from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkIOImage import vtkPNGWriter

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)
    return cond


W, H, PIXEL = 20, 12, 0.5
tmp = os.path.join(os.environ.get("BUBBLEFLOW_TEST_TEMP_DIR", "/tmp"), "reader_stack")
shutil.rmtree(tmp, ignore_errors=True)
os.makedirs(tmp)
bf.load_plugin()


def dark(k, w=W, h=H):
    """Slice k's inside pixels (VTK order, row 0 = bottom): a growing square."""
    m = np.zeros((h, w), dtype=bool)
    m[2:2 + 3 * (k + 1), 2:2 + 3 * (k + 1)] = True
    return m


def write_slice(k, w=W, h=H):
    img = vtkImageData()
    img.SetDimensions(w, h, 1)
    values = np.where(dark(k, w, h), 0, 255).astype(np.uint8).ravel()
    img.GetPointData().SetScalars(numpy_to_vtk(values, deep=1))
    path = os.path.join(tmp, "slice_%dx%d_%03d.png" % (w, h, k))
    writer = vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputData(img)
    writer.Write()
    return path


def output_of(proxy):
    proxy.UpdatePipeline()
    out = vtkImageData()
    out.ShallowCopy(proxy.GetClientSideObject().GetOutputDataObject(0))
    return out


files = [write_slice(k) for k in range(3)]
reader = simple.TargetImageReader(FileName=files, PixelSize=PIXEL, ReadAsImageStack=1)
vol = output_of(reader)
check(vol.GetDimensions() == (W, H, 3), "stack dimensions %s" % (vol.GetDimensions(),))
check(vol.GetSpacing() == (PIXEL, PIXEL, PIXEL), "stack spacing %s" % (vol.GetSpacing(),))
check(len(reader.TimestepValues) == 0, "a stack has no time steps: %s" % (reader.TimestepValues,))
mask = vtk_to_numpy(vol.GetPointData().GetArray("TargetMask")).reshape(3, H, W)
for k in range(3):
    check(np.array_equal(mask[k] == 1, dark(k)), "slice %d mask" % k)
volume = vol.GetFieldData().GetArray("TargetVolume")
inside = sum(int(dark(k).sum()) for k in range(3))
check(volume is not None and abs(volume.GetValue(0) - inside * PIXEL ** 3) < 1e-12,
      "TargetVolume %s vs %s" % (volume and volume.GetValue(0), inside * PIXEL ** 3))
check(vol.GetFieldData().GetArray("TargetArea") is None, "no TargetArea in a stack")

field = simple.ImageToDriverField(Input=reader, BandWidth=1.0, BlurSigma=0.5)
f = output_of(field)
g = f.GetPointData().GetArray("DriverGradient")
check(g is not None and g.GetNumberOfComponents() == 3 and g.GetNumberOfTuples() == W * H * 3,
      "3D DriverGradient")
check(f.GetFieldData().GetArray("TargetVolume") is not None, "field TargetVolume")
genus = f.GetFieldData().GetArray("TargetGenus")
check(genus is not None and genus.GetValue(0) == 0, "TargetGenus 0 of a stepped pyramid")
simple.Delete(field)

# Off: the same list is a time series of 2D images, as before.
reader.ReadAsImageStack = 0
reader.UpdatePipelineInformation()
series = output_of(reader)
check(series.GetDimensions() == (W, H, 1), "off: 2D per time %s" % (series.GetDimensions(),))
check(list(reader.TimestepValues) == [0.0, 1.0, 2.0], "off: times %s" % (reader.TimestepValues,))
check(series.GetFieldData().GetArray("TargetArea") is not None, "off: TargetArea")
reader.ReadAsImageStack = 1
reader.UpdatePipelineInformation()
check(len(reader.TimestepValues) == 0, "on again: no times %s" % (reader.TimestepValues,))
again = output_of(reader)
check(again.GetDimensions() == (W, H, 3), "on again: %s" % (again.GetDimensions(),))
simple.Delete(reader)

# Slices of different sizes: a clear error, no output.
odd = write_slice(1, W + 2, H)
bad = simple.TargetImageReader(FileName=[files[0], odd, files[2]])


class Errors(object):
    """ErrorEvent observer on the vtkTargetImageReader inside the proxy."""

    def __init__(self, proxy):
        self.messages = []
        proxy.GetClientSideObject().GetReader().AddObserver(vtkCommand.ErrorEvent, self.on_error)

    @calldata_type(VTK_STRING)
    def on_error(self, obj, event, message):
        self.messages.append(str(message))


catch = Errors(bad)
bad.ReadAsImageStack = 1
out = output_of(bad)
check(out.GetNumberOfPoints() == 0, "mismatched stack gives no output")
check(any("must share their size" in m and "%dx%d" % (W, H) in m and "%dx%d" % (W + 2, H) in m
          for m in catch.messages), "mismatch message: %s" % catch.messages)

if failures:
    print("%d failure(s)" % len(failures))
    sys.exit(1)
print("reader stack: all checks passed")
