#include "vtkBubbleSeedSource.h"

#include "DriverField3D.h"
#include "InsetSeed.h"
#include "SeedPlacement.h"
#include "SeedPlacement3D.h"
#include "SurfaceMesh.h"
#include "TextMask.h"
#include "vtkBubbleFlowPipelineHelpers.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMath.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkBubbleSeedSource);

namespace
{
/// Points per unit length along the circle with automatic resolution.
constexpr double AutoPointSpacingInPixels = 0.75;
constexpr int AutoMinimumPoints = 32;

/// A circle of `n` points about `c`, counter-clockwise, starting on the +x side.
std::vector<bubbleflow::Vec2> CircleLoop(bubbleflow::Vec2 c, double radius, std::size_t n)
{
  std::vector<bubbleflow::Vec2> loop(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    const double t = 2.0 * vtkMath::Pi() * static_cast<double>(i) / static_cast<double>(n);
    loop[i] = { c.x + radius * std::cos(t), c.y + radius * std::sin(t) };
  }
  return loop;
}

/// Points per loop: `resolution`, or (0) one per `spacing` along `length`,
/// at least AutoMinimumPoints.
std::size_t PointCount(int resolution, double length, double spacing)
{
  return resolution > 0 ? static_cast<std::size_t>(resolution)
                        : std::max<std::size_t>(
                            AutoMinimumPoints, static_cast<std::size_t>(std::ceil(length / spacing)));
}

/// Area centroid and equivalent radius sqrt(area / pi) of a loop.
void AreaCentroid(const std::vector<bubbleflow::Vec2>& loop, double center[2], double& radius)
{
  double a = 0.0, cx = 0.0, cy = 0.0;
  for (std::size_t i = 0, n = loop.size(); i < n; ++i)
  {
    const bubbleflow::Vec2& p = loop[i];
    const bubbleflow::Vec2& q = loop[(i + 1) % n];
    const double k = p.x * q.y - q.x * p.y;
    a += k;
    cx += (p.x + q.x) * k;
    cy += (p.y + q.y) * k;
  }
  center[0] = a != 0.0 ? cx / (3.0 * a) : loop[0].x;
  center[1] = a != 0.0 ? cy / (3.0 * a) : loop[0].y;
  radius = std::sqrt(std::abs(0.5 * a) / vtkMath::Pi());
}
}

vtkBubbleSeedSource::vtkBubbleSeedSource()
{
  this->SetNumberOfInputPorts(1);
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "TargetMask");
}

int vtkBubbleSeedSource::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

int vtkBubbleSeedSource::RequestInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  outInfo->Set(CAN_HANDLE_PIECE_REQUEST(), 1);
  // The seed is where the flow starts: a temporal target is read at its
  // first time, and the seed itself is static.
  this->TargetIsTemporal = bubbleflow::TargetStartTime(
    inputVector[0]->GetInformationObject(0), outInfo, this->TargetStartTime);
  return 1;
}

int vtkBubbleSeedSource::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  bubbleflow::RequestTargetAtStart(
    inputVector[0]->GetInformationObject(0), this->TargetIsTemporal, this->TargetStartTime);
  return 1;
}

bool vtkBubbleSeedSource::PlaceOnTargetImage(
  vtkImageData* target, vtkInformationVector** inputVector, std::vector<SeedLoop>& seeds)
{
  vtkDataArray* maskArray = this->GetInputArrayToProcess(0, inputVector);
  if (!maskArray)
  {
    vtkErrorMacro(<< "The Target input has no mask point array (default 'TargetMask'); "
                     "connect the Target Image Reader or Image To Driver Field output.");
    return false;
  }
  int dims[3];
  target->GetDimensions(dims);
  if (dims[2] != 1)
  {
    vtkErrorMacro(<< "The Target input is a 3D volume (" << dims[2]
                  << " slices) but Dimension is 2; set Dimension to 3 for a 3D bubble, or give a "
                     "2D target image.");
    return false;
  }
  const bubbleflow::Grid2D grid = bubbleflow::ImageGrid(target);
  std::vector<std::uint8_t> mask(grid.Size());
  for (std::size_t k = 0; k < mask.size(); ++k)
  {
    mask[k] = maskArray->GetComponent(static_cast<vtkIdType>(k), 0) > 0.5 ? 1 : 0;
  }
  std::size_t specks = 0;
  std::vector<bubbleflow::MaskComponent> parts = bubbleflow::SplitComponents(grid, mask.data(), &specks);
  if (parts.empty())
  {
    vtkErrorMacro(<< "Cannot place the bubble: the target mask has no inside pixels; check the "
                     "reader's Threshold and InvertMask.");
    return false;
  }
  if (!this->OneBubblePerComponent && parts.size() > 1)
  {
    // One bubble for the whole target: on its largest part, with the whole area.
    double total = 0.0;
    for (const auto& part : parts)
    {
      total += part.Area;
    }
    std::stable_sort(parts.begin(), parts.end(),
      [](const bubbleflow::MaskComponent& a, const bubbleflow::MaskComponent& b)
      { return a.PixelCount > b.PixelCount; });
    parts.resize(1);
    parts[0].Area = total;
  }
  else if (specks > 0)
  {
    vtkWarningMacro(<< "The target has " << specks << " connected part(s) under 1 % of the largest "
                    << "part's area; they get no bubble.");
  }
  const double pixel = std::min(std::abs(grid.spacing[0]), std::abs(grid.spacing[1]));
  for (const bubbleflow::MaskComponent& part : parts)
  {
    seeds.emplace_back();
    if (!this->SeedOnPart(part, pixel, seeds.back()))
    {
      return false;
    }
  }
  this->WarnAboutHoles(parts);
  return true;
}

void vtkBubbleSeedSource::WarnAboutHoles(const std::vector<bubbleflow::MaskComponent>& parts)
{
  // A warning, not an error: the bubble is still a valid seed that takes
  // the part with its holes covered (what a filled target would give), and
  // pipelines that accept that (words in time, a user's rough shape) keep
  // working; the message names the way to keep the holes open.
  int holes = 0, holed = 0;
  double at[2] = { 0.0, 0.0 };
  for (const bubbleflow::MaskComponent& part : parts)
  {
    cv::Mat mask(part.Grid.ny, part.Grid.nx, CV_8UC1, const_cast<std::uint8_t*>(part.Mask.data()));
    const int h = bubbleflow::CountHoles(mask);
    if (h > 0 && holed++ == 0)
    {
      at[0] = part.Grid.origin[0];
      at[1] = part.Grid.origin[1];
    }
    holes += h;
  }
  if (holes > 0)
  {
    vtkWarningMacro(<< "Bubble Seed: " << holed << " part(s) of the target have holes (" << holes
                    << " in all; the first part's corner at (" << at[0] << ", " << at[1]
                    << ")). One bubble cannot keep a hole open: it will cover them. To keep "
                       "them open, fill the target with a foam instead: Foam Seed On Target with "
                       "SeedScale 0.9 (bubbles around every hole); to take it with one bubble per "
                       "part, fill the holes (Text Target's FillHoles).");
  }
}

bool vtkBubbleSeedSource::SeedOnPart(const bubbleflow::MaskComponent& part, double pixel, SeedLoop& seed)
{
  seed.TargetArea = part.Area;
  std::string error;
  if (this->SeedShape == CIRCLE)
  {
    bubbleflow::SeedPlacement placed;
    if (!bubbleflow::PlaceSeed(part.Grid, part.Mask.data(), placed, error))
    {
      vtkErrorMacro(<< "Cannot place the bubble: " << error << ".");
      return false;
    }
    seed.Center[0] = placed.Center.x;
    seed.Center[1] = placed.Center.y;
    seed.Radius = placed.Radius;
    return true;
  }
  bubbleflow::InsetSeed inset;
  if (!bubbleflow::PlaceInsetSeed(part.Grid, part.Mask.data(), this->InsetDepth * pixel, inset, error))
  {
    vtkErrorMacro(<< "Cannot place the bubble: " << error << ".");
    return false;
  }
  for (const bubbleflow::Vec2& p : inset.Loop)
  {
    seed.Points.push_back({ p.x, p.y });
  }
  return true;
}

int vtkBubbleSeedSource::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkPolyData* output = vtkPolyData::GetData(outInfo);
  const int piece = outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
    ? outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
    : 0;
  if (piece > 0)
  {
    return 1; // the bubbles live on piece 0
  }
  double pointSpacing = AutoPointSpacingInPixels;
  std::vector<SeedLoop> seeds;
  vtkImageData* target = inputVector[0]->GetNumberOfInformationObjects() > 0
    ? vtkImageData::GetData(inputVector[0], 0)
    : nullptr;
  if (this->Dimension == 1)
  {
    vtkErrorMacro(<< "Dimension is 1; use 2 (loops), 3 (a surface) or 0 (automatic: 3 on a 3D "
                     "Target, else 2).");
    return 0;
  }
  const bool haveTarget = target && target->GetNumberOfPoints() > 0;
  int dimension = this->Dimension;
  if (dimension == DIMENSION_AUTOMATIC)
  {
    int dims[3] = { 1, 1, 1 };
    if (haveTarget)
    {
      target->GetDimensions(dims);
    }
    dimension = haveTarget && this->PlaceOnTarget && dims[2] > 1 ? DIMENSION_3D : DIMENSION_2D;
  }
  if (dimension == DIMENSION_3D)
  {
    return this->MakeSphere(target, inputVector, output) ? 1 : 0;
  }
  if (target && target->GetNumberOfPoints() > 0)
  {
    double spacing[3];
    target->GetSpacing(spacing);
    pointSpacing = AutoPointSpacingInPixels * std::min(std::abs(spacing[0]), std::abs(spacing[1]));
  }
  if (target && target->GetNumberOfPoints() > 0 && this->PlaceOnTarget)
  {
    if (!this->PlaceOnTargetImage(target, inputVector, seeds))
    {
      return 0;
    }
  }
  else
  {
    SeedLoop circle;
    circle.Center[0] = this->Center[0];
    circle.Center[1] = this->Center[1];
    circle.Radius = this->Radius;
    circle.TargetArea = vtkMath::Pi() * this->Radius * this->Radius;
    seeds.push_back(circle);
  }
  if (this->Resolution != 0 && this->Resolution < 3)
  {
    vtkErrorMacro(<< "Resolution must be at least 3 (or 0 for automatic).");
    return 0;
  }

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> polys;
  vtkNew<vtkDoubleArray> targetArea;
  targetArea->SetName("TargetArea");
  for (std::size_t l = 0; l < seeds.size(); ++l)
  {
    const SeedLoop& seed = seeds[l];
    std::vector<bubbleflow::Vec2> loop;
    if (seed.Radius > 0.0 || seed.Points.empty())
    {
      if (!std::isfinite(seed.Center[0]) || !std::isfinite(seed.Center[1]) ||
        !std::isfinite(seed.Radius) || !(seed.Radius > 0.0))
      {
        vtkErrorMacro(<< "Center and Radius must be finite and Radius positive.");
        return 0;
      }
      const std::size_t n = PointCount(this->Resolution, 2.0 * vtkMath::Pi() * seed.Radius, pointSpacing);
      loop = CircleLoop({ seed.Center[0], seed.Center[1] }, seed.Radius, n);
    }
    else
    {
      double length = 0.0;
      for (std::size_t i = 0; i < seed.Points.size(); ++i)
      {
        const auto& p = seed.Points[i];
        const auto& q = seed.Points[(i + 1) % seed.Points.size()];
        loop.push_back({ p[0], p[1] });
        length += std::hypot(q[0] - p[0], q[1] - p[1]);
      }
      loop = bubbleflow::ResampleLoop(loop, PointCount(this->Resolution, length, pointSpacing));
    }
    if (l == 0)
    {
      double c[2] = { seed.Center[0], seed.Center[1] }, r = seed.Radius;
      if (!(r > 0.0))
      {
        AreaCentroid(loop, c, r);
      }
      this->PlacedCenter[0] = c[0];
      this->PlacedCenter[1] = c[1];
      this->PlacedCenter[2] = 0.0;
      this->PlacedRadius = r;
    }
    polys->InsertNextCell(static_cast<vtkIdType>(loop.size()));
    for (const bubbleflow::Vec2& p : loop)
    {
      polys->InsertCellPoint(points->InsertNextPoint(p.x, p.y, 0.0));
    }
    targetArea->InsertNextValue(seed.TargetArea);
  }
  output->SetPoints(points);
  output->SetPolys(polys);
  output->GetCellData()->AddArray(targetArea);
  return 1;
}

bool vtkBubbleSeedSource::PlaceSpheresOnTarget(
  vtkImageData* target, vtkInformationVector** inputVector, std::vector<SeedSphere>& spheres)
{
  int dims[3];
  target->GetDimensions(dims);
  if (dims[2] < 2)
  {
    vtkErrorMacro(<< "Dimension is 3 but the Target is a 2D image (" << dims[0] << " x " << dims[1]
                  << "); a 3D bubble needs a 3D target volume (a .vti mask, an image stack, or "
                     "Surface To Target Volume of a mesh). Set Dimension to 2 for a 2D target.");
    return false;
  }
  vtkDataArray* maskArray = this->GetInputArrayToProcess(0, inputVector);
  if (!maskArray || maskArray->GetNumberOfTuples() != target->GetNumberOfPoints())
  {
    vtkErrorMacro(<< "The 3D Target input has no mask point array (default 'TargetMask'); connect "
                     "a target volume or the output of Image To Driver Field.");
    return false;
  }
  const bubbleflow::Grid3D grid = bubbleflow::VolumeGrid(target);
  const std::size_t n = grid.Size();
  std::vector<std::uint8_t> mask(n);
  for (std::size_t k = 0; k < n; ++k)
  {
    mask[k] = maskArray->GetComponent(static_cast<vtkIdType>(k), 0) > 0.5 ? 1 : 0;
  }
  // The field's own exact inside distance, so the seed and the drive agree
  // on where the surface is (the blur is not needed; it checks the voxel
  // cap and the spacing before allocating).
  bubbleflow::DriverField3DParameters params;
  params.BlurSigma = 1e-3;
  params.BandWidth = grid.spacing[0];
  bubbleflow::DriverField3DResult field;
  bubbleflow::SphereSeedOptions options;
  options.OnePerComponent = this->OneBubblePerComponent != 0;
  bubbleflow::SphereSeeds placed;
  std::string error;
  if (!bubbleflow::ComputeDriverField3D(grid, mask.data(), params, field, error) ||
    !bubbleflow::PlaceSpheres(grid, mask.data(), field.SignedDistance.data(), options, placed, error))
  {
    vtkErrorMacro(<< "Cannot place the 3D bubble: " << error << ".");
    return false;
  }
  if (placed.Specks > 0)
  {
    vtkWarningMacro(<< placed.Specks << " of the target's " << placed.Components
                    << " parts are under 1 % of the largest part's volume and get no bubble.");
  }
  for (const bubbleflow::SphereSeed& p : placed.Seeds)
  {
    spheres.push_back({ { p.Center.x, p.Center.y, p.Center.z }, p.Radius, p.TargetVolume, grid.spacing[0] });
  }
  return true;
}

bool vtkBubbleSeedSource::MakeSphere(
  vtkImageData* target, vtkInformationVector** inputVector, vtkPolyData* output)
{
  std::vector<SeedSphere> spheres;
  const bool onTarget = target && target->GetNumberOfPoints() > 0 && this->PlaceOnTarget;
  if (onTarget)
  {
    if (!this->PlaceSpheresOnTarget(target, inputVector, spheres))
    {
      return false;
    }
  }
  else
  {
    spheres.push_back({ { this->Center[0], this->Center[1], this->Center[2] }, this->Radius, 0.0, 0.0 });
  }
  if (this->Resolution != 0 && this->Resolution < 6)
  {
    vtkErrorMacro(<< "Resolution must be at least 6 edges per great circle in 3D (or 0 for 96).");
    return false;
  }
  bubbleflow::SurfaceMesh mesh;
  std::vector<double> targetVolumes;
  for (const SeedSphere& s : spheres)
  {
    if (!std::isfinite(s.Center[0]) || !std::isfinite(s.Center[1]) || !std::isfinite(s.Center[2]) ||
      !std::isfinite(s.Radius) || !(s.Radius > 0.0))
    {
      vtkErrorMacro(<< "Center and Radius must be finite and Radius positive.");
      return false;
    }
    // A geodesic icosphere of frequency f has a mean edge of about 1.18 R / f
    // once projected onto the sphere (IcosphereFrequencyForEdgeLength), so
    // about 2 pi f / 1.18 = 5.3 f edges along a great circle. On a 3D target
    // with Resolution 0 the edges are about one voxel long, the field's own
    // resolution (the flow keeps the seed's edge length unless its
    // EdgeLength is set), however large the target.
    const int perCircle = this->Resolution > 0 ? this->Resolution : 96;
    const int frequency = this->Resolution == 0 && s.VoxelSize > 0.0
      ? bubbleflow::IcosphereFrequencyForEdgeLength(s.Radius, s.VoxelSize)
      : std::max(1, static_cast<int>(std::lround(perCircle * 1.18 / (2.0 * vtkMath::Pi()))));
    if (frequency > 1000)
    {
      vtkErrorMacro(<< "Resolution " << this->Resolution << " would make " << 10.0 * frequency * frequency
                    << " vertices; use at most 6000 edges per great circle.");
      return false;
    }
    bubbleflow::AppendSurface(
      mesh, bubbleflow::MakeIcosphere({ s.Center[0], s.Center[1], s.Center[2] }, s.Radius, frequency));
    targetVolumes.resize(mesh.Triangles.size(), s.TargetVolume);
  }
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(mesh.X.size()));
  for (std::size_t i = 0; i < mesh.X.size(); ++i)
  {
    points->SetPoint(static_cast<vtkIdType>(i), mesh.X[i].x, mesh.X[i].y, mesh.X[i].z);
  }
  vtkNew<vtkCellArray> polys;
  for (const bubbleflow::Triangle& t : mesh.Triangles)
  {
    const vtkIdType ids[3] = { static_cast<vtkIdType>(t[0]), static_cast<vtkIdType>(t[1]),
      static_cast<vtkIdType>(t[2]) };
    polys->InsertNextCell(3, ids);
  }
  output->SetPoints(points);
  output->SetPolys(polys);
  if (onTarget)
  {
    // The volume each bubble is meant to reach: its part of the target
    // (Bubble Flow shares the driver field's TargetVolume in proportion).
    vtkNew<vtkDoubleArray> targetVolume;
    targetVolume->SetName("TargetVolume");
    targetVolume->SetNumberOfTuples(static_cast<vtkIdType>(targetVolumes.size()));
    for (std::size_t t = 0; t < targetVolumes.size(); ++t)
    {
      targetVolume->SetValue(static_cast<vtkIdType>(t), targetVolumes[t]);
    }
    output->GetCellData()->AddArray(targetVolume);
  }
  for (int c = 0; c < 3; ++c)
  {
    this->PlacedCenter[c] = spheres.front().Center[c];
  }
  this->PlacedRadius = spheres.front().Radius;
  return true;
}

void vtkBubbleSeedSource::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Center: (" << this->Center[0] << ", " << this->Center[1] << ", "
     << this->Center[2] << ")\n";
  os << indent << "Radius: " << this->Radius << "\n";
  os << indent << "Dimension: " << this->Dimension << "\n";
  os << indent << "Resolution: " << this->Resolution << "\n";
  os << indent << "PlaceOnTarget: " << this->PlaceOnTarget << "\n";
  os << indent << "SeedShape: " << (this->SeedShape == CIRCLE ? "Circle" : "TargetInset") << "\n";
  os << indent << "InsetDepth: " << this->InsetDepth << "\n";
  os << indent << "OneBubblePerComponent: " << this->OneBubblePerComponent << "\n";
  os << indent << "PlacedCenter: (" << this->PlacedCenter[0] << ", " << this->PlacedCenter[1]
     << ")\n";
  os << indent << "PlacedRadius: " << this->PlacedRadius << "\n";
}
