// BubbleFlow: a bubble simulation over frames with its time cache. See FlowSimulation.h.
#include "FlowSimulation.h"

#include "FoamSurfaceContact.h"
#include "FoamSurfaceFromSurfaces.h"

#include <algorithm>
#include <cmath>

namespace bubbleflow
{

void FlowSimulation::Reset(const SolverParameters& p, int stepsPerFrame)
{
  this->Snapshots.clear();
  this->CurrentFrame = 0;
  this->Interval = 1;
  this->Steps = std::max(1, stepsPerFrame);
  this->StaticField.reset();
  this->StaticView = DriverFieldView();
  this->TargetField.reset();
  this->Field3D.reset();
  this->Moving3D.reset();
  this->Keyframed3D.reset();
  this->Drive3D = SurfaceRegionDrive();
  BubbleSolver solver;
  solver.SetParameters(p);
  this->Solver_ = std::move(solver);
}

const SolverParameters& FlowSimulation::Parameters() const
{
  return std::visit([](const auto& s) -> const SolverParameters& { return s.GetParameters(); }, this->Solver_);
}

bool FlowSimulation::SetNetwork(const FoamNetwork& net, std::string& error)
{
  FoamSolver solver;
  solver.SetParameters(this->Parameters());
  if (!solver.SetNetwork(net, error))
  {
    return false;
  }
  this->Solver_ = std::move(solver);
  this->Attach(this->Solver_);
  return true;
}

bool FlowSimulation::SetSurface(
  const SurfaceMesh& mesh, const std::vector<double>& targetVolumes, std::string& error)
{
  SurfaceSolver solver;
  solver.SetParameters(this->Parameters());
  solver.SetFilmParameters(this->Film);
  if (!solver.SetSurface(mesh, targetVolumes, error))
  {
    return false;
  }
  this->Solver_ = std::move(solver);
  this->Attach(this->Solver_);
  return true;
}

bool FlowSimulation::SetFoamSurface(
  const FoamSurface& foam, const std::vector<double>& targetVolumes, std::string& error)
{
  FoamSurfaceSolver solver;
  solver.SetParameters(this->Parameters());
  solver.SetFilmParameters(this->Film);
  if (!solver.SetFoam(foam, targetVolumes, error))
  {
    return false;
  }
  this->Solver_ = std::move(solver);
  this->Attach(this->Solver_);
  return true;
}

bool FlowSimulation::FoamIfTouching(std::string& error)
{
  auto* surfaces = std::get_if<SurfaceSolver>(&this->Solver_);
  if (!surfaces)
  {
    return true;
  }
  const SolverParameters& p = surfaces->GetParameters();
  const double L = p.EdgeLength > 0.0 ? p.EdgeLength : surfaces->ResolvedEdgeLength();
  if (!SurfacesTouch(surfaces->Surface(), kContactGap * L))
  {
    return true;
  }
  FoamSurfaceSolver foam;
  foam.SetParameters(p);
  foam.SetDrive(this->SurfaceDrivePointer());
  if (!foam.ContinueSurfaces(*surfaces, error))
  {
    error = "two 3D bubbles touched but could not become a foam: " + error;
    return false;
  }
  this->Solver_ = std::move(foam);
  return true;
}

std::size_t FlowSimulation::VertexCount() const
{
  switch (this->Kind())
  {
    case Representation::Foam3D:
      return this->Foam3D().Foam().X.size();
    case Representation::Network:
      return this->Foam().Network().X.size();
    case Representation::Surface:
      return this->Surface().Surface().X.size();
    case Representation::Loops:
      break;
  }
  std::size_t vertices = 0;
  for (const BubbleLoop& loop : this->Solver().Loops())
  {
    vertices += loop.X.size();
  }
  return vertices;
}

void FlowSimulation::SetStaticField(std::shared_ptr<const FieldArrays> field)
{
  this->StaticField = std::move(field);
  this->StaticView = this->StaticField ? this->StaticField->View() : DriverFieldView();
  this->Attach(this->Solver_);
}

bool FlowSimulation::SetStaticField3D(std::shared_ptr<const FieldArrays3D> field, std::string& error)
{
  this->Field3D.reset();
  this->Moving3D.reset();
  this->Drive3D = SurfaceRegionDrive();
  if (field)
  {
    auto data = [](const std::vector<float>& v) { return v.empty() ? nullptr : v.data(); };
    SurfaceFieldArrays arrays;
    arrays.SignedDistance = data(field->SignedDistance);
    arrays.Field = data(field->Field);
    arrays.GradientX = data(field->GradientX);
    arrays.GradientY = data(field->GradientY);
    arrays.GradientZ = data(field->GradientZ);
    if (!this->Drive3D.SetFields(field->Grid, arrays, this->Parameters(), error))
    {
      this->Drive3D = SurfaceRegionDrive();
      return false;
    }
    this->Field3D = std::move(field);
  }
  this->Attach(this->Solver_);
  return true;
}

void FlowSimulation::SetFieldMotion3D(const RigidMotionTrack3D& track, double referenceTime)
{
  this->Moving3D = std::make_unique<MovingSurfaceDrive>(&this->Drive3D, track, referenceTime);
  this->Attach(this->Solver_);
  for (auto& s : this->Snapshots)
  {
    this->Attach(s.second);
  }
}

void FlowSimulation::SetKeyframes3D(std::unique_ptr<KeyframedSurfaceDrive> keyframes)
{
  this->Keyframed3D = std::move(keyframes);
  this->Attach(this->Solver_);
  for (auto& s : this->Snapshots)
  {
    this->Attach(s.second);
  }
}

const SurfaceDrive* FlowSimulation::SurfaceDrivePointer() const
{
  if (this->Keyframed3D)
  {
    return this->Keyframed3D.get();
  }
  if (!this->Field3D)
  {
    return nullptr;
  }
  return this->Moving3D ? static_cast<const SurfaceDrive*>(this->Moving3D.get()) : &this->Drive3D;
}

void FlowSimulation::SetTarget(std::unique_ptr<TargetFieldProvider> target)
{
  this->TargetField = std::move(target);
  this->Attach(this->Solver_);
  for (auto& s : this->Snapshots)
  {
    this->Attach(s.second);
  }
}

void FlowSimulation::Attach(AnySolver& solver) const
{
  const DriverFieldView* field = this->StaticField ? &this->StaticView : nullptr;
  if (auto* curve = std::get_if<BubbleSolver>(&solver))
  {
    curve->SetField(field);
    curve->SetTarget(this->TargetField.get());
  }
  else if (auto* foam = std::get_if<FoamSolver>(&solver))
  {
    foam->SetField(field);
    foam->SetTarget(this->TargetField.get());
  }
  else if (auto* surface = std::get_if<SurfaceSolver>(&solver))
  {
    // Surfaces take only a 3D field (the filter refuses a 2D one).
    surface->SetDrive(this->SurfaceDrivePointer());
  }
  else if (auto* foam3d = std::get_if<FoamSurfaceSolver>(&solver))
  {
    foam3d->SetDrive(this->SurfaceDrivePointer());
  }
}

void FlowSimulation::AddLoop(const std::vector<Vec2>& points, double targetArea)
{
  this->Solver().AddLoop(points, targetArea);
}

void FlowSimulation::AddLoopFollowingTarget(const std::vector<Vec2>& points, double share)
{
  this->Solver().AddLoopFollowingTarget(points, share);
}

void FlowSimulation::Start(int numberOfFrames)
{
  const double perFrame = std::max<double>(1.0, static_cast<double>(this->VertexCount()));
  this->Interval = std::max(1,
    static_cast<int>(std::ceil(perFrame * (std::max(0, numberOfFrames) + 1) / SnapshotBudget)));
  this->Snapshots.clear();
  this->Snapshots[0] = this->Solver_;
  this->CurrentFrame = 0;
}

bool FlowSimulation::NeedsField(double t0, double t1, Result& result) const
{
  double time = 0.0;
  const bool needs3D = this->Keyframed3D && this->Keyframed3D->NeedsField(t0, t1, this->Parameters().AreaRampTime, time);
  if (!needs3D && (!this->TargetField ||
    !this->TargetField->NeedsField(t0, t1, this->Parameters().AreaRampTime, time)))
  {
    return false;
  }
  result.Status = Result::State::NeedField;
  result.FieldTime = time;
  result.WindowStart = t0;
  result.WindowEnd = t1;
  return true;
}

FlowSimulation::Result FlowSimulation::AdvanceTo(int frame, const Callbacks& callbacks)
{
  Result result;
  if (frame < this->CurrentFrame)
  {
    auto it = this->Snapshots.upper_bound(frame);
    --it; // frame 0 is always stored
    this->Solver_ = it->second;
    this->CurrentFrame = it->first;
  }
  const double dt = this->Parameters().TimeStep;
  auto timeOf = [](const auto& s) { return s.Time(); };
  auto stepCountOf = [](const auto& s) { return s.StepCount(); };
  const long long stepsNeeded = static_cast<long long>(frame - this->CurrentFrame) * this->Steps;
  long long done = 0;
  const long long progressEvery = std::max<long long>(1, stepsNeeded / 50);
  while (this->CurrentFrame < frame)
  {
    const double t0 = std::visit(timeOf, this->Solver_);
    const double t1 = static_cast<double>(std::visit(stepCountOf, this->Solver_) + this->Steps) * dt;
    if (this->NeedsField(t0, t1, result))
    {
      return result;
    }
    for (int s = 0; s < this->Steps; ++s)
    {
      BubbleSolver::Status st = std::visit([](auto& solver) { return solver.Step(); }, this->Solver_);
      if (st == BubbleSolver::Status::Ok && !this->FoamIfTouching(result.Error))
      {
        st = BubbleSolver::Status::NonFinite;
      }
      ++result.StepsTaken;
      if (st != BubbleSolver::Status::Ok)
      {
        result.Status = Result::State::Failed;
        if (result.Error.empty())
        {
          result.Error = std::visit([](const auto& solver) { return solver.LastError(); }, this->Solver_);
        }
        result.Step = std::visit(stepCountOf, this->Solver_);
        result.Time = std::visit(timeOf, this->Solver_);
        return result;
      }
      if (++done % progressEvery == 0 && callbacks.Progress)
      {
        callbacks.Progress(static_cast<double>(done) / static_cast<double>(stepsNeeded));
      }
    }
    ++this->CurrentFrame;
    if (this->CurrentFrame % this->Interval == 0)
    {
      this->Snapshots[this->CurrentFrame] = this->Solver_;
    }
    if (callbacks.Abort && callbacks.Abort())
    {
      result.Status = Result::State::Aborted;
      return result;
    }
  }
  // The output's diagnostics (DrivingForce) read the target at this frame.
  const double t = std::visit(timeOf, this->Solver_);
  if (this->NeedsField(t, t, result))
  {
    return result;
  }
  result.Status = Result::State::Done;
  return result;
}

} // namespace bubbleflow
