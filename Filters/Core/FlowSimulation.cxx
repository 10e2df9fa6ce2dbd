// BubbleFlow: a bubble simulation over frames with its time cache. See FlowSimulation.h.
#include "FlowSimulation.h"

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
  this->Solver_ = BubbleSolver();
  this->Solver_.SetParameters(p);
}

void FlowSimulation::SetStaticField(std::shared_ptr<const FieldArrays> field)
{
  this->StaticField = std::move(field);
  this->StaticView = this->StaticField ? this->StaticField->View() : DriverFieldView();
  this->Attach(this->Solver_);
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

void FlowSimulation::Attach(BubbleSolver& solver) const
{
  solver.SetField(this->StaticField ? &this->StaticView : nullptr);
  solver.SetTarget(this->TargetField.get());
}

void FlowSimulation::AddLoop(const std::vector<Vec2>& points, double targetArea)
{
  this->Solver_.AddLoop(points, targetArea);
}

void FlowSimulation::AddLoopFollowingTarget(const std::vector<Vec2>& points)
{
  this->Solver_.AddLoopFollowingTarget(points);
}

void FlowSimulation::Start(int numberOfFrames)
{
  std::size_t vertices = 0;
  for (const BubbleLoop& loop : this->Solver_.Loops())
  {
    vertices += loop.X.size();
  }
  const double perFrame = std::max<double>(1.0, static_cast<double>(vertices));
  this->Interval = std::max(1,
    static_cast<int>(std::ceil(perFrame * (std::max(0, numberOfFrames) + 1) / SnapshotBudget)));
  this->Snapshots.clear();
  this->Snapshots[0] = this->Solver_;
  this->CurrentFrame = 0;
}

bool FlowSimulation::NeedsField(double t0, double t1, Result& result) const
{
  double time = 0.0;
  if (!this->TargetField ||
    !this->TargetField->NeedsField(t0, t1, this->Solver_.GetParameters().AreaRampTime, time))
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
  const double dt = this->Solver_.GetParameters().TimeStep;
  const long long stepsNeeded = static_cast<long long>(frame - this->CurrentFrame) * this->Steps;
  long long done = 0;
  const long long progressEvery = std::max<long long>(1, stepsNeeded / 50);
  while (this->CurrentFrame < frame)
  {
    const double t0 = this->Solver_.Time();
    const double t1 = static_cast<double>(this->Solver_.StepCount() + this->Steps) * dt;
    if (this->NeedsField(t0, t1, result))
    {
      return result;
    }
    for (int s = 0; s < this->Steps; ++s)
    {
      const BubbleSolver::Status st = this->Solver_.Step();
      if (st != BubbleSolver::Status::Ok)
      {
        result.Status = Result::State::Failed;
        result.Error = this->Solver_.LastError();
        result.Step = this->Solver_.StepCount();
        result.Time = this->Solver_.Time();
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
  const double t = this->Solver_.Time();
  if (this->NeedsField(t, t, result))
  {
    return result;
  }
  result.Status = Result::State::Done;
  return result;
}

} // namespace bubbleflow
