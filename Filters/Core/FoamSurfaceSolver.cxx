/**
 * @file FoamSurfaceSolver.cxx
 * @brief The 3D foam step (FoamSurfaceSolver.h).
 */
#include "FoamSurfaceSolver.h"

#include "FoamSurfaceCoarsen.h"
#include "FoamSurfaceContact.h"

#ifdef _OPENMP
#include <omp.h>
#else
namespace
{
int omp_get_max_threads() { return 1; }
} // namespace
#endif

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace bubbleflow
{

namespace
{

/// Relative residual of the tension solve: below the O(dt^2) error of the
/// step itself, and the volumes are restored exactly afterwards anyway.
constexpr double TensionTolerance = 1e-10;
/// The tension CG's iteration cap: with the clamped weights and the group
/// preconditioner (FoamSurfaceTension.h) the worst step measured took 45
/// (the 1000-bubble packing) and a merge's re-extracted foam under 20; a
/// solve that reaches this many has a mesh it cannot handle, and the step
/// says so instead of running thousands of silent iterations.
constexpr int TensionIterationLimit = 2000;
/// Volume correction: Newton steps until every bubble is this close to its
/// target (relative), at most VolumeIterationLimit steps.
constexpr double VolumeTolerance = 1e-13;
constexpr int VolumeIterationLimit = 12;
/// Up to this many bubbles the Gram system is solved dense (LDLT, the
/// small clusters of the tests), beyond it sparse (SimplicialLDLT).
constexpr int DenseGramBubbles = 32;
/// The same runaway guards as SurfaceSolver: a foam that wrinkles into this
/// many times its vertices is unstable, not refined.
constexpr std::size_t RunawayGrowthFactor = 64;
constexpr std::size_t RunawayMinimumVertices = 2000000;
/// Vertices under which the tension solve runs on one thread (as
/// SurfaceSolver's per-vertex loops).
constexpr std::size_t ParallelMinimumVertices = 20000;

Vec3 Normalized(Vec3 v)
{
  const double n = Norm(v);
  return n > 0.0 ? (1.0 / n) * v : Vec3{};
}

/// grad_i V_b per (vertex, bubble): each triangle adds N/6 out of the
/// bubble (N its doubled-area normal) to its corners. Gathered per vertex
/// over its triangles in ascending order (c its connectivity), so every sum
/// runs in the order a pass over the triangles would take; flat arrays keep
/// their capacity between calls.
void VolumeGradients(
  const FoamSurface& f, const FoamConnectivity& c, std::vector<Vec3>& normal, FoamSurfaceSolver::VolumeGradient& grad)
{
  normal.resize(f.Triangles.size());
  for (std::size_t t = 0; t < f.Triangles.size(); ++t)
  {
    const Triangle& tri = f.Triangles[t];
    normal[t] = (1.0 / 6.0) * Cross(f.X[tri[1]] - f.X[tri[0]], f.X[tri[2]] - f.X[tri[0]]);
  }
  const std::size_t nv = f.X.size();
  grad.Start.assign(nv + 1, 0);
  grad.Items.clear();
  for (std::size_t v = 0; v < nv; ++v)
  {
    const std::size_t first = grad.Items.size();
    for (std::size_t i = c.VertexStart[v]; i < c.VertexStart[v + 1]; ++i)
    {
      const std::size_t t = c.VertexTriangles[i];
      for (int side = 0; side < 2; ++side)
      {
        const int b = f.Regions[t][side];
        if (b < 0)
        {
          continue;
        }
        const Vec3 d = side == 0 ? normal[t] : -1.0 * normal[t];
        const auto end = grad.Items.end();
        const auto hit = std::find_if(grad.Items.begin() + first, end, [b](const auto& e) { return e.first == b; });
        if (hit == end)
        {
          grad.Items.push_back({ b, d });
        }
        else
        {
          hit->second += d;
        }
      }
    }
    grad.Start[v + 1] = grad.Items.size();
  }
}

} // namespace

bool FoamSurfaceSolver::SetFoam(const FoamSurface& foam, const std::vector<double>& targetVolumes, std::string& error)
{
  if (!ValidateFoam(foam, error))
  {
    return false;
  }
  for (std::size_t k = 0; k < targetVolumes.size(); ++k)
  {
    if (!std::isfinite(targetVolumes[k]))
    {
      error = "the target volume of bubble " + std::to_string(k) + " is not a finite number";
      return false;
    }
  }
  this->State = foam;
  if (this->State.V.size() != this->State.X.size())
  {
    this->State.V.assign(this->State.X.size(), Vec3{});
  }
  const std::vector<double> volumes = FoamVolumes(this->State);
  this->StartVolume = volumes;
  this->TargetVolume = volumes;
  for (std::size_t k = 0; k < volumes.size() && k < targetVolumes.size(); ++k)
  {
    if (targetVolumes[k] > 0.0)
    {
      this->TargetVolume[k] = targetVolumes[k];
    }
  }
  Vec3 lo = this->State.X[0], hi = this->State.X[0];
  for (const Vec3& p : this->State.X)
  {
    lo = { std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z) };
    hi = { std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z) };
  }
  this->InitialScale = Norm(hi - lo);
  BuildFoamConnectivity(this->State, this->Links);
  double sum = 0.0;
  for (const auto& e : this->Links.Edges)
  {
    sum += Norm(this->State.X[e[1]] - this->State.X[e[0]]);
  }
  this->EdgeLength = sum / static_cast<double>(std::max<std::size_t>(1, this->Links.Edges.size()));
  this->InitialVertexCount = this->State.X.size();
  this->Pressure.assign(volumes.size(), 0.0);
  this->CurrentTime = 0.0;
  this->Steps = 0;
  this->Iterations = 0;
  this->VolumeIterations = 0;
  this->Remeshed = FoamRemeshStats{};
  this->Error.clear();
  this->StartFilm();
  this->UpdateDiagnostics();
  return true;
}

double FoamSurfaceSolver::TargetVolumeAt(int bubble, double t) const
{
  if (bubble < 0 || static_cast<std::size_t>(bubble) >= this->TargetVolume.size())
  {
    return 0.0;
  }
  const double target = this->TargetVolume[bubble], start = this->StartVolume[bubble];
  const double T = this->Params.AreaRampTime;
  if (T <= 0.0 || t >= T)
  {
    return target;
  }
  const double s = std::max(0.0, t / T);
  return start + (target - start) * s * s * (3.0 - 2.0 * s);
}

void FoamSurfaceSolver::ComputeMassesAndNormals()
{
  const FoamSurface& f = this->State;
  const std::size_t nv = f.X.size();
  this->Mass.assign(nv, 0.0);
  this->OuterNormal.assign(nv, Vec3{});
  this->Outer.assign(nv, 0);
  for (std::size_t t = 0; t < f.Triangles.size(); ++t)
  {
    const Triangle& tri = f.Triangles[t];
    const Vec3 n = Cross(f.X[tri[1]] - f.X[tri[0]], f.X[tri[2]] - f.X[tri[0]]);
    const double a = Norm(n) / 6.0;
    const RegionPair& r = f.Regions[t];
    const bool outer = r[0] == -1 || r[1] == -1;
    const Vec3 out = r[1] == -1 ? n : -1.0 * n;
    for (std::size_t v : tri)
    {
      this->Mass[v] += a;
      if (outer)
      {
        this->Outer[v] = 1;
        this->OuterNormal[v] += out;
      }
    }
  }
  for (std::size_t v = 0; v < nv; ++v)
  {
    this->OuterNormal[v] = Normalized(this->OuterNormal[v]);
  }
}

void FoamSurfaceSolver::ComputeCurvature()
{
  // For the output only (the step needs none of it): the area gradient
  // along the vertex normal, the normals from Regions[0] into Regions[1].
  const FoamSurface& f = this->State;
  const std::size_t nv = f.X.size();
  std::vector<Vec3> normal(nv);
  for (const Triangle& tri : f.Triangles)
  {
    const Vec3 n = Cross(f.X[tri[1]] - f.X[tri[0]], f.X[tri[2]] - f.X[tri[0]]);
    for (std::size_t v : tri)
    {
      normal[v] += n;
    }
  }
  const std::vector<Vec3> g = FoamAreaGradient(f);
  this->Curvature.assign(nv, 0.0);
  for (std::size_t v = 0; v < nv; ++v)
  {
    const double h = Norm(g[v]);
    this->Curvature[v] = Dot(g[v], Normalized(normal[v])) >= 0.0 ? h : -h;
  }
}

void FoamSurfaceSolver::ComputeDriveAcceleration()
{
  const std::size_t nv = this->State.X.size();
  this->DriveAcceleration.assign(nv, Vec3{});
  const SolverParameters& p = this->Params;
  if (!this->DriveSource || !(p.DrivingStrength > 0.0))
  {
    return;
  }
  // The field drives the outer films only: gather their vertices.
  std::vector<std::size_t> index;
  std::vector<Vec3> x, n;
  for (std::size_t v = 0; v < nv; ++v)
  {
    if (this->Outer[v])
    {
      index.push_back(v);
      x.push_back(this->State.X[v]);
      n.push_back(this->OuterNormal[v]);
    }
  }
  std::vector<Vec3> a(index.size());
  if (!index.empty())
  {
    this->DriveSource->Acceleration(x.data(), n.data(), index.size(), this->CurrentTime, a.data());
  }
  for (std::size_t i = 0; i < index.size(); ++i)
  {
    Vec3 d = p.DrivingStrength * a[i];
    if (p.NormalForceOnly)
    {
      d = Dot(d, n[i]) * n[i];
    }
    this->DriveAcceleration[index[i]] = d;
  }
}

void FoamSurfaceSolver::UpdateDiagnostics()
{
  if (this->State.X.empty())
  {
    return;
  }
  this->ComputeMassesAndNormals();
  this->ComputeDriveAcceleration();
  this->ComputeCurvature();
}

bool FoamSurfaceSolver::SolveTension()
{
  const FoamSurface& f = this->State;
  const std::size_t nv = f.X.size();
  const SolverParameters& p = this->Params;
  const double dt = p.TimeStep;
  const double s = dt * dt * p.SurfaceTension;
  // The last step's pressures act in the predictor: the correction that
  // follows only adds their change, so at rest the step's fixed point is
  // the discrete equilibrium sigma dA/dx = sum_b p_b dV_b/dx exactly. (A
  // correction applied after the tension solve in full would balance the
  // tension at the shrunk x* instead; along a border, where the offsets of
  // the bubbles meet, that bias tilts the films by an angle growing with dt.)
  VolumeGradients(f, this->Links, this->TriangleNormal, this->Gradient);
  this->Rhs.resize(nv);
  this->Xstar.resize(nv);
  for (std::size_t v = 0; v < nv; ++v)
  {
    Vec3 pressure{};
    for (const auto& g : this->Gradient.Of(v))
    {
      pressure += this->Pressure[g.first] * g.second;
    }
    const Vec3 pred = f.X[v] + dt * f.V[v] + (dt * dt) * (this->DriveAcceleration[v] + (1.0 / this->Mass[v]) * pressure);
    this->Rhs[v] = this->Mass[v] * pred;
    this->Xstar[v] = pred;
  }
  if (!(s > 0.0))
  {
    this->Iterations = 0;
    return true;
  }
  // M + s K with K the cotangent stiffness of every triangle (each film's
  // own Laplacian; on a border the films add up, as their areas do).
  this->Tension.Assemble(f, this->Links, this->Mass, s);
  // Small foams on one thread: a parallel region costs more than it saves
  // on a shared 2-core machine (a test of 4000 vertices ran 15x slower
  // under load with two threads spinning).
  const int threads = nv < ParallelMinimumVertices ? 1 : omp_get_max_threads();
  this->Iterations = this->Tension.Solve(this->Rhs, this->Xstar, TensionTolerance, TensionIterationLimit, threads);
  if (this->Iterations == -2)
  {
    this->Iterations = TensionIterationLimit;
    this->Error = "the tension solve did not converge in " + std::to_string(TensionIterationLimit) +
      " iterations (the mesh has degenerate triangles the remesher could not repair); lower TimeStep, or raise "
      "EdgeLength or Attenuation";
    return false;
  }
  if (this->Iterations < 0)
  {
    this->Error = "the tension solve produced a NaN or infinite value; lower TimeStep or SurfaceTension";
    return false;
  }
  for (std::size_t v = 0; v < nv; ++v)
  {
    if (!Finite(this->Xstar[v]))
    {
      this->Error = "the tension solve produced a NaN or infinite value; lower TimeStep or SurfaceTension";
      return false;
    }
  }
  return true;
}

bool FoamSurfaceSolver::CorrectVolumes()
{
  // The foam itself holds x* meanwhile (same connectivity), no copy of it.
  std::swap(this->State.X, this->Xstar);
  FoamSurface& trial = this->State;
  const int n = this->BubbleCount();
  const std::size_t nv = trial.X.size();
  std::vector<double> target(n);
  for (int b = 0; b < n; ++b)
  {
    target[b] = this->TargetVolumeAt(b, this->CurrentTime + this->Params.TimeStep);
  }
  std::vector<double> lambdaSum(n, 0.0);
  // grad_i V_b per (vertex, bubble): each triangle adds N/6 out of the
  // bubble (N its doubled-area normal) to its corners.
  VolumeGradient& grad = this->Gradient;
  this->VolumeIterations = 0;
  for (int it = 0; it < VolumeIterationLimit; ++it)
  {
    const std::vector<double> volumes = FoamVolumes(trial);
    double worst = 0.0;
    Eigen::VectorXd rhs(n);
    for (int b = 0; b < n; ++b)
    {
      rhs[b] = target[b] - volumes[b];
      worst = std::max(worst, std::abs(rhs[b]) / std::max(std::abs(target[b]), 1e-300));
    }
    if (worst <= VolumeTolerance)
    {
      break;
    }
    VolumeGradients(trial, this->Links, this->TriangleNormal, grad);
    Eigen::VectorXd lambda;
    if (n > DenseGramBubbles)
    {
      // G is as sparse as the bubbles' adjacency (G_rs != 0 only where r
      // and s share a vertex): a sparse Cholesky is O(n) for a foam, the
      // dense LDLT O(n^3) (0.1 s a Newton step at 1000 bubbles).
      std::vector<Eigen::Triplet<double>> entries;
      entries.reserve(3 * nv);
      for (std::size_t v = 0; v < nv; ++v)
      {
        const double w = 1.0 / this->Mass[v];
        for (const auto& a : grad.Of(v))
        {
          for (const auto& c : grad.Of(v))
          {
            if (c.first <= a.first)
            {
              entries.emplace_back(a.first, c.first, w * Dot(a.second, c.second));
            }
          }
        }
      }
      Eigen::SparseMatrix<double> G(n, n);
      G.setFromTriplets(entries.begin(), entries.end());
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt(G);
      if (ldlt.info() == Eigen::Success)
      {
        lambda = ldlt.solve(rhs);
      }
    }
    if (lambda.size() != n)
    {
      Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n, n);
      for (std::size_t v = 0; v < nv; ++v)
      {
        const double w = 1.0 / this->Mass[v];
        for (const auto& a : grad.Of(v))
        {
          for (const auto& c : grad.Of(v))
          {
            G(a.first, c.first) += w * Dot(a.second, c.second);
          }
        }
      }
      lambda = G.ldlt().solve(rhs);
    }
    if (!lambda.allFinite())
    {
      std::swap(this->State.X, this->Xstar);
      this->Error = "the volume correction failed (a bubble lost its boundary); lower TimeStep or DrivingStrength";
      return false;
    }
    for (std::size_t v = 0; v < nv; ++v)
    {
      Vec3 d{};
      for (const auto& a : grad.Of(v))
      {
        d += lambda[a.first] * a.second;
      }
      trial.X[v] += (1.0 / this->Mass[v]) * d;
    }
    for (int b = 0; b < n; ++b)
    {
      lambdaSum[b] += lambda[b];
    }
    ++this->VolumeIterations;
  }
  const double dt2 = this->Params.TimeStep * this->Params.TimeStep;
  for (int b = 0; b < n; ++b)
  {
    this->Pressure[b] += lambdaSum[b] / dt2;
  }
  std::swap(this->State.X, this->Xstar); // x back in the foam, the result in Xstar
  return true;
}

FoamSurfaceSolver::Status FoamSurfaceSolver::Move()
{
  FoamSurface& f = this->State;
  const double dt = this->Params.TimeStep;
  const double damp = std::exp(-this->Params.Attenuation * dt);
  const double limit = 1e6 * std::max(this->InitialScale, 1e-300);
  const Vec3 anchor = f.X[0];
  for (std::size_t v = 0; v < f.X.size(); ++v)
  {
    const Vec3 xn = this->Xstar[v];
    if (!Finite(xn))
    {
      this->Error = "the simulation produced a NaN or infinite position; lower TimeStep, DrivingStrength or "
                    "SurfaceTension";
      return Status::NonFinite;
    }
    const Vec3 far = xn - anchor;
    if (std::max({ std::abs(far.x), std::abs(far.y), std::abs(far.z) }) > limit)
    {
      this->Error = "a bubble ran away (a vertex moved beyond a million times the scene size); lower TimeStep or "
                    "DrivingStrength";
      return Status::Runaway;
    }
    f.V[v] = (damp / dt) * (xn - f.X[v]);
    f.X[v] = xn;
  }
  return Status::Ok;
}

bool FoamSurfaceSolver::MergeContacts(double L)
{
  this->Contacts = 0;
  const std::vector<FoamContact> contacts = FindFoamContacts(this->State, this->Links, kContactGap * L);
  if (contacts.empty())
  {
    return true;
  }
  std::string err;
  if (!MergeFoamContacts(this->State, L, kContactGap * L, err))
  {
    this->Error = "two bubbles touched but their films could not be merged: " + err;
    return false;
  }
  this->Contacts = contacts.size();
  // The re-extraction comes back at edges of L / 1.5, inside the
  // remesher's band: coarsen it to L now (FoamSurfaceCoarsen.h says why).
  CoarsenFoamSurface(this->State, L);
  BuildFoamConnectivity(this->State, this->Links);
  this->MergeFilmClusters();
  // The re-extracted films enclose their voxels' volumes: restore every
  // bubble's volume now, so that each step still ends on the targets
  // (the pressures are not changed by this geometric repair).
  const std::vector<double> pressure = this->Pressure;
  this->ComputeMassesAndNormals();
  this->Xstar = this->State.X;
  const bool ok = this->CorrectVolumes();
  this->Pressure = pressure;
  if (!ok)
  {
    return false;
  }
  this->State.X = this->Xstar;
  return true;
}

FoamSurfaceSolver::Status FoamSurfaceSolver::Step()
{
  std::string err;
  if (!BubbleSolver::ValidateParameters(this->Params, err))
  {
    this->Error = err;
    return Status::BadParameters;
  }
  if (this->State.Triangles.empty())
  {
    this->Error = "there is no foam to simulate: SetFoam first";
    return Status::BadParameters;
  }
  const SolverParameters& p = this->Params;
  const double L = p.EdgeLength > 0.0 ? p.EdgeLength : this->EdgeLength;
  this->Remeshed = FoamRemeshStats{};
  using Clock = std::chrono::steady_clock;
  const auto seconds = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
  this->StageTimes = StageSeconds{};
  const auto t0 = Clock::now();
  if (p.Remesh)
  {
    // Links is the foam's connectivity (built after every change): the
    // remesher starts from it, then it is built again for the new mesh.
    this->Remeshed = RemeshFoamSurface(this->State, L, this->Links);
    if (this->State.V.size() != this->State.X.size())
    {
      this->State.V.resize(this->State.X.size());
    }
    BuildFoamConnectivity(this->State, this->Links);
  }
  const std::size_t nv = this->State.X.size();
  if (nv > std::max(RunawayMinimumVertices, RunawayGrowthFactor * this->InitialVertexCount))
  {
    this->Error = "the foam wrinkled into " + std::to_string(nv) + " vertices (from " +
      std::to_string(this->InitialVertexCount) +
      "): the flow is unstable with these parameters, or EdgeLength is far too small; raise Attenuation or "
      "EdgeLength, or lower DrivingStrength or TimeStep";
    return Status::Runaway;
  }
  const auto t1 = Clock::now();
  this->StageTimes.Remesh = seconds(t0, t1);
  this->ComputeMassesAndNormals();
  const bool film = this->Film.Enabled && this->State.H.size() == nv;
  if (film)
  {
    const auto f0 = Clock::now();
    this->ConserveAndSpreadFilm();
    this->FilmGradient = FoamAreaGradient(this->State);
    this->StageTimes.Film += seconds(f0, Clock::now());
  }
  this->ComputeDriveAcceleration();
  if (!this->SolveTension())
  {
    return this->Iterations == TensionIterationLimit ? Status::Runaway : Status::NonFinite;
  }
  const auto t2 = Clock::now();
  this->StageTimes.Tension = seconds(t1, t2);
  if (!this->CorrectVolumes())
  {
    return Status::NonFinite;
  }
  const auto t3 = Clock::now();
  this->StageTimes.Volumes = seconds(t2, t3);
  const Status st = this->Move();
  if (st != Status::Ok)
  {
    return st;
  }
  if (film)
  {
    const auto f0 = Clock::now();
    this->StretchFilm();
    this->StageTimes.Film += seconds(f0, Clock::now());
  }
  const auto t4 = Clock::now();
  this->StageTimes.Move = seconds(t3, t4);
  if (!this->MergeContacts(L))
  {
    return Status::NonFinite;
  }
  this->StageTimes.Contact = seconds(t4, Clock::now());
  ++this->Steps;
  this->CurrentTime = static_cast<double>(this->Steps) * p.TimeStep;
  return Status::Ok;
}

} // namespace bubbleflow
