"""pvpython: Target Image Reader reads file series as ParaView's own readers do
(its proxy wraps vtkTargetImageReader in ParaView's vtkFileSeriesReader):

- a list in FileName gives time steps 0, 1, 2 and at each time that file's
  own image (the same TargetMask and TargetArea as the file read alone), in
  any order of requests, a request between times getting the file at or
  before it;
- a single file publishes no time (no TIME_STEPS, no TIME_RANGE), so Bubble
  Flow's static-field behaviour is unchanged;
- a NAME.png.series JSON file with explicit times (0, 10, 25), names relative
  to it, gives those times and snaps requests (12 -> the file of time 10);
- File > Open: the reader factory offers the reader for .png and for
  NAME.png.series; numbered files are grouped by the server's directory
  listing the Open dialog uses (vtkPVFileInformation), and the reader's file
  name property is the repeatable FileName, so the dialog hands it the whole
  group (pqObjectBuilder::createReader passes every file of a group to a
  repeatable property, only the first to others);
- bad inputs: images of different sizes in one series are an error naming
  both files and sizes, with no output at that time and no crash, and the
  other time steps still read; a missing file in a series likewise.
"""
import json
import os
import shutil
import sys

import bubbleflow_pipeline as bf
from paraview import servermanager, simple
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.util.vtkConstants import VTK_STRING
from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as SDDP

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)
    return cond


TARGETS = os.path.join(bf.ROOT, "Data", "Targets")
NAMES = ("circle", "square", "star")
tmp = os.path.join(os.environ.get("BUBBLEFLOW_TEST_TEMP_DIR", "/tmp"), "reader_series")
shutil.rmtree(tmp, ignore_errors=True)
os.makedirs(tmp)

bf.load_plugin()


def output_at(proxy, t=None):
    """The reader's own output (builtin session) after an update at time t."""
    if t is None:
        proxy.UpdatePipeline()
    else:
        proxy.UpdatePipeline(t)
    out = vtkImageData()
    out.ShallowCopy(proxy.GetClientSideObject().GetOutputDataObject(0))
    return out


def area_of(img):
    a = img.GetFieldData().GetArray("TargetArea")
    return a.GetValue(0) if a is not None else None


def mask_of(img):
    a = img.GetPointData().GetArray("TargetMask")
    return vtk_to_numpy(a).copy() if a is not None else None


class Errors(object):
    """ErrorEvent observer on the vtkTargetImageReader inside the proxy."""

    def __init__(self, proxy):
        self.messages = []
        inner = proxy.GetClientSideObject().GetReader()
        inner.AddObserver(vtkCommand.ErrorEvent, self.on_error)

    @calldata_type(VTK_STRING)
    def on_error(self, obj, event, message):
        self.messages.append(str(message))


def readers_for(path):
    """(group, name) of every reader ParaView's File > Open offers for path."""
    rf = servermanager.vtkSMProxyManager.GetProxyManager().GetReaderFactory()
    session = servermanager.ActiveConnection.Session
    found = []
    if rf.CanReadFile(path, session):
        lst = rf.GetReaders(path, session)
        for i in range(0, lst.GetLength() - 2, 3):
            found.append((lst.GetString(i), lst.GetString(i + 1)))
    return found


# --- Each target alone: the reference images, and no time. ------------------
alone = {}
for name in NAMES:
    path = os.path.join(TARGETS, name + ".png")
    r = simple.TargetImageReader(FileName=path)  # exactly as scripts and states do
    r.UpdatePipelineInformation()
    check(len(r.TimestepValues) == 0, "%s alone publishes no time steps, got %s"
          % (name, list(r.TimestepValues)))
    info = r.GetClientSideObject().GetOutputInformation(0)
    check(not info.Has(SDDP.TIME_STEPS()) and not info.Has(SDDP.TIME_RANGE()),
          "%s alone: no TIME_STEPS and no TIME_RANGE in the pipeline" % name)
    img = output_at(r)
    check(img.GetDimensions() == (256, 256, 1), "%s is 256x256, got %s" % (name, img.GetDimensions()))
    alone[name] = (area_of(img), mask_of(img))
    check(alone[name][0] and alone[name][0] > 0, "%s has a TargetArea" % name)
    simple.Delete(r)
check(len(set(a for a, _ in alone.values())) == 3, "the three targets have three areas")

# Properties the reader had before series support, through the wrapper.
r = simple.TargetImageReader(FileName=os.path.join(TARGETS, "star.png"), PixelSize=0.5)
check(abs(area_of(output_at(r)) - alone["star"][0] * 0.25) < 1e-9, "PixelSize still scales TargetArea")
r.InvertMask = 1
check(abs(area_of(output_at(r)) - (256 * 256 - alone["star"][0]) * 0.25) < 1e-9,
      "InvertMask still inverts the mask")
check([p for p in ("PixelSize", "Threshold", "InvertMask", "MaximumPixels") if not r.GetProperty(p)] == [],
      "Threshold, InvertMask, PixelSize and MaximumPixels are exposed")
simple.Delete(r)

# --- A list in FileName: time steps 0, 1, 2, each time its own file. ---------
files = [os.path.join(TARGETS, n + ".png") for n in NAMES]
s = simple.TargetImageReader(FileName=files)
s.UpdatePipelineInformation()
check(list(s.TimestepValues) == [0.0, 1.0, 2.0],
      "FileName=[circle, square, star] gives TimestepValues 0, 1, 2, got %s" % list(s.TimestepValues))
keeper = simple.GetTimeKeeper()
check([0.0, 1.0, 2.0] == [t for t in keeper.TimestepValues if t in (0.0, 1.0, 2.0)],
      "the time keeper sees the series' times, got %s" % list(keeper.TimestepValues))
# Out of order, repeated, between and outside the times.
for t, name in ((2.0, "star"), (0.0, "circle"), (1.0, "square"), (2.0, "star"), (1.5, "square"),
                (0.99, "circle"), (-3.0, "circle"), (7.0, "star")):
    img = output_at(s, t)
    s.UpdatePropertyInformation()
    shown = s.GetProperty("FileNameInfo").GetElement(0)
    check(os.path.basename(shown) == name + ".png", "t=%g reads %s.png, FileNameInfo %s" % (t, name, shown))
    check(area_of(img) == alone[name][0], "t=%g: TargetArea %s is %s's alone (%s)"
          % (t, area_of(img), name, alone[name][0]))
    m = mask_of(img)
    check(m is not None and (m == alone[name][1]).all(), "t=%g: the TargetMask of %s.png" % (t, name))
simple.Delete(s)

# --- NAME.png.series: explicit times, names relative to the .series file. ----
for n in NAMES:
    shutil.copy(os.path.join(TARGETS, n + ".png"), os.path.join(tmp, n + ".png"))
series_path = os.path.join(tmp, "shapes.png.series")
with open(series_path, "w") as f:
    json.dump({"file-series-version": "1.0",
               "files": [{"name": "circle.png", "time": 0}, {"name": "square.png", "time": 10},
                         {"name": "star.png", "time": 25}]}, f)
offered = readers_for(series_path)
check(("sources", "TargetImageReader") in offered,
      "File > Open offers Target Image Reader for shapes.png.series (offered %s)" % offered)
check(("sources", "TargetImageReader") in readers_for(files[0]),
      "File > Open offers Target Image Reader for a .png")
j = simple.TargetImageReader(FileName=series_path)
j.UpdatePipelineInformation()
check(list(j.TimestepValues) == [0.0, 10.0, 25.0],
      "shapes.png.series gives TimestepValues 0, 10, 25, got %s" % list(j.TimestepValues))
for t, name in ((12.0, "square"), (0.0, "circle"), (25.0, "star"), (10.0, "square"), (24.9, "square"),
                (30.0, "star"), (-1.0, "circle")):
    img = output_at(j, t)
    check(area_of(img) == alone[name][0] and (mask_of(img) == alone[name][1]).all(),
          ".series: t=%g reads %s.png (TargetArea %s, expected %s)" % (t, name, area_of(img), alone[name][0]))
simple.Delete(j)

# --- File > Open: numbered files are one group, handed whole to the reader. --
seq = os.path.join(tmp, "seq")
os.makedirs(seq)
for i, n in enumerate(NAMES):
    shutil.copy(os.path.join(TARGETS, n + ".png"), os.path.join(seq, "shape_%d.png" % i))
shutil.copy(os.path.join(TARGETS, "heart.png"), os.path.join(seq, "other.png"))
from paraview.modules.vtkRemotingCore import vtkPVFileInformation, vtkPVFileInformationHelper
helper = vtkPVFileInformationHelper()
helper.SetPath(seq)
helper.SetDirectoryListing(1)
helper.SetGroupFileSequences(True)  # the Open dialog's default
listing = vtkPVFileInformation()
listing.CopyFromObject(helper)
groups = {}
contents = listing.GetContents()
for k in range(contents.GetNumberOfItems()):
    item = contents.GetItemAsObject(k)
    if item.GetType() == vtkPVFileInformation.FILE_GROUP:
        kids = item.GetContents()
        groups[item.GetName()] = [kids.GetItemAsObject(i).GetFullPath() for i in range(kids.GetNumberOfItems())]
group = [v for v in groups.values() if any(p.endswith("shape_0.png") for p in v)]
check(len(group) == 1 and sorted(os.path.basename(p) for p in group[0]) ==
      ["shape_0.png", "shape_1.png", "shape_2.png"],
      "the Open dialog's listing groups shape_0..2.png into one entry, got %s" % groups)
prototype = servermanager.ProxyManager().SMProxyManager.GetPrototypeProxy("sources", "TargetImageReader")
pname = servermanager.vtkSMCoreUtilities.GetFileNameProperty(prototype)
prop = prototype.GetProperty(pname) if pname else None
check(pname == "FileName" and prop is not None and prop.GetRepeatCommand() == 1,
      "the reader's file name property is FileName and repeatable (the dialog passes the whole group)")
if group:
    g = simple.TargetImageReader(FileName=sorted(group[0]))
    g.UpdatePipelineInformation()
    check(list(g.TimestepValues) == [0.0, 1.0, 2.0], "the opened group gives time steps 0, 1, 2")
    check(area_of(output_at(g, 1.0)) == alone["square"][0], "the group's time 1 is shape_1.png")
    simple.Delete(g)

# --- Bad input: images of different sizes in one series. ---------------------
# 300 x 200, written as a PGM (a dark disc on white).
big = os.path.join(tmp, "big_300x200.pgm")
with open(big, "wb") as f:
    f.write(b"P5\n300 200\n255\n")
    f.write(bytes(0 if (x - 150) ** 2 + (y - 100) ** 2 < 60 ** 2 else 255
                  for y in range(200) for x in range(300)))
m = simple.TargetImageReader(FileName=[files[0], files[1], big])
errors = Errors(m)
m.UpdatePipelineInformation()
check(list(m.TimestepValues) == [0.0, 1.0, 2.0], "the mismatched series still lists 3 time steps")
check(area_of(output_at(m, 0.0)) == alone["circle"][0] and not errors.messages,
      "its time 0 reads circle.png without error (%s)" % errors.messages)
img = output_at(m, 2.0)
text = "\n".join(errors.messages)
print("error at t=2:", errors.messages[0] if errors.messages else "(none)")
check(len(errors.messages) >= 1, "a 300x200 image in a 256x256 series is an error")
for part in ("The images of a series must share their size", "circle.png' is 256x256 pixels",
             "big_300x200.pgm' is 300x200", "resize them"):
    check(part in text, "the error says %r: %s" % (part, text))
check(img.GetNumberOfPoints() == 0, "no image at the mismatched time step")
field = simple.ImageToDriverField(Input=m)
field.UpdatePipeline(2.0)  # downstream of the failing step: no crash
check(area_of(output_at(m, 1.0)) == alone["square"][0], "the other steps still read after the error (t=1)")
check(area_of(output_at(m, 0.0)) == alone["circle"][0], "... and t=0")
simple.Delete(field)
simple.Delete(m)

# The first file sets the size: a smaller image first, a 256x256 one second.
m2 = simple.TargetImageReader(FileName=[big, files[2]])
errors2 = Errors(m2)
output_at(m2, 1.0)
check(any("'%s' is 300x200 pixels" % big in e and "star.png' is 256x256" in e for e in errors2.messages),
      "the error names the first file's size as the series' size: %s" % errors2.messages)
simple.Delete(m2)

# A series .series file with a mismatched image gives the same error.
with open(os.path.join(tmp, "mixed.png.series"), "w") as f:
    json.dump({"file-series-version": "1.0",
               "files": [{"name": "circle.png", "time": 0}, {"name": "big_300x200.pgm", "time": 5}]}, f)
m3 = simple.TargetImageReader(FileName=os.path.join(tmp, "mixed.png.series"))
errors3 = Errors(m3)
output_at(m3, 6.0)
check(any("must share their size" in e for e in errors3.messages), ".series with mixed sizes: the error")
simple.Delete(m3)

# A missing file in a series: an error naming it; the other steps read.
missing = os.path.join(tmp, "no_such_target.png")
mm = simple.TargetImageReader(FileName=[files[0], missing, files[2]])
errors4 = Errors(mm)
img = output_at(mm, 1.0)
check(any(missing in e and "does not exist" in e for e in errors4.messages),
      "a missing file in a series is an error naming it: %s" % errors4.messages)
check(img.GetNumberOfPoints() == 0, "no image at the missing file's time")
check(area_of(output_at(mm, 2.0)) == alone["star"][0], "the series' other files still read")
simple.Delete(mm)

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all reader series checks passed")
