// Shared helpers of the Testing/Rendering regression image tests: the fixed
// view (window, camera) and the comparison with an explicit baseline through
// vtkTesting.
//
// Needs the compile definitions BUBBLEFLOW_BASELINE_DIR (Data/Baselines of the
// source tree) and BUBBLEFLOW_TEST_TEMP_DIR (where candidates and difference
// images are written), set by Testing/Rendering/CMakeLists.txt.
#ifndef BubbleFlowRegressionCompare_h
#define BubbleFlowRegressionCompare_h

#include "vtkCamera.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPNGReader.h"
#include "vtkPNGWriter.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkTesting.h"
#include "vtkWindowToImageFilter.h"

#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#ifndef BUBBLEFLOW_BASELINE_DIR
#error "BUBBLEFLOW_BASELINE_DIR must be defined (directory of the baseline PNGs)"
#endif
#ifndef BUBBLEFLOW_TEST_TEMP_DIR
#error "BUBBLEFLOW_TEST_TEMP_DIR must be defined (directory for candidate images)"
#endif

namespace bubbleflow_rendering
{

/// Window side in pixels. The camera below maps one world unit (one target
/// pixel at the reader's default PixelSize 1) to exactly one screen pixel.
constexpr int WindowSize = 300;

/// Error threshold for vtkTesting::RegressionTest.
///
/// vtkTesting (vtkImageDifference) sums the per-pixel error over the image
/// instead of averaging it, and forgives a 1-pixel shift. PIPELINES.md
/// measured, on a 300x300 render like ours: a 1-pixel shift scores 0 and a
/// 3x3 black patch 2.1, i.e. one fully wrong pixel costs about 0.23. At 0.15
/// not a single pixel may be fully wrong, while rasterisation noise of a few
/// grey levels on line edges is still tolerated. Our scenes are deterministic
/// (no multisampling, nearest-neighbour texture lookup, fixed camera) and
/// Mesa's software rasteriser is deterministic too: the observed error of a
/// passing run is 0 (see Data/Baselines/README.md), so 0.15 leaves margin for
/// noise without hiding a real change. vtkTesting is blind to 1-pixel line
/// width and moderate colour changes; HistogramTolerance below covers those.
constexpr double ImageErrorThreshold = 0.15;

/// Second gate (after vtkTesting has PASSED): vtkImageDifference forgives a
/// 1-pixel shift and per-pixel differences below its own colour threshold,
/// so on our thin-line pictures it misses a line width changed by one pixel
/// (2 -> 1 or 3 scores 0) and moderate colour changes (blue 0.85 -> 0.70,
/// grey 0.78 -> 0.72 score 0). The colour histogram catches exactly those and
/// is blind to where pixels are (which vtkTesting judges): the number of
/// pixels that would have to change colour to turn the baseline's histogram
/// of exact RGB colours into the candidate's (half the L1 distance) must be
/// at most HistogramTolerance. The scenes have no antialiasing, so colours are
/// exact; a solver change that moves the curve by a pixel here and there
/// changes the histogram only through the curve's length (tens of pixels),
/// while a 1-pixel line width change scores 376 on the shortest outline
/// (circle; 560 on the star) and a colour change moves every pixel of that
/// colour (blue 0.85 -> 0.70 on the star: 1202). Mesa renders these scenes
/// bit-identically run to run (score 0); a solver change that moved 80 star
/// pixels by one pixel scored 14.
constexpr long HistogramTolerance = 150;

/// No histogram gate, for smoothly shaded 3D scenes (RenderBubble3D): every
/// pixel of a Phong-shaded translucent surface has its own colour, so a
/// surface that moves by a thousandth of its radius re-shades most of its
/// pixels by a grey level (measured: 26000 of 90000 pixels "changed colour"
/// for the same picture) while vtkTesting, which such scenes are judged by,
/// sees no difference. Colour map or opacity changes move whole regions by
/// many grey levels, which vtkTesting does see on a shaded surface.
constexpr long NoHistogramGate = std::numeric_limits<long>::max();

/// A fixed 300x300 window: no multisampling, off-screen (an X display, e.g.
/// xvfb-run, is still required by this VTK build).
inline void ConfigureWindow(vtkRenderWindow* window)
{
  window->SetSize(WindowSize, WindowSize);
  window->SetMultiSamples(0);
  window->SetOffScreenRendering(1);
  window->SetPointSmoothing(0);
  window->SetLineSmoothing(0);
  window->SetPolygonSmoothing(0);
}

/// A fixed parallel camera looking down -z at the centre of an image with
/// point extent 0..n-1 in x and y (spacing 1): the n x n picture is upright
/// (+y up) and one world unit is one screen pixel, whatever the data bounds.
/// The view is shifted by a quarter pixel so that neither texel boundaries
/// nor the half-integer outlines of the targets (hence the curve's edges and
/// segment ends) fall exactly on a pixel centre or boundary: rasterisation
/// then has no ties to break, which keeps the picture stable across drivers.
inline void ConfigureCamera(vtkRenderer* renderer, int n)
{
  const double c = 0.5 * (n - 1) + 0.25;
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->ParallelProjectionOn();
  camera->SetFocalPoint(c, c, 0.0);
  camera->SetPosition(c, c, 500.0);
  camera->SetViewUp(0.0, 1.0, 0.0);
  camera->SetParallelScale(0.5 * WindowSize); // half the view height, world units
  camera->SetClippingRange(400.0, 600.0);
}

inline bool FileExists(const std::string& path)
{
  if (FILE* f = std::fopen(path.c_str(), "rb"))
  {
    std::fclose(f);
    return true;
  }
  return false;
}

inline const char* ResultName(int result)
{
  switch (result)
  {
    case vtkTesting::PASSED:
      return "PASSED";
    case vtkTesting::FAILED:
      return "FAILED";
    case vtkTesting::NOT_RUN:
      return "NOT_RUN";
    case vtkTesting::DO_INTERACTOR:
      return "DO_INTERACTOR";
    default:
      return "UNKNOWN";
  }
}

/// Writes the current picture of window to path (PNG, RGB).
inline void WriteWindow(vtkRenderWindow* window, const std::string& path)
{
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputConnection(grab->GetOutputPort());
  writer->SetFileName(path.c_str());
  writer->Write();
}

/// Half the L1 distance between the exact-RGB colour histograms of window
/// and of the PNG baseline (pixels that must change colour); -1 if the sizes
/// differ or the baseline is unreadable.
inline long HistogramDistance(vtkRenderWindow* window, const std::string& baseline)
{
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(baseline.c_str());
  reader->Update();
  vtkImageData* images[2] = { grab->GetOutput(), reader->GetOutput() };
  int d0[3], d1[3];
  images[0]->GetDimensions(d0);
  images[1]->GetDimensions(d1);
  if (d0[0] != d1[0] || d0[1] != d1[1])
  {
    return -1;
  }
  std::map<unsigned long, long> diff; // colour -> count(candidate) - count(baseline)
  for (int k = 0; k < 2; ++k)
  {
    vtkImageData* im = images[k];
    const int nc = im->GetNumberOfScalarComponents();
    if (nc < 3 || im->GetScalarType() != VTK_UNSIGNED_CHAR)
    {
      return -1;
    }
    const auto* p = static_cast<const unsigned char*>(im->GetScalarPointer());
    const long n = static_cast<long>(d0[0]) * d0[1];
    for (long i = 0; i < n; ++i, p += nc)
    {
      const unsigned long rgb = (static_cast<unsigned long>(p[0]) << 16) | (p[1] << 8) | p[2];
      diff[rgb] += k == 0 ? 1 : -1;
    }
  }
  long l1 = 0;
  for (const auto& entry : diff)
  {
    l1 += std::labs(entry.second);
  }
  return l1 / 2;
}

/// Renders window and compares it with BUBBLEFLOW_BASELINE_DIR/<name>.png.
/// Returns true only for vtkTesting::PASSED. A missing baseline fails and
/// leaves the candidate BUBBLEFLOW_TEST_TEMP_DIR/<name>.png, with the command
/// that adopts it.
inline bool CompareWithBaseline(vtkRenderWindow* window, const std::string& name,
  double threshold = ImageErrorThreshold, long histogramTolerance = HistogramTolerance)
{
  const std::string baseline = std::string(BUBBLEFLOW_BASELINE_DIR) + "/" + name + ".png";
  const std::string tempDir = BUBBLEFLOW_TEST_TEMP_DIR;
  const std::string candidate = tempDir + "/" + name + ".png";
  const std::string adopt = "cp " + candidate + " " + std::string(BUBBLEFLOW_BASELINE_DIR) + "/";

  // A stale candidate from an earlier run must not pass for this run's.
  std::remove(candidate.c_str());

  window->Render();

  const bool haveBaseline = FileExists(baseline);
  vtkNew<vtkTesting> testing;
  // vtkTesting reads its options like a command line: give them explicitly
  // (with no -V it would return NOT_RUN and compare nothing).
  const std::vector<std::string> args = { name, "-V", baseline, "-T", tempDir };
  for (const std::string& a : args)
  {
    testing->AddArgument(a.c_str());
  }
  testing->SetRenderWindow(window);
  const int result = testing->RegressionTest(threshold);
  std::cout << "\nregression " << name << ": " << ResultName(result) << " (threshold "
            << threshold << ", baseline " << baseline << ")" << std::endl;

  if (!haveBaseline)
  {
    // vtkTesting writes the candidate into -T when the baseline is missing;
    // make sure it is there whatever it did.
    if (!FileExists(candidate))
    {
      WriteWindow(window, candidate);
    }
    std::cerr << "ERROR: baseline " << baseline << " does not exist; candidate image written to "
              << candidate << "\nLook at it; if it is right, adopt it with:\n  " << adopt
              << std::endl;
    return false;
  }
  if (result != vtkTesting::PASSED)
  {
    std::cerr << "ERROR: regression image " << name << " " << ResultName(result)
              << " (vtkTesting result " << result << "; only PASSED passes)" << std::endl;
    if (FileExists(candidate))
    {
      std::cerr << "Images are in " << tempDir << " (" << name << ".png, " << name
                << ".diff.png); if the change is intended, adopt it with:\n  " << adopt
                << std::endl;
    }
    return false;
  }

  const long moved = HistogramDistance(window, baseline);
  std::cout << "histogram " << name << ": " << moved
            << " pixels change colour (allowed " << histogramTolerance << ")" << std::endl;
  if (moved < 0 || moved > histogramTolerance)
  {
    WriteWindow(window, candidate);
    std::cerr << "ERROR: regression image " << name << " passed vtkTesting but its colour "
              << "histogram differs from the baseline's ("
              << (moved < 0 ? "size or format mismatch" : "line width or colours changed?")
              << "); candidate written to " << candidate
              << "\nIf the change is intended, adopt it with:\n  " << adopt << std::endl;
    return false;
  }
  return true;
}

} // namespace bubbleflow_rendering

#endif
