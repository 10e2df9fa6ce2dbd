// BubbleFlow: 2D soap bubbles as closed curves. See BubbleSolver.h and METHOD.md.
#include "BubbleSolver.h"
#include "DriveSampler.h"
#include "LoopChecks.h"
#include "TargetField.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace bubbleflow
{

namespace
{
inline Vec2 Perp(Vec2 t)
{
  // Outward normal of a counter-clockwise edge direction.
  return { t.y, -t.x };
}

inline bool Finite(Vec2 a)
{
  return std::isfinite(a.x) && std::isfinite(a.y);
}

/// Unit outward vertex normal from the chord x_{i+1} - x_{i-1}: the
/// length-weighted mean of the two edge normals (zero for a zero chord).
inline Vec2 ChordNormal(Vec2 chord)
{
  const double len = Norm(chord);
  return len > 0.0 ? (1.0 / len) * Perp(chord) : Vec2{};
}

/// A loop that remeshes to more than this many times its starting vertex
/// count (and more than RunawayMinimumVertices) has wrinkled: the flow is
/// unstable with these parameters, and going on would only eat memory.
constexpr std::size_t RunawayGrowthFactor = 64;
constexpr std::size_t RunawayMinimumVertices = 100000;

/// Steps between two self-crossing checks (pinch-off, BubbleSolver.h step 5).
constexpr long long PinchOffInterval = 4;
// Cuts per pinch-off check. A loop squeezed by a new target crosses itself
// at a few places per check; a tangled loop (fuzzed input) could cross
// itself at thousands, each cut costing a self-intersection search. The
// rest waits for the next check, so the cost per step stays bounded.
constexpr std::size_t PinchOffMaxCuts = 8;
} // namespace

const char* LoopStatusMessage(LoopStatus s)
{
  switch (s)
  {
    case LoopStatus::Ok:
      return "ok";
    case LoopStatus::TooFewPoints:
      return "the loop has fewer than 3 distinct points";
    case LoopStatus::NonFinitePoint:
      return "the loop has a NaN or infinite coordinate";
    case LoopStatus::ZeroArea:
      return "the loop encloses no area (its points are collinear or it folds onto itself)";
  }
  return "unknown loop problem";
}

double SignedArea(const std::vector<Vec2>& x)
{
  // Relative to the first point: products of absolute coordinates far from
  // the origin would let rounding noise pass for area.
  const std::size_t n = x.size();
  if (n < 3)
  {
    return 0.0;
  }
  const Vec2 o = x[0];
  double a = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i)
  {
    a += Cross(x[i] - o, x[i + 1] - o);
  }
  return 0.5 * a;
}

double Perimeter(const std::vector<Vec2>& x)
{
  const std::size_t n = x.size();
  double p = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    p += Norm(x[(i + 1) % n] - x[i]);
  }
  return p;
}

Vec2 AreaCentroid(const std::vector<Vec2>& x)
{
  const std::size_t n = x.size();
  double a = 0.0, cx = 0.0, cy = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const Vec2 p = x[i];
    const Vec2 q = x[(i + 1) % n];
    const double c = Cross(p, q);
    a += c;
    cx += (p.x + q.x) * c;
    cy += (p.y + q.y) * c;
  }
  if (a == 0.0)
  {
    return { 0.0, 0.0 };
  }
  return { cx / (3.0 * a), cy / (3.0 * a) };
}

LoopStatus CleanLoop(std::vector<Vec2>& points, double tolerance)
{
  for (const Vec2& p : points)
  {
    if (!Finite(p))
    {
      return LoopStatus::NonFinitePoint;
    }
  }
  std::vector<Vec2> out;
  out.reserve(points.size());
  for (const Vec2& p : points)
  {
    if (out.empty() || Norm(p - out.back()) > tolerance)
    {
      out.push_back(p);
    }
  }
  while (out.size() > 1 && Norm(out.back() - out.front()) <= tolerance)
  {
    out.pop_back();
  }
  if (out.size() < 3)
  {
    return LoopStatus::TooFewPoints;
  }
  const double area = SignedArea(out);
  const double perim = Perimeter(out);
  if (!(std::abs(area) > 1e-12 * perim * perim))
  {
    return LoopStatus::ZeroArea;
  }
  if (area < 0.0)
  {
    std::reverse(out.begin(), out.end());
  }
  points.swap(out);
  return LoopStatus::Ok;
}

bool BubbleSolver::ValidateParameters(const SolverParameters& p, std::string& error)
{
  struct Rule
  {
    double Value;
    bool ZeroAllowed;
    const char* Message;
  };
  const Rule rules[] = {
    { p.TimeStep, false, "TimeStep must be a positive finite number of time units" },
    { p.SurfaceTension, true,
      "SurfaceTension must be finite and >= 0 (a negative tension makes every bubble unstable)" },
    { p.DrivingStrength, true, "DrivingStrength must be finite and >= 0" },
    { p.Attenuation, true, "Attenuation must be finite and >= 0 (a rate in 1/time)" },
    { p.EdgeLength, true, "EdgeLength must be finite and >= 0 (0 selects the mean initial edge length)" },
    { p.RegionWidth, false, "RegionWidth must be a positive finite length" },
    { p.LogEpsilon, false, "LogEpsilon must be positive and finite" },
    { p.CurvatureRefinement, true, "CurvatureRefinement must be finite and >= 0 (0 keeps edges uniform)" },
    { p.AreaRampTime, true, "AreaRampTime must be finite and >= 0" },
    { p.BlurAnnealTime, true, "BlurAnnealTime must be finite and >= 0 time units (0 turns the anneal off)" },
  };
  for (const Rule& r : rules)
  {
    if (!std::isfinite(r.Value) || r.Value < 0.0 || (!r.ZeroAllowed && r.Value == 0.0))
    {
      error = r.Message;
      return false;
    }
  }
  return true;
}

void BubbleSolver::AddLoop(const std::vector<Vec2>& points, double targetArea)
{
  BubbleLoop loop;
  loop.X = points;
  loop.V.assign(points.size(), Vec2{});
  loop.StartArea = SignedArea(points);
  loop.TargetArea = targetArea > 0.0 ? targetArea : loop.StartArea;
  loop.Curvature.assign(points.size(), 0.0);
  loop.Drive.assign(points.size(), Vec2{});
  loop.InitialVertexCount = points.size();
  this->LoopsData.push_back(std::move(loop));
  this->EdgeLength = 0.0; // re-resolved at the next step
}

void BubbleSolver::AddLoopFollowingTarget(const std::vector<Vec2>& points, double share)
{
  this->AddLoop(points, 0.0);
  this->LoopsData.back().FollowsTarget = true;
  this->LoopsData.back().AreaShare = share > 0.0 && std::isfinite(share) ? share : 1.0;
}

void BubbleSolver::Clear()
{
  this->LoopsData.clear();
  this->CurrentTime = 0.0;
  this->Steps = 0;
  this->PinchOffs = 0;
  this->EdgeLength = 0.0;
  this->InitialScale = 0.0;
  this->Error.clear();
}

double BubbleSolver::CurrentTargetArea(std::size_t k) const
{
  return this->TargetAreaAt(k, this->CurrentTime);
}

double BubbleSolver::TargetAreaAt(std::size_t k, double t) const
{
  const BubbleLoop& loop = this->LoopsData[k];
  const double T = this->Params.AreaRampTime;
  if (loop.FollowsTarget && this->Target)
  {
    // RampedArea is affine in its start area: a share of it ramps from this
    // loop's own start to its share of the target's area (a share of 1 is
    // exact: x / 1 and 1 * x are x).
    const double s = loop.AreaShare;
    return s * this->Target->RampedArea(t, loop.StartArea / s, T);
  }
  if (T <= 0.0 || t >= T)
  {
    return loop.TargetArea;
  }
  const double s = std::max(0.0, t / T);
  const double smooth = s * s * (3.0 - 2.0 * s);
  return loop.StartArea + (loop.TargetArea - loop.StartArea) * smooth;
}

double BubbleSolver::FineBlurWeightAt(double t) const
{
  const double T = this->Params.BlurAnnealTime;
  if (!(T > 0.0) || t >= T)
  {
    return 1.0;
  }
  const double s = std::max(0.0, t / T);
  return s * s * (3.0 - 2.0 * s);
}

using detail::DriveSampler;

void BubbleSolver::ComputeDrive(BubbleLoop& loop, std::vector<double>* edgeLengths, bool curvature) const
{
  const std::vector<Vec2>& x = loop.X;
  const std::size_t n = x.size();
  loop.Drive.resize(n);
  loop.Curvature.resize(n);
  if (edgeLengths)
  {
    edgeLengths->resize(n);
  }
  TargetFrame frame;
  const bool haveFrame = this->Target && this->Params.DrivingStrength > 0.0 &&
    this->Target->FrameAt(this->CurrentTime, frame);
  const DriveSampler sampler(this->Params, this->Target ? nullptr : this->Field,
    haveFrame ? &frame : nullptr, this->FineBlurWeightAt(this->CurrentTime));
  Vec2 ePrev = x[0] - x[n - 1];
  double lp = Norm(ePrev);
  for (std::size_t i = 0; i < n; ++i)
  {
    const Vec2 eNext = x[i + 1 == n ? 0 : i + 1] - x[i];
    const double ln = Norm(eNext);
    const Vec2 chord = eNext + ePrev; // x_{i+1} - x_{i-1}: its perpendicular is the normal
    if (edgeLengths)
    {
      (*edgeLengths)[i] = ln;
    }
    // Discrete curvature (positive where convex): turning of the unit tangents
    // over the dual length. An output only; the step does not need it.
    if (curvature)
    {
      if (lp > 0.0 && ln > 0.0)
      {
        const Vec2 dt = (1.0 / ln) * eNext - (1.0 / lp) * ePrev;
        loop.Curvature[i] = -Dot(dt, ChordNormal(chord)) / (0.5 * (lp + ln));
      }
      else
      {
        loop.Curvature[i] = 0.0;
      }
    }
    ePrev = eNext;
    lp = ln;
    loop.Drive[i] = sampler.Drive(x[i], chord);
  }
}

void BubbleSolver::UpdateDiagnostics()
{
  for (BubbleLoop& loop : this->LoopsData)
  {
    this->ComputeDrive(loop, nullptr, true);
  }
}

BubbleSolver::Status BubbleSolver::Step()
{
  std::string err;
  if (!ValidateParameters(this->Params, err))
  {
    this->Error = err;
    return Status::BadParameters;
  }
  TargetFrame frame;
  for (double t : { this->CurrentTime, this->CurrentTime + this->Params.TimeStep })
  {
    if (this->Target && !this->Target->FrameAt(t, frame))
    {
      this->Error = "the target's field for t = " + std::to_string(t) + " is not loaded";
      return Status::MissingField;
    }
  }
  if (this->EdgeLength <= 0.0)
  {
    if (this->Params.EdgeLength > 0.0)
    {
      this->EdgeLength = this->Params.EdgeLength;
    }
    else
    {
      double total = 0.0;
      std::size_t count = 0;
      for (const BubbleLoop& l : this->LoopsData)
      {
        total += Perimeter(l.X);
        count += l.X.size();
      }
      this->EdgeLength = count > 0 ? total / static_cast<double>(count) : 0.0;
    }
    double scale = 0.0;
    for (const BubbleLoop& l : this->LoopsData)
    {
      scale = std::max(scale, Perimeter(l.X));
    }
    const Grid2D* grid = this->Target ? this->Target->ReferenceGrid() : (this->Field ? &this->Field->Grid : nullptr);
    if (grid)
    {
      const Grid2D& g = *grid;
      scale = std::max(scale, std::abs(g.nx * g.spacing[0]) + std::abs(g.ny * g.spacing[1]));
    }
    this->InitialScale = scale;
  }
  for (std::size_t k = 0; k < this->LoopsData.size(); ++k)
  {
    const Status st = this->StepLoop(k);
    if (st != Status::Ok)
    {
      return st;
    }
  }
  ++this->Steps;
  this->CurrentTime = static_cast<double>(this->Steps) * this->Params.TimeStep;
  return Status::Ok;
}

BubbleSolver::Status BubbleSolver::StepLoop(std::size_t k)
{
  BubbleLoop& loop = this->LoopsData[k];
  const SolverParameters& p = this->Params;
  if (p.Remesh)
  {
    this->RemeshLoop(loop);
  }
  const std::size_t n = loop.X.size();
  if (n > std::max(RunawayMinimumVertices, RunawayGrowthFactor * loop.InitialVertexCount))
  {
    this->Error = "bubble " + std::to_string(k) + " wrinkled into " + std::to_string(n) +
      " vertices (from " + std::to_string(loop.InitialVertexCount) +
      "): the flow is unstable with these parameters; raise Attenuation or SurfaceTension, or lower "
      "DrivingStrength or TimeStep";
    return Status::Runaway;
  }
  if (n < 3)
  {
    this->Error = "a bubble lost all but fewer than 3 vertices";
    return Status::Runaway;
  }
  std::vector<double>& len = this->ScratchT;
  this->ComputeDrive(loop, &len, false);

  this->SolveTension(loop);
  double area = 0.0;
  const double d = this->AreaCorrection(k, area);
  loop.LastCorrection = d;
  const Status st = this->MoveLoop(loop, d, area);
  // Pinch-off (step 5) every PinchOffInterval steps: the check costs about
  // as much as a step, and an inverted lobe formed in between has had only a
  // few steps to grow when it is cut off.
  if (st == Status::Ok && (this->Steps + 1) % PinchOffInterval == 0)
  {
    this->PinchOff(k);
  }
  return st;
}

bool BubbleSolver::PinchOff(std::size_t k)
{
  BubbleLoop& loop = this->LoopsData[k];
  if (!LoopCrossesItselfFast(loop.X))
  {
    return false;
  }
  std::vector<LoopPiece> pieces = SplitAtSelfCrossings(loop.X, loop.V, PinchOffMaxCuts);
  std::size_t best = pieces.size();
  for (std::size_t i = 0; i < pieces.size(); ++i)
  {
    if (pieces[i].Area > 0.0 && pieces[i].X.size() >= 3 &&
      (best == pieces.size() || pieces[i].Area > pieces[best].Area))
    {
      best = i;
    }
  }
  if (best == pieces.size())
  {
    return false; // no piece of positive area: leave the loop as it is
  }
  loop.X.swap(pieces[best].X);
  loop.V.swap(pieces[best].V);
  if (loop.V.size() != loop.X.size())
  {
    loop.V.assign(loop.X.size(), Vec2{});
  }
  loop.Curvature.assign(loop.X.size(), 0.0);
  loop.Drive.assign(loop.X.size(), Vec2{});
  ++this->PinchOffs;
  return true;
}

namespace
{
/// Solves the cyclic tridiagonal system (sub-diagonal a, diagonal b,
/// super-diagonal c, corners a[0] and c[n-1]) for the right-hand sides rx
/// and ry, by Thomas' algorithm and Sherman-Morrison: the result into xs.
/// b, rx and ry are overwritten; u and cp are scratch.
void SolveCyclicTridiagonal(const std::vector<double>& a, std::vector<double>& b,
  const std::vector<double>& c, std::vector<double>& rx, std::vector<double>& ry,
  std::vector<double>& u, std::vector<double>& cp, std::vector<Vec2>& xs)
{
  const std::size_t n = b.size();
  const double alpha = c[n - 1]; // row n-1, column 0
  const double beta = a[0];      // row 0, column n-1
  const double gamma = -b[0];
  std::vector<double>& bb = b; // modified in place: b is not needed afterwards
  bb[0] -= gamma;
  bb[n - 1] -= alpha * beta / gamma;
  u.resize(n);
  u[0] = gamma;
  // Thomas forward sweep on three right-hand sides.
  cp.resize(n);
  cp[0] = c[0] / bb[0];
  rx[0] /= bb[0];
  ry[0] /= bb[0];
  u[0] /= bb[0];
  for (std::size_t i = 1; i < n; ++i)
  {
    const double denom = bb[i] - a[i] * cp[i - 1];
    const double inv = 1.0 / denom;
    cp[i] = c[i] * inv;
    rx[i] = (rx[i] - a[i] * rx[i - 1]) * inv;
    ry[i] = (ry[i] - a[i] * ry[i - 1]) * inv;
    u[i] = ((i + 1 == n ? alpha : 0.0) - a[i] * u[i - 1]) * inv;
  }
  for (std::size_t i = n - 1; i-- > 0;)
  {
    rx[i] -= cp[i] * rx[i + 1];
    ry[i] -= cp[i] * ry[i + 1];
    u[i] -= cp[i] * u[i + 1];
  }
  const double denom = 1.0 + u[0] + beta * u[n - 1] / gamma;
  const double fx = (rx[0] + beta * rx[n - 1] / gamma) / denom;
  const double fy = (ry[0] + beta * ry[n - 1] / gamma) / denom;
  for (std::size_t i = 0; i < n; ++i)
  {
    xs[i] = { rx[i] - fx * u[i], ry[i] - fy * u[i] };
  }
}
} // namespace

void BubbleSolver::SolveTension(const BubbleLoop& loop)
{
  const SolverParameters& p = this->Params;
  const std::vector<Vec2>& x = loop.X;
  const std::vector<Vec2>& v = loop.V;
  const std::size_t n = x.size();
  std::vector<double>& len = this->ScratchT;
  const double dt = p.TimeStep;
  const double s = p.SurfaceTension * dt * dt;

  // Semi-implicit tension: (I - dt^2 sigma L) x* = x + dt v + dt^2 a_drive,
  // with L the discrete length gradient over lumped masses, frozen at x.
  // A cyclic tridiagonal system, solved by Thomas + Sherman-Morrison.
  std::vector<double>& a = this->ScratchA; // sub-diagonal (x_{i-1})
  std::vector<double>& b = this->ScratchB; // diagonal
  std::vector<double>& c = this->ScratchC; // super-diagonal (x_{i+1})
  a.resize(n);
  b.resize(n);
  c.resize(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    if (!(len[i] > 0.0))
    {
      len[i] = std::numeric_limits<double>::min() * 1e10 + this->EdgeLength * 1e-9;
    }
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    const double lPrev = len[i == 0 ? n - 1 : i - 1];
    const double lNext = len[i];
    // a = -s / (lPrev m), c = -s / (lNext m), m = (lPrev + lNext) / 2, with
    // one division
    const double k = -2.0 * s / (lPrev * lNext * (lPrev + lNext));
    a[i] = k * lNext;
    c[i] = k * lPrev;
    b[i] = 1.0 - a[i] - c[i];
  }
  // Right-hand sides: x and y components, and the Sherman-Morrison vector u.
  std::vector<double>& rx = this->ScratchR;
  std::vector<double>& ry = this->ScratchS;
  rx.resize(n);
  ry.resize(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    const Vec2 r = x[i] + dt * v[i] + (dt * dt) * loop.Drive[i];
    rx[i] = r.x;
    ry[i] = r.y;
  }
  std::vector<Vec2>& xs = this->ScratchXs;
  xs.resize(n);
  if (s > 0.0)
  {
    SolveCyclicTridiagonal(a, b, c, rx, ry, this->ScratchU, this->ScratchCP, xs);
  }
  else
  {
    for (std::size_t i = 0; i < n; ++i)
    {
      xs[i] = { rx[i], ry[i] };
    }
  }
}

double BubbleSolver::AreaCorrection(std::size_t k, double& area)
{
  const std::vector<Vec2>& xs = this->ScratchXs;
  const std::size_t n = xs.size();
  const double dt = this->Params.TimeStep;
  // Exact area correction along unit vertex normals: A(d) = A + B d + C d^2.
  std::vector<Vec2>& nrm = this->ScratchN;
  nrm.resize(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    nrm[i] = ChordNormal(xs[i + 1 == n ? 0 : i + 1] - xs[i == 0 ? n - 1 : i - 1]);
  }
  // Sums relative to xs[0] (translation-invariant, exact for a closed loop)
  // so that precision does not depend on the distance to the origin.
  double A = 0.0, B = 0.0, C = 0.0;
  const Vec2 o = xs[0];
  for (std::size_t i = 0; i < n; ++i)
  {
    const std::size_t j = i + 1 == n ? 0 : i + 1;
    const Vec2 pi = xs[i] - o, pj = xs[j] - o;
    A += Cross(pi, pj);
    B += Cross(pi, nrm[j]) + Cross(nrm[i], pj);
    C += Cross(nrm[i], nrm[j]);
  }
  A *= 0.5;
  B *= 0.5;
  C *= 0.5;
  const double target = this->TargetAreaAt(k, this->CurrentTime + dt);
  const double dA = target - A;
  double d = 0.0;
  const double disc = B * B + 4.0 * C * dA;
  if (B > 0.0 && disc >= 0.0)
  {
    d = 2.0 * dA / (B + std::sqrt(disc)); // root nearest zero, no cancellation
  }
  else if (B != 0.0)
  {
    d = dA / B; // first order fallback (folded curve)
  }
  area = A;
  return d;
}

BubbleSolver::Status BubbleSolver::MoveLoop(BubbleLoop& loop, double d, double area)
{
  const SolverParameters& p = this->Params;
  const double dt = p.TimeStep;
  const std::vector<Vec2>& xs = this->ScratchXs;
  const std::vector<Vec2>& nrm = this->ScratchN;
  std::vector<Vec2>& x = loop.X;
  std::vector<Vec2>& v = loop.V;
  const std::size_t n = x.size();
  // Feed-forward: damp the velocity relative to the target's own, exactly
  // over the step: v = u_T + damp ((x_new - x) / dt - u_T), u_T at x_new and
  // the end of the step.
  TargetFrame next;
  const bool feedForward = this->Target && p.TargetVelocityFeedForward && p.Attenuation > 0.0 &&
    this->Target->FrameAt(this->CurrentTime + dt, next) && next.HasVelocity();
  const double damp = std::exp(-p.Attenuation * dt);
  const double limit = 1e6 * std::max(this->InitialScale, 1e-300);
  for (std::size_t i = 0; i < n; ++i)
  {
    const Vec2 xn = xs[i] + d * nrm[i];
    if (!Finite(xn))
    {
      this->Error = "the simulation produced a NaN or infinite position; lower TimeStep, DrivingStrength "
                    "or SurfaceTension";
      return Status::NonFinite;
    }
    if (std::abs(xn.x) > limit || std::abs(xn.y) > limit)
    {
      this->Error = "a bubble ran away (a vertex moved beyond a million times the scene size); "
                    "lower TimeStep or DrivingStrength";
      return Status::Runaway;
    }
    v[i] = (damp / dt) * (xn - x[i]);
    if (feedForward)
    {
      v[i] = v[i] + (1.0 - damp) * next.Velocity(xn);
    }
    x[i] = xn;
  }
  if (!std::isfinite(area) || !std::isfinite(d))
  {
    this->Error = "the area correction failed (non-finite area); lower TimeStep";
    return Status::NonFinite;
  }
  return Status::Ok;
}

} // namespace bubbleflow
