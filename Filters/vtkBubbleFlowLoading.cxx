/**
 * @file vtkBubbleFlowLoading.cxx
 * @brief vtkBubbleFlowFilter: the inputs into a simulation (loops, film
 * networks, 3D surfaces and foams; still, moving and keyframed fields) and
 * the fields of a temporal target as the flow reaches them. The pipeline
 * passes and the stepping are in vtkBubbleFlowFilter.cxx.
 */
#include "vtkBubbleFlowFilterInternals.h"

#include "FlowSimulation.h"
#include "TargetField.h"
#include "vtkBubbleFlowConversion.h"
#include "vtkBubbleFlowExecutive.h"
#include "vtkCellData.h"
#include "vtkBubbleFlowPipelineHelpers.h"
#include "vtkFoamNetworkConversion.h"
#include "vtkFoamSurfaceConversion.h"
#include "vtkMotion3DConversion.h"
#include "vtkSurfaceConversion.h"

#include "vtkDemandDrivenPipeline.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationExecutivePortKey.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>
#include <string>
#include <vector>

using bubbleflow::FlowSimulation;
using bubbleflow::Vec2;
using vtkBubbleFlowFilterDetail::ParametersOf;
using vtkBubbleFlowFilterDetail::ReadField;

namespace
{
/// Scales the bubbles' shares (their own areas or volumes, or a seed's
/// targets) so that they add up to the target's total.
void ShareOut(std::vector<double>& shares, double total)
{
  double sum = 0.0;
  for (double v : shares)
  {
    sum += v;
  }
  for (double& v : shares)
  {
    v *= total / sum;
  }
}

/// Each bubble's share of a changing target's area: its weight over the sum.
std::vector<double> FoamShares(std::vector<double> weights)
{
  ShareOut(weights, 1.0);
  return weights;
}

/// Fields of a temporal DriverField held at once, bytes; beyond it the ones
/// farthest from the frame being computed are dropped and fetched again
/// when needed (results do not change: each is a pure function of its time).
constexpr std::size_t FieldCacheBudget = std::size_t(256) << 20;
} // namespace

bool vtkBubbleFlowFilter::LoadSurface(vtkPolyData* input, const std::vector<double>& volumes,
  const bubbleflow::SurfaceMesh& mesh, bool pointsKept, std::string& error)
{
  FlowSimulation& sim = this->Internal->Simulation;
  if (!sim.SetSurface(mesh, volumes, error))
  {
    return false;
  }
  if (!this->SimulateFilm)
  {
    return true;
  }
  std::vector<double> thickness;
  if (!bubbleflow::FilmThicknessFromPolyData(input, pointsKept, thickness, error))
  {
    return false;
  }
  return thickness.empty() || sim.Surface().SetFilmThickness(thickness, error);
}

bool vtkBubbleFlowFilter::LoadFoamSurface(vtkPolyData* input, double totalTargetVolume, std::string& error)
{
  bubbleflow::FoamSurface foam;
  std::vector<double> volumes;
  if (!bubbleflow::FoamSurfaceFromPolyData(input, foam, error, &volumes, this->SimulateFilm != 0))
  {
    return false;
  }
  if (totalTargetVolume > 0.0)
  {
    // The bubbles share the target's volume in proportion to their own
    // targets (Foam Seed's TargetVolume) or their volumes.
    if (volumes.empty())
    {
      volumes = bubbleflow::FoamVolumes(foam);
    }
    ShareOut(volumes, totalTargetVolume);
  }
  return this->Internal->Simulation.SetFoamSurface(foam, volumes, error);
}

namespace
{
/// A temporal 3D field as single or separate 3D bubbles can follow it: Target
/// Motion's rigid track (unscaled) read from the field, or (`keyframed`)
/// fields in time with the Region model; false with `error`.
bool MovingTarget3D(vtkPolyData* input, vtkImageData* field, bool usePose, bool region,
  bubbleflow::RigidMotionTrack3D& track, double& poseTime, bool& keyframed, std::string& error)
{
  const char* works = " What works in 3D: one or several separate bubbles (Bubble Seed with Dimension 3) on "
                      "a still volume moved by Target Motion (KeyframeOffsets, KeyframeAngles about "
                      "RotationAxis, scales 1), on a series of volumes of one size (Hold or Linear, "
                      "ForceModel Region), or on a static 3D field (one time step).";
  keyframed = false;
  if (bubbleflow::IsFoamSurfaceInput(input))
  {
    error = std::string("The 3D DriverField input changes in time and the bubbles are a 3D foam (a film "
                        "surface with Regions); 3D foams do not follow a moving 3D target yet.") + works;
    return false;
  }
  if (!usePose || !bubbleflow::ReadMotionTrack3D(field->GetFieldData(), track, poseTime, error))
  {
    if (!error.empty())
    {
      return false;
    }
    if (!region)
    {
      error = std::string("The 3D DriverField input changes in time (a series of volumes, a morph) and "
                          "ForceModel is not Region; 3D fields in time are followed with the Region "
                          "model only: set ForceModel to Region.") + works;
      return false;
    }
    keyframed = true; // fields in time, held or blended
    return true;
  }
  if (!track.Unscaled())
  {
    error = std::string("The 3D target is scaled by Target Motion (KeyframeScales other than 1); a "
                        "scaled 3D target is not followed yet.") + works;
    return false;
  }
  return true;
}
} // namespace

bool vtkBubbleFlowFilter::ResetSurfaceSimulation(vtkPolyData* input, vtkImageData* field, bool temporal)
{
  Internals& I = *this->Internal;
  std::string error;
  const bubbleflow::InputDimension kind = bubbleflow::ClassifyBubbleInput(input, error);
  if (kind == bubbleflow::InputDimension::Curves)
  {
    int dims[3];
    field->GetDimensions(dims);
    vtkErrorMacro(<< "The bubbles are 2D loops but the DriverField input is a 3D volume (" << dims[0]
                  << " x " << dims[1] << " x " << dims[2]
                  << " points); a 3D field drives 3D bubbles. Use Bubble Seed with Dimension 3 on "
                     "the 3D target, or give a 2D target image.");
    return false;
  }
  if (kind == bubbleflow::InputDimension::Empty)
  {
    vtkErrorMacro(<< error);
    return false;
  }
  bubbleflow::RigidMotionTrack3D motion;
  double poseTime = 0.0;
  bool keyframed = false;
  if (temporal &&
    !MovingTarget3D(input, field, this->UseTargetMotionPose != 0, this->ForceModel == REGION, motion, poseTime,
      keyframed, error))
  {
    vtkErrorMacro(<< error);
    return false;
  }
  const bool followField = this->AreaMode == AREA_TARGET;
  auto field3D = std::make_shared<bubbleflow::FieldArrays3D>();
  if (!bubbleflow::FieldArrays3DFromImage(field, this->ForceModel, followField, *field3D, error))
  {
    vtkErrorMacro(<< error);
    return false;
  }
  I.Simulation.Reset(ParametersOf(this), this->StepsPerFrame);
  I.Keyframes = nullptr;
  I.Mode = Internals::TargetMode::None;
  if (!this->ApplyFilmParameters())
  {
    return false;
  }
  if (bubbleflow::IsFoamSurfaceInput(input))
  {
    const bool ok = this->LoadFoamSurface(input, followField ? field3D->TargetVolume : 0.0, error) &&
      I.Simulation.SetStaticField3D(std::move(field3D), error);
    if (!ok)
    {
      vtkErrorMacro(<< error);
      return false;
    }
    I.Simulation.Start(I.Frames);
    return true;
  }
  std::vector<std::string> warnings;
  bubbleflow::SurfaceMesh mesh;
  std::vector<double> seedVolumes;
  bool pointsKept = false;
  bool ok = bubbleflow::SurfaceFromPolyData(input, mesh, error, warnings, &seedVolumes, &pointsKept);
  for (const std::string& w : warnings)
  {
    vtkWarningMacro(<< w);
  }
  std::vector<double> volumes;
  if (ok && followField)
  {
    // Several closed surfaces share the target's volume in proportion to
    // the seed's TargetVolume cell array (Bubble Seed's part volumes), else
    // to their own volumes (as loops share a 2D target's area).
    volumes = seedVolumes.empty() ? bubbleflow::ComponentVolumes(mesh) : seedVolumes;
    ShareOut(volumes, field3D->TargetVolume);
  }
  if (ok && keyframed)
  {
    // Fields in time: the first one now, the others as the flow reaches them.
    auto keyframes = std::make_unique<bubbleflow::KeyframedSurfaceDrive>(I.FieldGrid,
      this->TargetInterpolation == LINEAR, this->RegionWidth, followField);
    ok = this->LoadSurface(input, volumes, mesh, pointsKept, error) &&
      keyframes->Insert(0, std::move(field3D), I.FieldGrid.At(0), error);
    if (ok)
    {
      I.Simulation.SetKeyframes3D(std::move(keyframes));
      I.Mode = Internals::TargetMode::Keyframed;
      I.Simulation.Start(I.Frames);
      return true;
    }
  }
  ok = ok && this->LoadSurface(input, volumes, mesh, pointsKept, error) &&
    I.Simulation.SetStaticField3D(std::move(field3D), error);
  if (!ok)
  {
    vtkErrorMacro(<< error);
    return false;
  }
  if (temporal)
  {
    I.Simulation.SetFieldMotion3D(motion, poseTime); // the still field, moved rigidly
    I.Mode = Internals::TargetMode::Rigid;
  }
  I.Simulation.Start(I.Frames);
  return true;
}

bool vtkBubbleFlowFilter::LoadBubbles(
  vtkPolyData* input, const bubbleflow::FieldArrays* staticField, bool temporal, bool followField)
{
  Internals& I = *this->Internal;
  std::string error;
  std::vector<std::string> warnings;
  auto report = [this, &warnings, &error](bool ok) {
    for (const std::string& w : warnings)
    {
      vtkWarningMacro(<< w);
    }
    if (!ok)
    {
      vtkErrorMacro(<< error);
    }
    return ok;
  };
  const bool haveField = staticField || temporal;
  switch (bubbleflow::ClassifyBubbleInput(input, error))
  {
    case bubbleflow::InputDimension::Empty:
      return report(false);
    case bubbleflow::InputDimension::Surface:
    {
      if (haveField)
      {
        error = "The bubbles are 3D surfaces but the DriverField input is a 2D image; a 2D field "
                "cannot drive a 3D bubble. Connect Image To Driver Field of a 3D target volume (a "
                ".vti mask, an image stack, or Surface To Target Volume of a mesh), or give 2D loops.";
        return report(false);
      }
      if (!this->ApplyFilmParameters())
      {
        return false;
      }
      if (bubbleflow::IsFoamSurfaceInput(input))
      {
        return report(this->LoadFoamSurface(input, 0.0, error));
      }
      bubbleflow::SurfaceMesh mesh;
      bool pointsKept = false;
      const bool ok = bubbleflow::SurfaceFromPolyData(input, mesh, error, warnings, nullptr, &pointsKept) &&
        this->LoadSurface(input, {}, mesh, pointsKept, error);
      return report(ok);
    }
    case bubbleflow::InputDimension::Curves:
      break;
  }

  if (input->GetCellData()->GetArray("Regions"))
  {
    // A film network: its own target areas, scaled to the field's total.
    bubbleflow::FoamNetwork net;
    if (!bubbleflow::NetworkFromPolyData(input, net, error))
    {
      return report(false);
    }
    if (followField && staticField)
    {
      ShareOut(net.TargetArea, staticField->TargetArea);
    }
    if (!I.Simulation.SetNetwork(net, error))
    {
      return report(false);
    }
    // A changing target: each bubble follows its share of the target's area
    // at the time, in proportion to its own TargetArea (Foam Seed's).
    return report(!(temporal && followField) ||
      I.Simulation.Foam().SetAreaShares(FoamShares(net.TargetArea), error));
  }

  std::vector<std::vector<Vec2>> loops;
  std::vector<double> seedAreas;
  if (!bubbleflow::LoopsFromPolyData(input, loops, error, warnings, &seedAreas))
  {
    return report(false);
  }
  report(true);
  warnings.clear(); // reported
  // Several bubbles share the target's area in proportion to the input's
  // TargetArea cell array (Bubble Seed's, e.g. one bubble per letter with
  // its letter's area) when every value is positive, else to their own areas.
  std::vector<double> weight(loops.size());
  bool seedWeights = seedAreas.size() == loops.size();
  for (double a : seedAreas)
  {
    seedWeights = seedWeights && a > 0.0 && std::isfinite(a);
  }
  double total = 0.0;
  for (std::size_t k = 0; k < loops.size(); ++k)
  {
    weight[k] = seedWeights ? seedAreas[k] : bubbleflow::SignedArea(loops[k]);
    total += weight[k];
  }
  if (loops.size() > 1)
  {
    // Separate bubbles as a network without junctions: the foam solver keeps
    // them from crossing and merges them into shared walls where they touch.
    // Under a changing target each follows its share of the target's area.
    std::vector<double> targets(loops.size(), 0.0);
    for (std::size_t k = 0; k < loops.size(); ++k)
    {
      targets[k] = followField && staticField ? weight[k] / total * staticField->TargetArea : 0.0;
    }
    if (!I.Simulation.SetNetwork(bubbleflow::NetworkFromLoops(loops, targets), error))
    {
      return report(false);
    }
    return report(!(temporal && followField) || I.Simulation.Foam().SetAreaShares(FoamShares(weight), error));
  }
  for (std::size_t k = 0; k < loops.size(); ++k)
  {
    const double share = loops.size() > 1 ? weight[k] / total : 1.0;
    if (temporal && followField)
    {
      I.Simulation.AddLoopFollowingTarget(loops[k], share);
    }
    else
    {
      I.Simulation.AddLoop(loops[k], followField ? share * staticField->TargetArea : 0.0);
    }
  }
  return true;
}

bool vtkBubbleFlowFilter::LoadFieldTime(vtkImageData* field)
{
  Internals& I = *this->Internal;
  using Mode = Internals::TargetMode;
  if (I.Simulation.Keyframes3D())
  {
    return this->LoadFieldTime3D(field);
  }
  std::size_t index = 0;
  if (I.Mode == Mode::Rigid || !I.FieldGrid.Find(I.FieldRequestTime, index))
  {
    return true; // nothing to load
  }
  if (I.Mode == Mode::Unknown ? index != 0 : I.Keyframes->HasField(index))
  {
    return true; // not the first field, or already loaded
  }
  auto arrays = std::make_shared<bubbleflow::FieldArrays>();
  if (!ReadField(this, field, I.Mode == Mode::Unknown, true, *arrays))
  {
    return false;
  }
  if (I.Mode == Mode::Keyframed)
  {
    I.Keyframes->Insert(index, std::move(arrays), I.WindowStart, I.WindowEnd);
    return true;
  }
  // The first field decides: Target Motion's rigid pose, or fields in time.
  bubbleflow::RigidMotionTrack track;
  double poseTime = 0.0;
  std::string error;
  if (this->UseTargetMotionPose &&
    bubbleflow::ReadMotionTrack(field->GetFieldData(), track, poseTime, error))
  {
    I.Simulation.SetTarget(
      std::make_unique<bubbleflow::RigidMotionTargetField>(std::move(arrays), poseTime, std::move(track)));
    I.Mode = Mode::Rigid;
    return true;
  }
  if (!error.empty())
  {
    vtkErrorMacro(<< error);
    return false;
  }
  auto keyframes = std::make_unique<bubbleflow::KeyframedTargetField>(I.FieldGrid,
    this->TargetInterpolation == LINEAR ? bubbleflow::KeyframedTargetField::Interpolation::Linear
                                        : bubbleflow::KeyframedTargetField::Interpolation::Hold,
    FieldCacheBudget);
  keyframes->Insert(0, std::move(arrays), I.FieldGrid.At(0), I.FieldGrid.At(0));
  I.Keyframes = keyframes.get();
  I.Simulation.SetTarget(std::move(keyframes));
  I.Mode = Mode::Keyframed;
  return true;
}

bool vtkBubbleFlowFilter::LoadFieldTime3D(vtkImageData* field)
{
  Internals& I = *this->Internal;
  bubbleflow::KeyframedSurfaceDrive* keyframes = I.Simulation.Keyframes3D();
  std::size_t index = 0;
  if (!I.FieldGrid.Find(I.FieldRequestTime, index) || keyframes->HasField(index))
  {
    return true; // nothing to load
  }
  std::string error;
  auto arrays = std::make_shared<bubbleflow::FieldArrays3D>();
  if (!bubbleflow::IsVolumeImage(field))
  {
    vtkErrorMacro(<< "The DriverField input at time " << I.FieldRequestTime
                  << " is a 2D image, its first time a 3D volume; every time of a 3D target series must "
                     "be a volume of the same size.");
    return false;
  }
  if (!bubbleflow::FieldArrays3DFromImage(field, this->ForceModel, this->AreaMode == AREA_TARGET, *arrays, error) ||
    !keyframes->Insert(index, std::move(arrays), I.FieldRequestTime, error))
  {
    vtkErrorMacro(<< "The DriverField input at time " << I.FieldRequestTime << ": " << error << ".");
    return false;
  }
  return true;
}
