/**
 * @file SurfaceSolver.cxx
 * @brief The step of the 3D bubble solver (SurfaceSolver.h): geometry and
 * the semi-implicit tension solve, the exact volume correction, guards.
 * Remeshing is in SurfaceRemesh.cxx.
 */
#include "SurfaceSolver.h"

#include "SurfaceParallel.h"

#include <algorithm>
#include <array>
#include <limits>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace bubbleflow
{
using surface_detail::ParallelFor;
using surface_detail::ParallelSums;
using surface_detail::SumBlocks;

namespace
{
/// A surface that remeshes to more than this many times its starting vertex
/// count (and more than RunawayMinimumVertices) has wrinkled: the flow is
/// unstable with these parameters, and going on would only eat memory.
constexpr std::size_t RunawayGrowthFactor = 64;
constexpr std::size_t RunawayMinimumVertices = 2000000;
/// Cotangents are clamped here (angles under about 0.06 degrees): a
/// degenerate triangle must not make the tension matrix infinite.
constexpr double MaxCotangent = 1e3;
/// Conjugate gradient: residual relative to the tension term dt^2 sigma K x.
constexpr double SolveTolerance = 1e-10;
/// 20 times the explicit limit takes about 50 iterations; an absurd time
/// step (far beyond any physics) would otherwise spin here without progress.
constexpr int MaxSolveIterations = 200;
/// Surfaces with fewer vertices run on one thread (see ThreadCount).
constexpr std::size_t ParallelMinimumVertices = 20000;


/// cot = cos / sin of an angle from its edges' dot product and |cross|.
inline double Cotangent(double c, double s)
{
  if (!(s > 0.0))
  {
    return c >= 0.0 ? MaxCotangent : -MaxCotangent;
  }
  return std::clamp(c / s, -MaxCotangent, MaxCotangent);
}

inline Vec3 Hadamard(Vec3 a, Vec3 b) { return { a.x * b.x, a.y * b.y, a.z * b.z }; }

/// The offset d with k0 + k1 d + k2 d^2 + k3 d^3 = target nearest zero:
/// Newton from the linear guess (k1 > 0: the cubic is monotone near 0).
double VolumeOffset(const std::array<double, 4>& k, double target)
{
  double d = (target - k[0]) / k[1];
  for (int it = 0; it < 50; ++it)
  {
    const double f = k[0] + d * (k[1] + d * (k[2] + d * k[3])) - target;
    const double df = k[1] + d * (2.0 * k[2] + 3.0 * d * k[3]);
    if (!(df > 0.0))
    {
      break;
    }
    const double step = f / df;
    d -= step;
    if (!(std::abs(step) > 1e-15 * std::abs(d)))
    {
      break;
    }
  }
  return d;
}
} // namespace

int SurfaceSolver::ThreadCount() const
{
#ifdef _OPENMP
  // A parallel region costs microseconds, far more when the other core is
  // busy (measured: 6x slower at 1000 vertices on this 2-core machine):
  // small surfaces run on one thread unless a thread count is set.
  if (this->Threads > 0)
  {
    return this->Threads;
  }
  return this->Mesh.X.size() < ParallelMinimumVertices ? 1 : omp_get_max_threads();
#else
  return 1;
#endif
}

bool SurfaceSolver::SetSurface(const SurfaceMesh& mesh, const std::vector<double>& targetVolumes, std::string& error)
{
  SurfaceMesh m = mesh;
  if (!CleanSurface(m, error))
  {
    return false;
  }
  HalfedgeTopology topology;
  if (!BuildHalfedgeTopology(m, topology, error))
  {
    return false;
  }
  for (std::size_t k = 0; k < targetVolumes.size(); ++k)
  {
    if (std::isnan(targetVolumes[k]) || std::isinf(targetVolumes[k]))
    {
      error = "the target volume of bubble " + std::to_string(k) + " is not a finite number";
      return false;
    }
  }
  const std::vector<double> volumes = ComponentVolumes(m);
  this->StartVolume = volumes;
  this->TargetVolume = volumes;
  for (std::size_t k = 0; k < volumes.size() && k < targetVolumes.size(); ++k)
  {
    if (targetVolumes[k] > 0.0)
    {
      this->TargetVolume[k] = targetVolumes[k];
    }
  }
  Vec3 lo = m.X[0], hi = m.X[0];
  for (const Vec3& p : m.X)
  {
    lo = { std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z) };
    hi = { std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z) };
  }
  this->InitialScale = Norm(hi - lo);
  this->EdgeLength = MeanEdgeLength(m);
  this->InitialVertexCount = m.X.size();
  this->Mesh = std::move(m);
  this->Topology = std::move(topology);
  this->Corrections.assign(volumes.size(), 0.0);
  this->CurrentTime = 0.0;
  this->Steps = 0;
  this->Iterations = 0;
  this->Error.clear();
  this->StartFilm();
  this->UpdateDiagnostics();
  return true;
}

double SurfaceSolver::TargetVolumeAt(int component, double t) const
{
  if (component < 0 || static_cast<std::size_t>(component) >= this->TargetVolume.size())
  {
    return 0.0;
  }
  const double target = this->TargetVolume[component], start = this->StartVolume[component];
  const double T = this->Params.AreaRampTime;
  if (this->DriveSource && this->DriveSource->FollowsTargetVolume())
  {
    // A target whose volume changes: each bubble keeps its share of it.
    double targets = 0.0, starts = 0.0;
    for (std::size_t c = 0; c < this->TargetVolume.size(); ++c)
    {
      targets += this->TargetVolume[c];
      starts += this->StartVolume[c];
    }
    const double share = targets > 0.0 ? target / targets : 0.0;
    return share * this->DriveSource->RampedTargetVolume(t, starts, T);
  }
  if (T <= 0.0 || t >= T)
  {
    return target;
  }
  const double s = std::max(0.0, t / T);
  return start + (target - start) * s * s * (3.0 - 2.0 * s);
}

namespace
{
/// RowStart of the CSR rows (one entry per ring neighbour): valences counted
/// from the triangles, then summed up.
void RowStarts(const std::vector<Triangle>& triangles, std::size_t nv, std::vector<std::size_t>& rowStart)
{
  rowStart.assign(nv + 1, 0);
  std::size_t* count = rowStart.data() + 1;
  for (const Triangle& t : triangles)
  {
    ++count[t[0]];
    ++count[t[1]];
    ++count[t[2]];
  }
  for (std::size_t v = 0; v < nv; ++v)
  {
    rowStart[v + 1] += rowStart[v];
  }
}
} // namespace

void SurfaceSolver::ComputeGeometry()
{
  const SurfaceMesh& m = this->Mesh;
  const std::size_t nf = m.Triangles.size(), nv = m.X.size();
  const int threads = this->ThreadCount();
  const double s = this->Params.TimeStep * this->Params.TimeStep * this->Params.SurfaceTension;
  // The rows' extents first, so that the ring pass can write the tension
  // matrix M + s K directly (a separate assembly pass gathered the weights
  // a second time).
  RowStarts(m.Triangles, nv, this->RowStart);
  this->FaceCross.resize(nf);
  this->FaceArea2.resize(nf);
  this->HalfWeight.resize(3 * nf);
  this->Mass.resize(nv);
  this->Normal.resize(nv);
  this->StiffX.resize(nv);
  this->Curvature.resize(nv);
  this->Diagonal.resize(nv);
  this->VertexComponent.resize(nv);
  this->Column.resize(this->RowStart[nv]);
  this->Value.resize(this->RowStart[nv]);
  // Raw pointers: through `this` the compiler reloads every vector's data
  // pointer after each store (measured: a third of these loops' time).
  const Vec3* x = m.X.data();
  const Triangle* tri = m.Triangles.data();
  const int* component = m.Component.data();
  const std::size_t* opp = this->Topology.Opposite.data();
  const std::size_t* vh = this->Topology.VertexHalfedge.data();
  const std::size_t* rowStart = this->RowStart.data();
  Vec3* faceCross = this->FaceCross.data();
  double* faceArea2 = this->FaceArea2.data();
  double* weight = this->HalfWeight.data();
  double* mass = this->Mass.data();
  Vec3* normal = this->Normal.data();
  Vec3* stiffX = this->StiffX.data();
  double* curvature = this->Curvature.data();
  double* diagonal = this->Diagonal.data();
  int* vertexComponent = this->VertexComponent.data();
  ColumnIndex* column = this->Column.data();
  double* value = this->Value.data();
  ParallelFor(nf, threads, [=](std::size_t f) {
    const Triangle& t = tri[f];
    // References, not copies: GCC moved copied Vec3s through the stack with
    // overlapping 16-byte loads, a store-forwarding stall each (measured:
    // over half of this loop's time).
    const Vec3 &a = x[t[0]], &b = x[t[1]], &c = x[t[2]];
    const Vec3 cross = Cross(b - a, c - a);
    const double area2 = Norm(cross);
    faceCross[f] = cross;
    faceArea2[f] = area2;
    // Halfedge k runs from corner k to k + 1: its weight is half the
    // cotangent of the angle at corner k + 2, dot / |cross| with the same
    // |cross| (twice the area) at every corner.
    weight[3 * f] = 0.5 * Cotangent(Dot(a - c, b - c), area2);
    weight[3 * f + 1] = 0.5 * Cotangent(Dot(b - a, c - a), area2);
    weight[3 * f + 2] = 0.5 * Cotangent(Dot(c - b, a - b), area2);
  });
  ParallelFor(nv, threads, [=](std::size_t v) {
    const std::size_t h0 = vh[v];
    std::size_t h = h0, e = rowStart[v];
    double area = 0.0, sum = 0.0;
    Vec3 n{}, kx{};
    const Vec3 xv = x[v];
    do
    {
      const std::size_t f = h / 3, k = h - 3 * f;
      const std::size_t target = tri[f][k == 2 ? 0 : k + 1];
      const double w = weight[h] + weight[opp[h]];
      area += faceArea2[f];
      n += faceCross[f];
      kx += w * (xv - x[target]);
      column[e] = static_cast<ColumnIndex>(target);
      value[e] = -s * w;
      sum += w;
      ++e;
      h = opp[k == 0 ? h + 2 : h - 1];
    } while (h != h0);
    mass[v] = area / 6.0;
    const double ln = Norm(n);
    normal[v] = ln > 0.0 ? (1.0 / ln) * n : Vec3{};
    stiffX[v] = kx;
    diagonal[v] = mass[v] + s * sum;
    curvature[v] = mass[v] > 0.0 ? Dot(kx, normal[v]) / mass[v] : 0.0;
    vertexComponent[v] = component[h0 / 3];
  });
}

void SurfaceSolver::ComputeDriveAcceleration()
{
  const std::size_t nv = this->Mesh.X.size();
  this->DriveAcceleration.assign(nv, Vec3{});
  const SolverParameters& p = this->Params;
  if (!this->DriveSource || !(p.DrivingStrength > 0.0))
  {
    return;
  }
  this->DriveSource->Acceleration(
    this->Mesh.X.data(), this->Normal.data(), nv, this->CurrentTime, this->DriveAcceleration.data());
  for (std::size_t v = 0; v < nv; ++v)
  {
    Vec3 a = p.DrivingStrength * this->DriveAcceleration[v];
    if (p.NormalForceOnly)
    {
      a = Dot(a, this->Normal[v]) * this->Normal[v];
    }
    this->DriveAcceleration[v] = a;
  }
}

void SurfaceSolver::UpdateDiagnostics()
{
  if (this->Mesh.X.empty())
  {
    return;
  }
  this->ComputeGeometry();
  this->ComputeDriveAcceleration();
}

bool SurfaceSolver::SolveTension()
{
  const SurfaceMesh& m = this->Mesh;
  const std::size_t nv = m.X.size();
  const int threads = this->ThreadCount();
  const SolverParameters& p = this->Params;
  const double dt = p.TimeStep;
  const double s = dt * dt * p.SurfaceTension;
  std::vector<Vec3>& y = this->ScratchXs;
  y.resize(nv);
  this->ScratchQ.resize(nv);
  // Right-hand side M (x + dt v + dt^2 a) and the start: a Jacobi-damped
  // explicit step (the explicit step itself for a small dt; bounded for a
  // large one).
  std::vector<Vec3>& rhs = this->ScratchQ; // free until the iteration starts
  const std::array<double, 2> scale = ParallelSums<2>(nv, threads, [&](std::size_t v, std::array<double, 2>& acc) {
    const Vec3 pred = m.X[v] + dt * m.V[v] + (dt * dt) * this->DriveAcceleration[v];
    rhs[v] = this->Mass[v] * pred;
    y[v] = pred - (s / this->Diagonal[v]) * this->StiffX[v];
    const Vec3 k = s * this->StiffX[v];
    acc[0] += Dot(k, k);
    acc[1] += this->Mass[v] * this->Mass[v];
  });
  if (!(s > 0.0))
  {
    ParallelFor(nv, threads, [&](std::size_t v) { y[v] = (1.0 / this->Mass[v]) * rhs[v]; });
    this->Iterations = 0;
    return true;
  }
  if (this->Method == TensionSolve::SparseCholesky)
  {
    this->Iterations = 0;
    return this->SolveTensionCholesky(rhs);
  }
  const double tol2 = SolveTolerance * SolveTolerance * scale[0] +
    1e-30 * scale[1] * this->InitialScale * this->InitialScale;
  return this->ConjugateGradient(tol2);
}

bool SurfaceSolver::ConjugateGradient(double tol2)
{
  // Jacobi-preconditioned CG from the guess in ScratchXs for the right-hand
  // side in ScratchQ (which then serves as the product A p).
  const std::size_t nv = this->Mesh.X.size();
  const int threads = this->ThreadCount();
  this->ScratchR.resize(nv);
  this->ScratchZ.resize(nv);
  this->ScratchP.resize(nv);
  const double* diagonal = this->Diagonal.data();
  const double* value = this->Value.data();
  const ColumnIndex* column = this->Column.data();
  const std::size_t* rowStart = this->RowStart.data();
  auto multiply = [=](const Vec3* p, std::size_t v) {
    Vec3 out = diagonal[v] * p[v];
    for (std::size_t e = rowStart[v]; e < rowStart[v + 1]; ++e)
    {
      out += value[e] * p[column[e]];
    }
    return out;
  };
  Vec3* yp = this->ScratchXs.data();
  Vec3* rp = this->ScratchR.data();
  Vec3* zp = this->ScratchZ.data();
  Vec3* dp = this->ScratchP.data();
  Vec3* qp = this->ScratchQ.data();
  const Vec3* bp = qp;
  std::array<double, 4> rz = ParallelSums<4>(nv, threads, [=](std::size_t v, std::array<double, 4>& acc) {
    rp[v] = bp[v] - multiply(yp, v);
    zp[v] = (1.0 / diagonal[v]) * rp[v];
    dp[v] = zp[v];
    acc[0] += rp[v].x * zp[v].x;
    acc[1] += rp[v].y * zp[v].y;
    acc[2] += rp[v].z * zp[v].z;
    acc[3] += Dot(rp[v], rp[v]);
  });
  int it = 0;
  // The three coordinates are three independent systems with one matrix:
  // one pass over the matrix serves all three.
  while (rz[3] > tol2 && it < MaxSolveIterations)
  {
    const std::array<double, 3> pq = ParallelSums<3>(nv, threads, [=](std::size_t v, std::array<double, 3>& acc) {
      qp[v] = multiply(dp, v);
      acc[0] += dp[v].x * qp[v].x;
      acc[1] += dp[v].y * qp[v].y;
      acc[2] += dp[v].z * qp[v].z;
    });
    const Vec3 alpha{ pq[0] > 0.0 ? rz[0] / pq[0] : 0.0, pq[1] > 0.0 ? rz[1] / pq[1] : 0.0,
      pq[2] > 0.0 ? rz[2] / pq[2] : 0.0 };
    const std::array<double, 4> next = ParallelSums<4>(nv, threads, [=](std::size_t v, std::array<double, 4>& acc) {
      yp[v] += Hadamard(alpha, dp[v]);
      rp[v] = rp[v] - Hadamard(alpha, qp[v]);
      zp[v] = (1.0 / diagonal[v]) * rp[v];
      acc[0] += rp[v].x * zp[v].x;
      acc[1] += rp[v].y * zp[v].y;
      acc[2] += rp[v].z * zp[v].z;
      acc[3] += Dot(rp[v], rp[v]);
    });
    const Vec3 beta{ rz[0] > 0.0 ? next[0] / rz[0] : 0.0, rz[1] > 0.0 ? next[1] / rz[1] : 0.0,
      rz[2] > 0.0 ? next[2] / rz[2] : 0.0 };
    ParallelFor(nv, threads, [=](std::size_t v) { dp[v] = zp[v] + Hadamard(beta, dp[v]); });
    rz = next;
    ++it;
    if (!std::isfinite(rz[3]))
    {
      break;
    }
  }
  this->Iterations = it;
  return std::isfinite(rz[3]);
}

bool SurfaceSolver::SolveTensionCholesky(const std::vector<Vec3>& rhs)
{
  const std::size_t nv = this->Mesh.X.size();
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(nv + this->Column.size());
  for (std::size_t v = 0; v < nv; ++v)
  {
    const int row = static_cast<int>(v);
    entries.emplace_back(row, row, this->Diagonal[v]);
    for (std::size_t e = this->RowStart[v]; e < this->RowStart[v + 1]; ++e)
    {
      entries.emplace_back(row, static_cast<int>(this->Column[e]), this->Value[e]);
    }
  }
  Eigen::SparseMatrix<double> A(static_cast<int>(nv), static_cast<int>(nv));
  A.setFromTriplets(entries.begin(), entries.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  if (ldlt.info() != Eigen::Success)
  {
    return false;
  }
  Eigen::MatrixXd b(static_cast<Eigen::Index>(nv), 3);
  for (std::size_t v = 0; v < nv; ++v)
  {
    b(static_cast<Eigen::Index>(v), 0) = rhs[v].x;
    b(static_cast<Eigen::Index>(v), 1) = rhs[v].y;
    b(static_cast<Eigen::Index>(v), 2) = rhs[v].z;
  }
  const Eigen::MatrixXd x = ldlt.solve(b);
  std::vector<Vec3>& y = this->ScratchXs;
  for (std::size_t v = 0; v < nv; ++v)
  {
    const Eigen::Index i = static_cast<Eigen::Index>(v);
    y[v] = { x(i, 0), x(i, 1), x(i, 2) };
  }
  return ldlt.info() == Eigen::Success && std::isfinite(x.sum());
}

void SurfaceSolver::UnitNormals(const std::vector<Vec3>& xs)
{
  const SurfaceMesh& m = this->Mesh;
  const std::size_t nf = m.Triangles.size(), nv = m.X.size();
  const int threads = this->ThreadCount();
  ParallelFor(nf, threads, [&](std::size_t f) {
    const Triangle& t = m.Triangles[f];
    this->FaceCross[f] = Cross(xs[t[1]] - xs[t[0]], xs[t[2]] - xs[t[0]]);
  });
  std::vector<Vec3>& n = this->Normal;
  const std::vector<std::size_t>& opp = this->Topology.Opposite;
  ParallelFor(nv, threads, [&](std::size_t v) {
    const std::size_t h0 = this->Topology.VertexHalfedge[v];
    std::size_t h = h0;
    Vec3 normal{};
    do
    {
      normal += this->FaceCross[h / 3];
      h = opp[PrevHalfedge(h)];
    } while (h != h0);
    const double ln = Norm(normal);
    n[v] = ln > 0.0 ? (1.0 / ln) * normal : Vec3{};
  });
}

bool SurfaceSolver::VolumeOffsets()
{
  const SurfaceMesh& m = this->Mesh;
  const std::size_t nf = m.Triangles.size();
  const int threads = this->ThreadCount();
  const std::vector<Vec3>& xs = this->ScratchXs;
  const SolverParameters& p = this->Params;
  const double dt = p.TimeStep;
  this->UnitNormals(xs);
  const std::vector<Vec3>& n = this->Normal;
  // V(d) of each bubble, offset by d along the normals, is the cubic
  // (c0 + c1 d + c2 d^2 + c3 d^3) / 6, summed over its triangles relative to
  // one of its points (translation-invariant for a closed surface).
  const std::size_t nc = this->TargetVolume.size();
  std::vector<Vec3> origin(nc);
  std::vector<char> have(nc, 0);
  std::size_t found = 0;
  for (std::size_t f = 0; f < nf && found < nc; ++f)
  {
    const std::size_t c = static_cast<std::size_t>(m.Component[f]);
    if (!have[c])
    {
      origin[c] = xs[m.Triangles[f][0]];
      have[c] = 1;
      ++found;
    }
  }
  std::vector<std::array<double, 4>> partial(SumBlocks * nc, std::array<double, 4>{});
  const long long blocks = static_cast<long long>(SumBlocks);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (long long b = 0; b < blocks; ++b)
  {
    const std::size_t lo = nf * static_cast<std::size_t>(b) / SumBlocks;
    const std::size_t hi = nf * static_cast<std::size_t>(b + 1) / SumBlocks;
    // Sums in registers over each run of one component's triangles (a
    // store to the partial array per triangle made every term a round trip
    // through memory).
    std::size_t c = nc;
    std::array<double, 4> acc{};
    for (std::size_t f = lo; f < hi; ++f)
    {
      const Triangle& t = m.Triangles[f];
      const std::size_t cf = static_cast<std::size_t>(m.Component[f]);
      if (cf != c)
      {
        if (c < nc)
        {
          std::array<double, 4>& out = partial[static_cast<std::size_t>(b) * nc + c];
          for (int j = 0; j < 4; ++j)
          {
            out[j] += acc[j];
          }
        }
        c = cf;
        acc = {};
      }
      const Vec3& o = origin[c];
      const Vec3 p0 = xs[t[0]] - o, p1 = xs[t[1]] - o, p2 = xs[t[2]] - o;
      const Vec3 &n0 = n[t[0]], &n1 = n[t[1]], &n2 = n[t[2]];
      acc[0] += Dot(p0, Cross(p1, p2));
      acc[1] += Dot(n0, Cross(p1, p2)) + Dot(p0, Cross(n1, p2)) + Dot(p0, Cross(p1, n2));
      acc[2] += Dot(p0, Cross(n1, n2)) + Dot(n0, Cross(p1, n2)) + Dot(n0, Cross(n1, p2));
      acc[3] += Dot(n0, Cross(n1, n2));
    }
    if (c < nc)
    {
      std::array<double, 4>& out = partial[static_cast<std::size_t>(b) * nc + c];
      for (int j = 0; j < 4; ++j)
      {
        out[j] += acc[j];
      }
    }
  }
  this->Corrections.assign(nc, 0.0);
  for (std::size_t c = 0; c < nc; ++c)
  {
    std::array<double, 4> k{};
    for (std::size_t b = 0; b < SumBlocks; ++b)
    {
      for (int j = 0; j < 4; ++j)
      {
        k[j] += partial[b * nc + c][j] / 6.0;
      }
    }
    const double target = this->TargetVolumeAt(static_cast<int>(c), this->CurrentTime + dt);
    if (!(k[1] > 0.0) || !std::isfinite(k[0]))
    {
      this->Error = "the volume correction of bubble " + std::to_string(c) +
        " failed (the surface folded or became non-finite); lower TimeStep or raise Attenuation";
      return false;
    }
    const double d = VolumeOffset(k, target);
    if (!std::isfinite(d))
    {
      this->Error = "the volume correction of bubble " + std::to_string(c) + " is not finite; lower TimeStep";
      return false;
    }
    this->Corrections[c] = d;
  }
  return true;
}

SurfaceSolver::Status SurfaceSolver::CorrectAndMove()
{
  if (!this->VolumeOffsets())
  {
    return Status::NonFinite;
  }
  SurfaceMesh& m = this->Mesh;
  const std::size_t nv = m.X.size();
  const int threads = this->ThreadCount();
  const std::vector<Vec3>& xs = this->ScratchXs;
  const std::vector<Vec3>& n = this->Normal;
  const SolverParameters& p = this->Params;
  const double dt = p.TimeStep;
  const double damp = std::exp(-p.Attenuation * dt);
  const double limit = 1e6 * std::max(this->InitialScale, 1e-300);
  const Vec3 anchor = m.X[0];
  // Feed-forward (a moving target, as BubbleSolver): the velocity is damped
  // relative to the target's own, u_T at x_new and the end of the step.
  const SurfaceDrive* moving = this->DriveSource && p.TargetVelocityFeedForward && p.Attenuation > 0.0 &&
      this->DriveSource->HasTargetVelocity(this->CurrentTime + dt)
    ? this->DriveSource
    : nullptr;
  const double tEnd = this->CurrentTime + dt;
  const std::array<double, 2> bad = ParallelSums<2>(nv, threads, [&](std::size_t v, std::array<double, 2>& acc) {
    const Vec3 xn = xs[v] + this->Corrections[static_cast<std::size_t>(this->VertexComponent[v])] * n[v];
    if (!Finite(xn))
    {
      acc[0] += 1.0;
      return;
    }
    const Vec3 far = xn - anchor;
    if (std::max({ std::abs(far.x), std::abs(far.y), std::abs(far.z) }) > limit)
    {
      acc[1] += 1.0;
    }
    m.V[v] = (damp / dt) * (xn - m.X[v]);
    if (moving)
    {
      m.V[v] += (1.0 - damp) * moving->TargetVelocity(tEnd, xn);
    }
    m.X[v] = xn;
  });
  if (bad[0] > 0.0)
  {
    this->Error = "the simulation produced a NaN or infinite position; lower TimeStep, DrivingStrength or "
                  "SurfaceTension";
    return Status::NonFinite;
  }
  if (bad[1] > 0.0)
  {
    this->Error = "a bubble ran away (a vertex moved beyond a million times the scene size); lower TimeStep or "
                  "DrivingStrength";
    return Status::Runaway;
  }
  return Status::Ok;
}

SurfaceSolver::Status SurfaceSolver::Step()
{
  std::string err;
  if (!BubbleSolver::ValidateParameters(this->Params, err))
  {
    this->Error = err;
    return Status::BadParameters;
  }
  if (this->Mesh.Triangles.empty())
  {
    this->Error = "there is no surface to simulate: SetSurface first";
    return Status::BadParameters;
  }
  if (this->Film.Enabled && !ValidateFilmParameters(this->Film, err))
  {
    this->Error = err;
    return Status::BadParameters;
  }
  if (this->Film.Enabled && this->Thickness.size() != this->Mesh.X.size())
  {
    this->StartFilm();
  }
  std::vector<double>* thickness = this->Film.Enabled ? &this->Thickness : nullptr;
  const SolverParameters& p = this->Params;
  const double L = p.EdgeLength > 0.0 ? p.EdgeLength : this->EdgeLength;
  this->Remeshed = RemeshStats{};
  if (p.Remesh)
  {
    this->Remeshed = RemeshSurface(this->Mesh, this->Topology, L, this->ThreadCount(), thickness);
  }
  const std::size_t nv = this->Mesh.X.size();
  if (nv > std::max(RunawayMinimumVertices, RunawayGrowthFactor * this->InitialVertexCount) ||
    nv > std::numeric_limits<ColumnIndex>::max())
  {
    this->Error = "the surface wrinkled into " + std::to_string(nv) + " vertices (from " +
      std::to_string(this->InitialVertexCount) +
      "): the flow is unstable with these parameters, or EdgeLength is far too small; raise Attenuation or "
      "EdgeLength, or lower DrivingStrength or TimeStep";
    return Status::Runaway;
  }
  this->ComputeGeometry();
  if (thickness)
  {
    this->ConserveAndSpreadFilm();
  }
  this->ComputeDriveAcceleration();
  if (!this->SolveTension())
  {
    this->Error = "the tension solve produced a NaN or infinite value; lower TimeStep or SurfaceTension";
    return Status::NonFinite;
  }
  const Status st = this->CorrectAndMove();
  if (st != Status::Ok)
  {
    return st;
  }
  if (thickness)
  {
    this->StretchFilm();
  }
  ++this->Steps;
  this->CurrentTime = static_cast<double>(this->Steps) * p.TimeStep;
  return Status::Ok;
}

} // namespace bubbleflow
