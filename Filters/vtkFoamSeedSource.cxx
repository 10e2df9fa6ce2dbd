// BubbleFlow: Foam Seed, thin glue over FoamFromDisks / FoamFillingMask. See vtkFoamSeedSource.h.
#include "vtkFoamSeedSource.h"

#include "FoamSeed.h"
#include "FoamSurfaceBuild.h"
#include "vtkBubbleFlowPipelineHelpers.h"
#include "vtkFoamNetworkConversion.h"
#include "vtkFoamSurfaceConversion.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <algorithm>
#include <cmath>
#include <string>

vtkStandardNewMacro(vtkFoamSeedSource);

namespace
{
/// Automatic vertex spacing in target pixels (Bubble Seed's), and the
/// fewest points on the smallest circle.
constexpr double AutoPointSpacingInPixels = 0.75;
constexpr double AutoMinimumPointsPerCircle = 32.0;
constexpr double Pi = 3.14159265358979323846;

/// Shrinks the foam's vertices towards `centre` by `scale`. Target areas
/// are left alone: they are what the flow grows the bubbles back to.
void ShrinkAbout(bubbleflow::FoamNetwork& net, const bubbleflow::Vec2& centre, double scale)
{
  for (bubbleflow::Vec2& x : net.X)
  {
    x = centre + scale * (x - centre);
  }
}

/// Area centroid of the inside pixels, world units.
bubbleflow::Vec2 MaskCentroid(const bubbleflow::Grid2D& grid, const std::vector<unsigned char>& mask)
{
  double si = 0.0, sj = 0.0;
  std::size_t n = 0;
  for (int j = 0; j < grid.ny; ++j)
  {
    for (int i = 0; i < grid.nx; ++i)
    {
      if (mask[static_cast<std::size_t>(j) * grid.nx + i])
      {
        si += i;
        sj += j;
        ++n;
      }
    }
  }
  if (n == 0)
  {
    return { grid.origin[0], grid.origin[1] };
  }
  return { grid.origin[0] + grid.spacing[0] * si / n, grid.origin[1] + grid.spacing[1] * sj / n };
}

/// Fills the Target's mask (shrunk by `scale` about its centroid); false with `error`.
bool FillTarget(vtkImageData* target, vtkDataArray* maskArray, int bubbles, double edgeLength,
  int iterations, double scale, bubbleflow::FoamNetwork& net, double& used, std::string& error)
{
  int dims[3];
  target->GetDimensions(dims);
  if (!maskArray)
  {
    error = "the Target input has no mask point array (default 'TargetMask'); connect the Target "
            "Image Reader, Text Target or Image To Driver Field output";
    return false;
  }
  if (dims[2] != 1)
  {
    error = "the Target input must be a 2D image (it has " + std::to_string(dims[2]) + " slices)";
    return false;
  }
  const bubbleflow::Grid2D grid = bubbleflow::ImageGrid(target);
  std::vector<unsigned char> mask(grid.Size());
  for (std::size_t k = 0; k < mask.size(); ++k)
  {
    mask[k] = maskArray->GetComponent(static_cast<vtkIdType>(k), 0) > 0.5 ? 1 : 0;
  }
  const double pixel = std::min(std::abs(grid.spacing[0]), std::abs(grid.spacing[1]));
  used = edgeLength > 0.0 ? edgeLength : AutoPointSpacingInPixels * pixel;
  // Sampled at used / scale so the shrunk films end up `used` apart, as the
  // flow's remeshing (mean initial edge) should see them.
  if (!bubbleflow::FoamFillingMask(grid, mask, bubbles, used / scale, iterations, net, error))
  {
    error = "cannot fill the Target: " + error;
    return false;
  }
  if (scale != 1.0)
  {
    ShrinkAbout(net, MaskCentroid(grid, mask), scale);
  }
  return true;
}

/// Fills a 3D Target's mask with a 3D foam (FillVolumeWithFoam); false with `error`.
bool FillTarget3D(vtkImageData* target, vtkDataArray* maskArray, int bubbles, double edgeLength,
  int iterations, double scale, bubbleflow::FoamSurface& foam, std::vector<double>& targets, std::string& error)
{
  if (!maskArray)
  {
    error = "the Target input has no mask point array (default 'TargetMask'); connect a target volume "
            "(.vti with TargetMask, Surface To Target Volume) or its Image To Driver Field output";
    return false;
  }
  const bubbleflow::Grid3D grid = bubbleflow::VolumeGrid(target);
  std::vector<unsigned char> mask(grid.Size());
  for (std::size_t k = 0; k < mask.size(); ++k)
  {
    mask[k] = maskArray->GetComponent(static_cast<vtkIdType>(k), 0) > 0.5 ? 1 : 0;
  }
  bubbleflow::VolumeFoamOptions options;
  options.NumberOfBubbles = bubbles;
  options.EdgeLength = edgeLength;
  options.LloydIterations = iterations;
  options.SeedScale = scale;
  if (!bubbleflow::FillVolumeWithFoam(grid, mask, options, foam, targets, error))
  {
    error = "cannot fill the Target: " + error;
    return false;
  }
  return true;
}

/// The power diagram of the disks; false with `error`.
bool FromDisks(const std::vector<double>& xy, const std::vector<double>& radii,
  const std::vector<double>& targetAreas, double edgeLength, bubbleflow::FoamNetwork& net, double& used,
  std::string& error)
{
  if (xy.size() % 3 != 0)
  {
    error = "Centers holds " + std::to_string(xy.size()) + " numbers; give three (x, y, z) per disk";
    return false;
  }
  std::vector<bubbleflow::Vec2> centers;
  for (std::size_t k = 0; k + 2 < xy.size(); k += 3)
  {
    centers.push_back({ xy[k], xy[k + 1] });
  }
  // Automatic: Bubble Seed's spacing, finer on circles too small for the minimum count.
  double smallest = AutoPointSpacingInPixels * AutoMinimumPointsPerCircle / (2.0 * Pi);
  for (double r : radii)
  {
    if (r > 0.0 && std::isfinite(r))
    {
      smallest = std::min(smallest, r);
    }
  }
  used = edgeLength > 0.0 ? edgeLength
                          : std::min(AutoPointSpacingInPixels, 2.0 * Pi * smallest / AutoMinimumPointsPerCircle);
  return bubbleflow::FoamFromDisks(centers, radii, targetAreas, used, net, error);
}

/// The mean edge length of a foam (what Bubble Flow's remeshing keeps).
void FoamConnectivityStats(const bubbleflow::FoamSurface& foam, double& meanEdge)
{
  bubbleflow::FoamConnectivity links;
  bubbleflow::BuildFoamConnectivity(foam, links);
  double sum = 0.0;
  for (const auto& e : links.Edges)
  {
    sum += bubbleflow::Norm(foam.X[e[1]] - foam.X[e[0]]);
  }
  meanEdge = links.Edges.empty() ? 0.0 : sum / static_cast<double>(links.Edges.size());
}

/// The power diagram of the balls, meshed; false with `error`.
bool FromBalls(const std::vector<double>& xyz, const std::vector<double>& radii,
  const std::vector<double>& targetVolumes, double edgeLength, bubbleflow::FoamSurface& foam,
  std::vector<double>& targets, std::string& error)
{
  if (xyz.size() % 3 != 0)
  {
    error = "Centers holds " + std::to_string(xyz.size()) + " numbers; give three (x, y, z) per ball";
    return false;
  }
  std::vector<bubbleflow::Vec3> centers;
  for (std::size_t k = 0; k + 2 < xyz.size(); k += 3)
  {
    centers.push_back({ xyz[k], xyz[k + 1], xyz[k + 2] });
  }
  if (!targetVolumes.empty() && targetVolumes.size() != centers.size())
  {
    error = "TargetAreas holds " + std::to_string(targetVolumes.size()) + " values for " +
      std::to_string(centers.size()) + " balls; with Dimension 3 they are target volumes: give none or one per ball";
    return false;
  }
  for (double v : targetVolumes)
  {
    if (!(v >= 0.0) || !std::isfinite(v))
    {
      error = "a target volume (TargetAreas with Dimension 3) is " + std::to_string(v) +
        "; give 0 (keep the bubble's volume) or a positive volume";
      return false;
    }
  }
  if (!bubbleflow::MakeBallFoam(centers, radii, edgeLength, foam, error))
  {
    return false;
  }
  targets = bubbleflow::FoamVolumes(foam);
  for (std::size_t k = 0; k < targetVolumes.size() && k < targets.size(); ++k)
  {
    if (targetVolumes[k] > 0.0)
    {
      targets[k] = targetVolumes[k];
    }
  }
  return true;
}
}

vtkFoamSeedSource::vtkFoamSeedSource()
{
  this->SetNumberOfInputPorts(1);
  this->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "TargetMask");
}

void vtkFoamSeedSource::AddCenter(double x, double y, double z)
{
  this->Centers.push_back(x);
  this->Centers.push_back(y);
  this->Centers.push_back(z);
  this->Modified();
}

void vtkFoamSeedSource::RemoveAllCenters()
{
  this->Centers.clear();
  this->Modified();
}

void vtkFoamSeedSource::AddRadius(double r)
{
  this->Radii.push_back(r);
  this->Modified();
}

void vtkFoamSeedSource::RemoveAllRadii()
{
  this->Radii.clear();
  this->Modified();
}

void vtkFoamSeedSource::AddTargetArea(double a)
{
  this->TargetAreas.push_back(a);
  this->Modified();
}

void vtkFoamSeedSource::RemoveAllTargetAreas()
{
  this->TargetAreas.clear();
  this->Modified();
}

int vtkFoamSeedSource::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

int vtkFoamSeedSource::RequestInformation(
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

int vtkFoamSeedSource::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  bubbleflow::RequestTargetAtStart(
    inputVector[0]->GetInformationObject(0), this->TargetIsTemporal, this->TargetStartTime);
  return 1;
}

int vtkFoamSeedSource::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkPolyData* output = vtkPolyData::GetData(outInfo);
  const int piece = outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
    ? outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
    : 0;
  if (piece > 0)
  {
    return 1; // the foam lives on piece 0
  }
  if (!std::isfinite(this->EdgeLength) || this->EdgeLength < 0.0)
  {
    vtkErrorMacro(<< "Foam Seed: EdgeLength is " << this->EdgeLength
                  << "; give a positive distance in world units, or 0 for automatic.");
    return 0;
  }
  if (!std::isfinite(this->SeedScale) || this->SeedScale <= 0.0 || this->SeedScale > 1.0)
  {
    vtkErrorMacro(<< "Foam Seed: SeedScale is " << this->SeedScale
                  << "; give a factor in (0, 1] (1 fills the target, 0.6 starts the foam at 60 % of its size).");
    return 0;
  }
  vtkImageData* target = inputVector[0]->GetNumberOfInformationObjects() > 0
    ? vtkImageData::GetData(inputVector[0], 0)
    : nullptr;
  bubbleflow::FoamNetwork net;
  std::string error;
  const bool withTarget = target && target->GetNumberOfPoints() > 0;
  int dims[3] = { 1, 1, 1 };
  if (withTarget)
  {
    target->GetDimensions(dims);
  }
  const bool volumeTarget = withTarget && dims[2] > 1;
  if (withTarget && volumeTarget && this->Dimension == DIMENSION_2D)
  {
    vtkErrorMacro(<< "Foam Seed: the Target is a 3D volume (" << dims[0] << " x " << dims[1] << " x " << dims[2]
                  << " voxels) but Dimension is 2; set Dimension to Automatic or 3 to fill it with a 3D foam, "
                     "or give a 2D target image.");
    return 0;
  }
  if (withTarget && !volumeTarget && this->Dimension == DIMENSION_3D)
  {
    vtkErrorMacro(<< "Foam Seed: the Target is a 2D image but Dimension is 3; set Dimension to Automatic or 2 "
                     "to fill it with a 2D foam, or give a 3D target volume (a .vti with TargetMask, or Surface "
                     "To Target Volume on a mesh).");
    return 0;
  }
  if (volumeTarget || this->Dimension == DIMENSION_3D)
  {
    bubbleflow::FoamSurface foam;
    bubbleflow::FoamSurfaceArrays arrays;
    const bool built = volumeTarget
      ? FillTarget3D(target, this->GetInputArrayToProcess(0, inputVector), this->NumberOfBubbles, this->EdgeLength,
          this->LloydIterations, this->SeedScale, foam, arrays.TargetVolume, error)
      : FromBalls(this->Centers, this->Radii, this->TargetAreas, this->EdgeLength, foam, arrays.TargetVolume, error);
    if (!built)
    {
      vtkErrorMacro(<< "Foam Seed: " << error << ".");
      return 0;
    }
    FoamConnectivityStats(foam, this->UsedEdgeLength);
    bubbleflow::PolyDataFromFoamSurface(foam, arrays, this->OutputMode != BUBBLES, output);
    return 1;
  }
  if (withTarget)
  {
    if (!FillTarget(target, this->GetInputArrayToProcess(0, inputVector), this->NumberOfBubbles,
          this->EdgeLength, this->LloydIterations, this->SeedScale, net, this->UsedEdgeLength, error))
    {
      vtkErrorMacro(<< "Foam Seed: " << error << ".");
      return 0;
    }
  }
  else if (!FromDisks(this->Centers, this->Radii, this->TargetAreas, this->EdgeLength, net,
             this->UsedEdgeLength, error))
  {
    vtkErrorMacro(<< "Foam Seed: " << error << ".");
    return 0;
  }
  if (this->OutputMode == BUBBLES)
  {
    bubbleflow::BubblesToPolyData(net, output);
  }
  else
  {
    bubbleflow::FilmsToPolyData(net, output);
  }
  return 1;
}

void vtkFoamSeedSource::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Centers:";
  for (std::size_t k = 0; k + 2 < this->Centers.size(); k += 3)
  {
    os << " (" << this->Centers[k] << ", " << this->Centers[k + 1] << ", " << this->Centers[k + 2] << ")";
  }
  os << "\n" << indent << "Radii:";
  for (double r : this->Radii)
  {
    os << " " << r;
  }
  os << "\n" << indent << "TargetAreas:";
  for (double a : this->TargetAreas)
  {
    os << " " << a;
  }
  os << "\n" << indent << "NumberOfBubbles: " << this->NumberOfBubbles << "\n";
  os << indent << "Dimension: " << this->Dimension << "\n";
  os << indent << "EdgeLength: " << this->EdgeLength << "\n";
  os << indent << "LloydIterations: " << this->LloydIterations << "\n";
  os << indent << "SeedScale: " << this->SeedScale << "\n";
  os << indent << "OutputMode: " << (this->OutputMode == BUBBLES ? "Bubbles" : "Films") << "\n";
  os << indent << "UsedEdgeLength: " << this->UsedEdgeLength << "\n";
}
