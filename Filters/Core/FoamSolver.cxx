/**
 * @file FoamSolver.cxx
 * @brief The step of the foam solver: drive, semi-implicit tension over the
 * whole network, the exact area correction of every bubble, and the move.
 * Remeshing is in FoamRemesh.cxx, T1 transitions in FoamTopology.cxx.
 */
#include "FoamSolver.h"
#include "DriveSampler.h"
#include "FoamGeometry.h"
#include "TargetField.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <limits>

namespace bubbleflow
{

using detail::ApplyPressure;
using detail::AreaGradients;
using detail::ChordNormal;
using detail::DriveSampler;
using detail::GramMatrix;
using detail::JunctionGradient;
using detail::LumpedMasses;
using detail::NodeMasses;
using detail::Perp;

namespace
{
inline bool Finite(Vec2 a)
{
  return std::isfinite(a.x) && std::isfinite(a.y);
}

/// As BubbleSolver: a network remeshed to this many times its starting
/// vertex count (and beyond the minimum) has wrinkled.
constexpr std::size_t RunawayGrowthFactor = 64;
constexpr std::size_t RunawayMinimumVertices = 100000;

/// Steps between two pinch-off checks, as BubbleSolver's.
constexpr long long PinchOffInterval = 4;

/// Conjugate gradients stop when the residual of both coordinates is below
/// this fraction of the right-hand side (the tension force), or after
/// TensionMaxIterations (far more than the ~ sqrt(condition) needed).
constexpr double TensionTolerance = 1e-12;
constexpr int TensionMaxIterations = 2000;

/// Area correction: Newton steps until every |A - A_0| <= AreaTolerance A_0.
constexpr double AreaTolerance = 1e-13;
constexpr int AreaMaxIterations = 8;

constexpr std::size_t NoVertex = std::numeric_limits<std::size_t>::max();

} // namespace

bool FoamSolver::SetNetwork(const FoamNetwork& net, std::string& error)
{
  if (!ValidateNetwork(net, error))
  {
    return false;
  }
  this->Net = net;
  if (this->Net.V.size() != this->Net.X.size())
  {
    this->Net.V.assign(this->Net.X.size(), Vec2{});
  }
  this->StartArea = RegionAreas(this->Net);
  this->Shares.clear();
  this->CurvatureData.assign(this->Net.X.size(), 0.0);
  this->DriveData.assign(this->Net.X.size(), Vec2{});
  this->Lambda.assign(this->Net.RegionCount(), 0.0);
  this->LambdaTimeStep = 0.0;
  this->CurrentTime = 0.0;
  this->Steps = 0;
  this->T1s = 0;
  this->Merges = 0;
  this->PinchOffs = 0;
  this->Zips = 0;
  this->EdgeLength = 0.0;
  this->InitialScale = 0.0;
  this->InitialVertexCount = this->Net.X.size();
  this->Orphans = false;
  this->Resting = false;
  this->Residual = -1.0;
  this->RelaxDt = 0.0;
  this->RelaxDtMax = 0.0;
  this->RelaxLength = 0.0;
  this->RelaxIterations = 0;
  this->RelaxRestarts = 0;
  this->Error.clear();
  return true;
}

bool FoamSolver::SetAreaShares(const std::vector<double>& shares, std::string& error)
{
  if (shares.size() != this->Net.RegionCount())
  {
    error = "the foam has " + std::to_string(this->Net.RegionCount()) + " bubbles but " +
      std::to_string(shares.size()) + " area shares were given; give one share per bubble";
    return false;
  }
  for (std::size_t r = 0; r < shares.size(); ++r)
  {
    if (!(shares[r] > 0.0) || !std::isfinite(shares[r]))
    {
      error = "bubble " + std::to_string(r) + " has area share " + std::to_string(shares[r]) +
        "; every share of the target's area must be positive and finite";
      return false;
    }
  }
  this->Shares = shares;
  return true;
}

double FoamSolver::CurrentTargetArea(int region) const
{
  return this->TargetAreaAt(region, this->CurrentTime);
}

double FoamSolver::TargetAreaAt(int region, double t) const
{
  if (region < 0 || static_cast<std::size_t>(region) >= this->Net.RegionCount())
  {
    return 0.0;
  }
  const double T = this->Params.AreaRampTime;
  if (this->Target && !this->Shares.empty())
  {
    // As BubbleSolver::TargetAreaAt: RampedArea is affine in its start area,
    // so a share of it ramps from this bubble's own start to its share.
    const double s = this->Shares[region];
    return s * this->Target->RampedArea(t, this->StartArea[region] / s, T);
  }
  const double target = this->Net.TargetArea[region];
  if (T <= 0.0 || t >= T)
  {
    return target;
  }
  const double s = std::max(0.0, t / T);
  const double smooth = s * s * (3.0 - 2.0 * s);
  return this->StartArea[region] + (target - this->StartArea[region]) * smooth;
}

void FoamSolver::ResolveScales()
{
  double total = 0.0, minX = HUGE_VAL, minY = HUGE_VAL, maxX = -HUGE_VAL, maxY = -HUGE_VAL;
  std::size_t count = 0;
  for (const FoamFilm& f : this->Net.Films)
  {
    for (std::size_t k = 0; k + 1 < f.Points.size(); ++k)
    {
      total += Norm(this->Net.X[f.Points[k + 1]] - this->Net.X[f.Points[k]]);
      ++count;
    }
  }
  for (const Vec2& x : this->Net.X)
  {
    minX = std::min(minX, x.x);
    minY = std::min(minY, x.y);
    maxX = std::max(maxX, x.x);
    maxY = std::max(maxY, x.y);
  }
  this->EdgeLength = this->Params.EdgeLength > 0.0 ? this->Params.EdgeLength
                                                   : (count > 0 ? total / static_cast<double>(count) : 0.0);
  double scale = this->Net.X.empty() ? 0.0 : 2.0 * ((maxX - minX) + (maxY - minY));
  const Grid2D* grid = this->Target ? this->Target->ReferenceGrid() : (this->Field ? &this->Field->Grid : nullptr);
  if (grid)
  {
    scale = std::max(scale, std::abs(grid->nx * grid->spacing[0]) + std::abs(grid->ny * grid->spacing[1]));
  }
  this->InitialScale = scale;
}

void FoamSolver::UpdateDiagnostics()
{
  this->ComputeDrive(true);
}

void FoamSolver::ComputeDrive(bool curvature)
{
  const std::vector<Vec2>& x = this->Net.X;
  const std::size_t nv = x.size();
  this->DriveData.assign(nv, Vec2{});
  this->CurvatureData.resize(nv);
  TargetFrame frame;
  const bool haveFrame =
    this->Target && this->Params.DrivingStrength > 0.0 && this->Target->FrameAt(this->CurrentTime, frame);
  const DriveSampler sampler(this->Params, this->Target ? nullptr : this->Field, haveFrame ? &frame : nullptr,
    1.0 /* no blur anneal on foams yet */);
  if (curvature)
  {
    std::fill(this->CurvatureData.begin(), this->CurvatureData.end(), 0.0);
    for (const FoamFilm& f : this->Net.Films)
    {
      const std::vector<std::size_t>& p = f.Points;
      const bool closed = f.Closed();
      const std::size_t n = closed ? p.size() - 1 : p.size();
      for (std::size_t k = closed ? 0 : 1; k < (closed ? n : n - 1); ++k)
      {
        const Vec2 xp = x[p[k == 0 ? n - 1 : k - 1]], xi = x[p[k]], xn = x[p[k + 1 == n ? 0 : k + 1]];
        const Vec2 ePrev = xi - xp, eNext = xn - xi;
        const double lp = Norm(ePrev), ln = Norm(eNext);
        this->CurvatureData[p[k]] = (lp > 0.0 && ln > 0.0)
          ? -Dot((1.0 / ln) * eNext - (1.0 / lp) * ePrev, ChordNormal(eNext + ePrev)) / (0.5 * (lp + ln))
          : 0.0;
      }
    }
  }
  if (!sampler.Active)
  {
    return;
  }
  // Outside films in the outline's direction (the outside on the right, so
  // Perp of the chord points out, as on a CCW loop). A junction on the
  // outline is driven along the chord between its outline neighbours.
  std::vector<std::size_t> prev, next;
  for (const FoamFilm& f : this->Net.Films)
  {
    if (f.Left != OutsideRegion && f.Right != OutsideRegion)
    {
      continue;
    }
    const std::vector<std::size_t>& p = f.Points;
    const bool forward = f.Right == OutsideRegion;
    const bool closed = f.Closed();
    const std::size_t n = closed ? p.size() - 1 : p.size();
    for (std::size_t k = closed ? 0 : 1; k < (closed ? n : n - 1); ++k)
    {
      const Vec2 a = x[p[k == 0 ? n - 1 : k - 1]], b = x[p[k + 1 == n ? 0 : k + 1]];
      this->DriveData[p[k]] = sampler.Drive(x[p[k]], forward ? b - a : a - b);
    }
    if (!closed)
    {
      if (prev.empty())
      {
        prev.assign(nv, NoVertex);
        next.assign(nv, NoVertex);
      }
      (forward ? next : prev)[p.front()] = p[1];
      (forward ? prev : next)[p.back()] = p[n - 2];
    }
  }
  if (prev.empty())
  {
    return;
  }
  // The drive is a force per unit length of outside film: at a junction
  // the force of its two outside half-edges, (|chord| / 2) along the chord's
  // normal, over the junction's mass tensor, as the pressure acts there
  // (grad A over the same mass). So the junction moves on with the outline
  // films beside it; with the films' acceleration and the isotropic lumped
  // mass instead, junctions outran the films (or lagged them) whenever the
  // area constraint held a growing foam back, and pulled them into spikes.
  NodeMasses mass;
  LumpedMasses(this->Net.Films, x, this->EdgeLength, mass);
  for (std::size_t i = 0; i < prev.size(); ++i)
  {
    if (prev[i] != NoVertex && next[i] != NoVertex)
    {
      const Vec2 chord = x[next[i]] - x[prev[i]];
      this->DriveData[i] = mass.Over(i, (0.5 * Norm(chord)) * sampler.Drive(x[i], chord));
    }
  }
}

void FoamSolver::BuildEdges()
{
  const std::vector<Vec2>& x = this->Net.X;
  this->Edges.clear();
  this->EdgeWeight.clear();
  // A zero-length edge (two vertices pushed onto each other) keeps a finite,
  // very stiff weight instead of dividing by zero, as BubbleSolver does.
  const double floorLength = std::numeric_limits<double>::min() * 1e10 + this->EdgeLength * 1e-9;
  for (const FoamFilm& f : this->Net.Films)
  {
    for (std::size_t k = 0; k + 1 < f.Points.size(); ++k)
    {
      const std::size_t a = f.Points[k], b = f.Points[k + 1];
      double l = Norm(x[b] - x[a]);
      if (!(l > 0.0))
      {
        l = floorLength;
      }
      this->Edges.push_back({ a, b });
      this->EdgeWeight.push_back(1.0 / l);
    }
  }
  LumpedMasses(this->Net.Films, x, this->EdgeLength, this->Mass);
}

int FoamSolver::SolveTensionSystem(double s, std::vector<Vec2>& d)
{
  // Jacobi-preconditioned conjugate gradients on (M + s K) d = -s K r; K is
  // applied edge by edge, never assembled. The junctions' mass tensors couple
  // the two coordinates, so both iterate as one vector.
  const std::vector<Vec2>& r = this->Rhs;
  const std::size_t n = r.size();
  const std::size_t ne = this->Edges.size();
  const NodeMasses& mass = this->Mass;
  std::vector<Vec2> diag(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    diag[i] = mass.IsJunction(i) ? Vec2{ mass.T[mass.Block[i]].XX, mass.T[mass.Block[i]].YY }
                                 : Vec2{ mass.M[i], mass.M[i] };
  }
  for (std::size_t e = 0; e < ne; ++e)
  {
    const double w = s * this->EdgeWeight[e];
    diag[this->Edges[e].A] = diag[this->Edges[e].A] + Vec2{ w, w };
    diag[this->Edges[e].B] = diag[this->Edges[e].B] + Vec2{ w, w };
  }
  // y += s K u over the edges (K u)_i = sum_j w_ij (u_i - u_j).
  auto addK = [&](const std::vector<Vec2>& u, std::vector<Vec2>& y, double scale) {
    for (std::size_t e = 0; e < ne; ++e)
    {
      const std::size_t a = this->Edges[e].A, b = this->Edges[e].B;
      const Vec2 f = (scale * this->EdgeWeight[e]) * (u[a] - u[b]);
      y[a] = y[a] + f;
      y[b] = y[b] - f;
    }
  };
  auto precondition = [&](std::size_t i, Vec2 v) { return Vec2{ v.x / diag[i].x, v.y / diag[i].y }; };
  std::vector<Vec2>& res = this->CgR;
  std::vector<Vec2>& z = this->CgZ;
  std::vector<Vec2>& p = this->CgP;
  std::vector<Vec2>& q = this->CgQ;
  res.assign(n, Vec2{});
  addK(r, res, -s); // b = -s K r; d starts at 0, so the residual is b
  double bb = 0.0;
  for (const Vec2& b : res)
  {
    bb += Dot(b, b);
  }
  const double tol = TensionTolerance * TensionTolerance * bb;
  z.resize(n);
  p.resize(n);
  q.resize(n);
  d.assign(n, Vec2{});
  double rz = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    z[i] = precondition(i, res[i]);
    p[i] = z[i];
    rz += Dot(res[i], z[i]);
  }
  int iterations = 0;
  for (int it = 0; it < TensionMaxIterations && bb > 0.0; ++it)
  {
    iterations = it + 1;
    for (std::size_t i = 0; i < n; ++i)
    {
      q[i] = mass.Times(i, p[i]);
    }
    addK(p, q, s);
    double pq = 0.0;
    for (std::size_t i = 0; i < n; ++i)
    {
      pq += Dot(p[i], q[i]);
    }
    const double alpha = pq > 0.0 ? rz / pq : 0.0;
    double rr = 0.0, nz = 0.0;
    for (std::size_t i = 0; i < n; ++i)
    {
      d[i] = d[i] + alpha * p[i];
      res[i] = res[i] - alpha * q[i];
      z[i] = precondition(i, res[i]);
      rr += Dot(res[i], res[i]);
      nz += Dot(res[i], z[i]);
    }
    if (rr <= tol)
    {
      break;
    }
    const double beta = rz > 0.0 ? nz / rz : 0.0;
    rz = nz;
    for (std::size_t i = 0; i < n; ++i)
    {
      p[i] = z[i] + beta * p[i];
    }
  }
  return iterations;
}

void FoamSolver::SolveTension()
{
  // (M + s K) x* = M r with r = x + dt v + dt^2 a_drive, s = sigma dt^2, solved
  // for the tension's displacement d = x* - r: (M + s K) d = -s K r. The
  // right-hand side is then the tension force, so the stopping test does not
  // depend on the distance to the origin.
  const double dt = this->StepDt;
  const double s = this->Params.SurfaceTension * dt * dt;
  const std::vector<Vec2>& x = this->Net.X;
  const std::vector<Vec2>& v = this->Net.V;
  const std::size_t n = x.size();
  std::vector<Vec2>& r = this->Rhs;
  r.resize(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    r[i] = x[i] + dt * v[i] + (dt * dt) * this->DriveData[i];
  }
  // The last step's pressures act as a force inside the implicit solve, so
  // the correction afterwards only adds their change. Applied after the
  // solve instead, the jump of the correction across a junction would pass
  // through next step's implicit tension and bias the junction angles by
  // O(sigma dt^2 / h^2) at rest; this way the rest state is the exact
  // balance of tension and pressure for any dt.
  const std::size_t regions = this->Net.RegionCount();
  const double rescale = this->LambdaTimeStep > 0.0 ? (dt / this->LambdaTimeStep) * (dt / this->LambdaTimeStep) : 0.0;
  this->Lambda.resize(regions);
  bool pressure = false;
  for (double& l : this->Lambda)
  {
    l *= rescale; // lambda scales as dt^2
    pressure = pressure || l != 0.0;
  }
  if (pressure)
  {
    NodeMasses mass;
    std::vector<Vec2> grad;
    std::vector<JunctionGradient> junction;
    LumpedMasses(this->Net.Films, x, this->EdgeLength, mass);
    AreaGradients(this->Net.Films, x, grad, junction);
    ApplyPressure(this->Net.Films, grad, junction, mass, this->Lambda, r);
  }
  this->Xs = r;
  this->TensionIterations = 0;
  if (!(s > 0.0))
  {
    return;
  }
  std::vector<Vec2>& d = this->CgD;
  if (this->Equilibrating())
  {
    this->SolveTensionDirect(s, d);
    this->TensionIterations = 1;
  }
  else
  {
    this->TensionIterations = this->SolveTensionSystem(s, d);
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    this->Xs[i] = r[i] + d[i];
  }
}

bool FoamSolver::CorrectAreas(double t)
{
  const std::size_t regions = this->Net.RegionCount();
  std::vector<Vec2>& xs = this->Xs;
  std::vector<double> target(regions);
  for (std::size_t r = 0; r < regions; ++r)
  {
    target[r] = this->TargetAreaAt(static_cast<int>(r), t);
  }
  if (regions == 0)
  {
    return true;
  }
  const std::vector<FoamFilm>& films = this->Net.Films;
  NodeMasses mass;
  LumpedMasses(films, xs, this->EdgeLength, mass);
  std::vector<Vec2> grad(xs.size());
  std::vector<JunctionGradient> junction;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  // Areas at x*: the films over the predicted positions (swapped in, not copied).
  FoamNetwork view;
  std::swap(view.X, xs);
  view.Films.swap(this->Net.Films);
  view.TargetArea.resize(regions);
  bool ok = true;
  this->AreaIterations = 0;
  for (int it = 0; it < AreaMaxIterations; ++it)
  {
    const std::vector<double> area = RegionAreas(view);
    Eigen::VectorXd res(regions);
    bool done = true;
    for (std::size_t r = 0; r < regions; ++r)
    {
      res[r] = target[r] - area[r];
      done = done && std::abs(res[r]) <= AreaTolerance * std::abs(target[r]);
    }
    if (done)
    {
      break;
    }
    AreaGradients(view.Films, view.X, grad, junction);
    if (it == 0)
    {
      // G changes little over the Newton steps of one correction: factored once.
      ldlt.compute(GramMatrix(view.Films, grad, junction, mass, regions));
      if (ldlt.info() != Eigen::Success)
      {
        this->Error = "the area system of the foam is singular (a bubble's boundary collapsed); lower TimeStep";
        ok = false;
        break;
      }
    }
    const Eigen::VectorXd lambda = ldlt.solve(res);
    this->AreaIterations = it + 1;
    std::vector<double> dl(regions);
    for (std::size_t r = 0; r < regions; ++r)
    {
      dl[r] = lambda[r];
      this->Lambda[r] += lambda[r];
    }
    ApplyPressure(view.Films, grad, junction, mass, dl, view.X);
  }
  std::swap(view.X, xs);
  view.Films.swap(this->Net.Films);
  this->LambdaTimeStep = this->StepDt;
  return ok;
}

FoamSolver::Status FoamSolver::Move()
{
  const SolverParameters& p = this->Params;
  const double dt = this->StepDt;
  std::vector<Vec2>& x = this->Net.X;
  std::vector<Vec2>& v = this->Net.V;
  TargetFrame next;
  const bool feedForward = this->Target && p.TargetVelocityFeedForward && p.Attenuation > 0.0 &&
    this->Target->FrameAt(this->CurrentTime + dt, next) && next.HasVelocity();
  const double damp = this->StepDamp;
  const double limit = 1e6 * std::max(this->InitialScale, 1e-300);
  for (std::size_t i = 0; i < x.size(); ++i)
  {
    const Vec2 xn = this->Xs[i];
    if (!Finite(xn))
    {
      this->Error = "the foam simulation produced a NaN or infinite position; lower TimeStep, DrivingStrength "
                    "or SurfaceTension";
      return Status::NonFinite;
    }
    if (std::abs(xn.x) > limit || std::abs(xn.y) > limit)
    {
      this->Error = "a bubble of the foam ran away (a vertex moved beyond a million times the scene size); "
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
  return Status::Ok;
}

FoamSolver::Status FoamSolver::Step()
{
  std::string err;
  if (!BubbleSolver::ValidateParameters(this->Params, err))
  {
    this->Error = err;
    return Status::BadParameters;
  }
  if (this->Net.Films.empty())
  {
    this->Error = "the foam solver has no network: call SetNetwork first";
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
  const bool relax = this->Equilibrating();
  if (relax && this->Resting)
  {
    // At rest: nothing moves any more (the areas reached their targets).
    ++this->Steps;
    this->CurrentTime = static_cast<double>(this->Steps) * this->Params.TimeStep;
    return Status::Ok;
  }
  if (!(this->EdgeLength > 0.0))
  {
    this->ResolveScales();
  }
  if (this->EdgeLength > 0.0)
  {
    if (this->Steps % PinchOffInterval == 0)
    {
      this->PinchOffFilms();
      this->ZipJunctions();
    }
    this->PerformT1s();
    this->MergeContacts();
  }
  if (this->Orphans || (this->Params.Remesh && this->NeedsRemesh()))
  {
    this->Remesh();
  }
  const std::size_t n = this->Net.X.size();
  if (n > std::max(RunawayMinimumVertices, RunawayGrowthFactor * this->InitialVertexCount))
  {
    this->Error = "the foam wrinkled into " + std::to_string(n) + " vertices (from " +
      std::to_string(this->InitialVertexCount) +
      "): the flow is unstable with these parameters; raise Attenuation or SurfaceTension, or lower "
      "DrivingStrength or TimeStep";
    return Status::Runaway;
  }
  this->ComputeDrive(false);
  this->BuildEdges();
  if (relax)
  {
    this->BeginRelaxation();
  }
  else
  {
    this->StepDt = this->Params.TimeStep;
    this->StepDamp = std::exp(-this->Params.Attenuation * this->StepDt);
  }
  this->SolveTension();
  if (!this->CorrectAreas(this->CurrentTime + this->Params.TimeStep))
  {
    return Status::NonFinite;
  }
  const Status st = this->Move();
  if (st != Status::Ok)
  {
    return st;
  }
  if (relax)
  {
    this->EndRelaxation();
  }
  ++this->Steps;
  this->CurrentTime = static_cast<double>(this->Steps) * this->Params.TimeStep;
  return Status::Ok;
}

} // namespace bubbleflow
