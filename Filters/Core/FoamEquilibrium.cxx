/**
 * @file FoamEquilibrium.cxx
 * @brief Equilibrate (FoamSolver.h): a free foam relaxed to rest, Plateau's
 * laws and the Young-Laplace law at fixed areas, by the flow's own step run
 * as an accelerated minimisation of the film length.
 *
 * Why the flow's step: with the pressures in the right-hand side, its fixed
 * point is exactly the discrete balance sigma grad L = sum_r p_r grad A_r
 * (the stationary point of the polygon length at the polygon areas, Surface
 * Evolver's string model), whatever the time step and the masses. Only the
 * path there changes:
 *  - the time step is a pseudo time step sized to the slowest mode. A
 *    free foam's slowest shape modes have omega ~ sqrt(3 sigma) / R (mode 2
 *    of a bubble of radius R, METHOD.md section 2), so the physical flow
 *    with dt = 0.1 and the drive's critical damping (Attenuation 4) is over-
 *    damped by gamma / omega ~ 100 and needs 10^4 steps. With dt ~ 0.6 R /
 *    sqrt(sigma) the semi-implicit tension (M + sigma dt^2 K) is close to a
 *    Newton step on every mode (K, the edge Laplacian, is the length's
 *    Hessian on normal modes up to (n^2 - 1) / n^2), and the momentum
 *    factor 0.4 per step (heavy ball) takes the slow modes the rest of
 *    the way: about 20 to 40 iterations to 1e-6;
 *  - that step is too stiff for conjugate gradients (condition number
 *    1 + 4 sigma dt^2 / h^2 ~ 10^4 to 10^5), so the tension is solved by a
 *    sparse LDL^T of the 2n x 2n system (the junction masses couple x and y);
 *  - far from rest a full step overshoots (the pressures are lagged by one
 *    step), so the step starts at an eighth of its ceiling and grows by 1.5
 *    per iteration; when the length grows at fixed areas the momentum is
 *    dropped and the step halved (FIRE's restart, Bitzek et al., PRL 97,
 *    170201, 2006);
 *  - the first iteration's pressures are the least-squares fit of the
 *    pressure forces to the tension (zero lagged pressure would let the
 *    stiff step collapse every bubble towards its centroid).
 * At rest means: every area at its final target (after AreaRampTime) and
 * an iteration that changed the shape by less than the tolerance x
 * EdgeLength: junctions by their move, film vertices by their move along
 * the normal, each connected piece's rigid move taken out first. Why
 * not lower than the default 1e-4 EdgeLength: vertices keep sliding along
 * their films at a rate that hardly decays (K's tangential stiffness is ~
 * 1 / h where the length's is ~ kappa^2 h), and a junction's discrete rest
 * position depends on its first edges' lengths (by theta^2 / 8), so the
 * junctions creep with them, by some 1e-5 EdgeLength per iteration after
 * an area ramp, changing the angles by 1e-4 deg over thousands of
 * iterations. The net force |sigma grad_i L - sum_r p_r grad_i A_r| is
 * reported (EquilibriumResidual), not the stop, for the same reason.
 */
#include "FoamGeometry.h"
#include "FoamSolver.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>

namespace bubbleflow
{

using detail::AreaGradients;
using detail::GramMatrix;
using detail::JunctionGradient;

namespace
{
/// The pseudo time step's ceiling, in R / sqrt(sigma) (R: the mean bubble
/// radius sqrt(A / pi)): omega dt ~ 1 on mode 2 of the mean bubble.
constexpr double RelaxStepScale = 0.6;
constexpr double Pi = 3.14159265358979323846;
/// The first iteration's share of the ceiling, the growth per iteration
/// and the cut when the length grows.
constexpr double RelaxStartShare = 0.125;
constexpr double RelaxGrowth = 1.5;
constexpr double RelaxCut = 0.5;
/// The smallest step, as a share of the ceiling (the cuts stop there).
constexpr double RelaxMinimumShare = 1e-3;
/// Momentum kept per iteration (v <- RelaxMomentum (x_new - x) / dt):
/// about the heavy ball's optimum for the slowest mode at omega dt ~ 1.
constexpr double RelaxMomentum = 0.4;
/// The length counts as grown beyond this relative change (rounding and
/// remeshing change it by far less).
constexpr double RelaxLengthSlack = 1e-12;
/// An area target counts as final within this relative difference.
constexpr double SettledArea = 1e-12;
} // namespace

bool FoamSolver::Equilibrating() const
{
  return this->Equilibrate && !this->Field && !this->Target && this->Params.SurfaceTension > 0.0;
}

std::vector<double> FoamSolver::Pressures() const
{
  std::vector<double> p(this->Lambda.size(), 0.0);
  const double dt2 = this->LambdaTimeStep * this->LambdaTimeStep;
  for (std::size_t r = 0; r < p.size() && dt2 > 0.0; ++r)
  {
    p[r] = this->Lambda[r] / dt2;
  }
  return p;
}

double FoamSolver::TotalFilmLength() const
{
  double length = 0.0;
  for (const FoamFilm& f : this->Net.Films)
  {
    for (std::size_t k = 0; k + 1 < f.Points.size(); ++k)
    {
      length += Norm(this->Net.X[f.Points[k + 1]] - this->Net.X[f.Points[k]]);
    }
  }
  return length;
}

void FoamSolver::BeginRelaxation()
{
  const bool first = !(this->RelaxDtMax > 0.0);
  if (first)
  {
    double area = 0.0;
    std::size_t count = 0;
    for (std::size_t r = 0; r < this->Net.RegionCount(); ++r)
    {
      const double a = this->TargetAreaAt(static_cast<int>(r), HUGE_VAL);
      if (a > 0.0)
      {
        area += a;
        ++count;
      }
    }
    const double radius = count > 0 ? std::sqrt(area / static_cast<double>(count) / Pi) : this->EdgeLength;
    this->RelaxDtMax = RelaxStepScale * std::max(radius, this->EdgeLength) / std::sqrt(this->Params.SurfaceTension);
    this->RelaxDt = RelaxStartShare * this->RelaxDtMax;
    // The relaxation starts from rest whatever the input's velocities.
    std::fill(this->Net.V.begin(), this->Net.V.end(), Vec2{});
  }
  this->StepDt = this->RelaxDt;
  this->StepDamp = RelaxMomentum;
  if (first)
  {
    this->FitPressures();
  }
  this->RelaxLength = this->TotalFilmLength();
  this->RelaxStart = this->Net.X;
}

void FoamSolver::EndRelaxation()
{
  ++this->RelaxIterations;
  // The areas were just corrected to their targets at the step's end time:
  // settled once those are the final ones (the ramp is over, or there was
  // nothing to ramp).
  const double t = this->CurrentTime + this->Params.TimeStep;
  bool settled = true;
  for (std::size_t r = 0; r < this->Net.RegionCount() && settled; ++r)
  {
    const double target = this->Net.TargetArea[r];
    settled = std::abs(this->TargetAreaAt(static_cast<int>(r), t) - target) <= SettledArea * target;
  }
  const double length = this->TotalFilmLength();
  if (settled && length > this->RelaxLength * (1.0 + RelaxLengthSlack))
  {
    // Overshoot: drop the momentum and take a shorter step.
    std::fill(this->Net.V.begin(), this->Net.V.end(), Vec2{});
    this->RelaxDt = std::max(RelaxCut * this->RelaxDt, RelaxMinimumShare * this->RelaxDtMax);
    ++this->RelaxRestarts;
  }
  else
  {
    this->RelaxDt = std::min(RelaxGrowth * this->RelaxDt, this->RelaxDtMax);
  }
  this->Residual = this->NetForceResidual();
  this->Motion = this->ShapeChange() / this->EdgeLength;
  if (settled && this->Motion < this->RestTolerance)
  {
    this->Resting = true;
    std::fill(this->Net.V.begin(), this->Net.V.end(), Vec2{});
  }
}

void FoamSolver::FitPressures()
{
  // min_p sum_i |sigma grad_i L - sum_r p_r grad_i A_r|^2_{M_i^-1}:
  // G p = c, c_r = sigma sum_i grad_i A_r . M_i^-1 grad_i L.
  const std::vector<Vec2>& x = this->Net.X;
  const std::size_t regions = this->Net.RegionCount();
  if (regions == 0)
  {
    return;
  }
  std::vector<Vec2> gradL(x.size(), Vec2{});
  for (std::size_t e = 0; e < this->Edges.size(); ++e)
  {
    const Vec2 f = this->EdgeWeight[e] * (x[this->Edges[e].A] - x[this->Edges[e].B]);
    gradL[this->Edges[e].A] = gradL[this->Edges[e].A] + f;
    gradL[this->Edges[e].B] = gradL[this->Edges[e].B] - f;
  }
  std::vector<Vec2> grad;
  std::vector<JunctionGradient> junction;
  AreaGradients(this->Net.Films, x, grad, junction);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(regions));
  for (const FoamFilm& f : this->Net.Films)
  {
    const std::vector<std::size_t>& p = f.Points;
    const bool closed = f.Closed();
    const std::size_t n = closed ? p.size() - 1 : p.size();
    double w = 0.0;
    for (std::size_t k = closed ? 0 : 1; k < (closed ? n : n - 1); ++k)
    {
      w += Dot(grad[p[k]], gradL[p[k]]) / this->Mass.M[p[k]];
    }
    if (f.Left >= 0)
    {
      c[f.Left] += w;
    }
    if (f.Right >= 0)
    {
      c[f.Right] -= w;
    }
  }
  for (const JunctionGradient& j : junction)
  {
    if (j.Region >= 0)
    {
      c[j.Region] += Dot(j.G, this->Mass.Over(j.Vertex, gradL[j.Vertex]));
    }
  }
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(
    GramMatrix(this->Net.Films, grad, junction, this->Mass, regions));
  if (ldlt.info() != Eigen::Success)
  {
    return; // left at zero; the area correction finds the pressures
  }
  const Eigen::VectorXd p = ldlt.solve(c);
  const double scale = this->Params.SurfaceTension * this->StepDt * this->StepDt;
  this->Lambda.assign(regions, 0.0);
  for (std::size_t r = 0; r < regions; ++r)
  {
    this->Lambda[r] = std::isfinite(p[r]) ? scale * p[r] : 0.0;
  }
  this->LambdaTimeStep = this->StepDt;
}

void FoamSolver::SolveTensionDirect(double s, std::vector<Vec2>& d)
{
  // (M + s K) d = -s K r, unknowns interleaved (x_0, y_0, x_1, ...).
  const std::vector<Vec2>& r = this->Rhs;
  const std::size_t n = r.size();
  const detail::NodeMasses& mass = this->Mass;
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(4 * n + 8 * this->Edges.size());
  for (std::size_t i = 0; i < n; ++i)
  {
    const Eigen::Index a = static_cast<Eigen::Index>(2 * i);
    if (mass.IsJunction(i))
    {
      const detail::NodeMasses::Tensor& m = mass.T[mass.Block[i]];
      t.emplace_back(a, a, m.XX);
      t.emplace_back(a, a + 1, m.XY);
      t.emplace_back(a + 1, a, m.XY);
      t.emplace_back(a + 1, a + 1, m.YY);
    }
    else
    {
      t.emplace_back(a, a, mass.M[i]);
      t.emplace_back(a + 1, a + 1, mass.M[i]);
    }
  }
  Eigen::VectorXd b = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(2 * n));
  for (std::size_t e = 0; e < this->Edges.size(); ++e)
  {
    const double w = s * this->EdgeWeight[e];
    const std::size_t ia = this->Edges[e].A, ib = this->Edges[e].B;
    const Eigen::Index a = static_cast<Eigen::Index>(2 * ia), c = static_cast<Eigen::Index>(2 * ib);
    for (Eigen::Index k = 0; k < 2; ++k)
    {
      t.emplace_back(a + k, a + k, w);
      t.emplace_back(c + k, c + k, w);
      t.emplace_back(a + k, c + k, -w);
      t.emplace_back(c + k, a + k, -w);
    }
    const Vec2 f = w * (r[ia] - r[ib]);
    b[a] -= f.x;
    b[a + 1] -= f.y;
    b[c] += f.x;
    b[c + 1] += f.y;
  }
  Eigen::SparseMatrix<double> A(static_cast<Eigen::Index>(2 * n), static_cast<Eigen::Index>(2 * n));
  A.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  d.assign(n, Vec2{});
  if (ldlt.info() != Eigen::Success)
  {
    return; // M is positive definite: not reached; no tension step then
  }
  const Eigen::VectorXd z = ldlt.solve(b);
  for (std::size_t i = 0; i < n; ++i)
  {
    d[i] = Vec2{ z[static_cast<Eigen::Index>(2 * i)], z[static_cast<Eigen::Index>(2 * i + 1)] };
  }
}

double FoamSolver::ShapeChange() const
{
  // The move of this iteration less each connected piece's rigid part (a
  // free foam may translate and turn: its length and areas do not change,
  // and a drift of the mass-weighted centre, as the masses change with the
  // vertices sliding along their films, never stops); then junctions by
  // their whole move, film vertices by their move along the film's normal
  // (the chord of their neighbours turned by 90 degrees).
  const std::vector<Vec2>& x = this->Net.X;
  const std::vector<Vec2>& x0 = this->RelaxStart;
  const std::size_t n = x.size();
  std::vector<std::size_t> piece(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    piece[i] = i;
  }
  auto root = [&piece](std::size_t i) {
    while (piece[i] != i)
    {
      piece[i] = piece[piece[i]];
      i = piece[i];
    }
    return i;
  };
  for (const FoamFilm& f : this->Net.Films)
  {
    for (std::size_t k = 1; k < f.Points.size(); ++k)
    {
      piece[root(f.Points[k])] = root(f.Points[0]);
    }
  }
  struct Rigid
  {
    double Count{ 0.0 };
    Vec2 Centre, Shift;
    double Turn{ 0.0 }, Spread{ 0.0 };
  };
  std::vector<Rigid> rigid(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    Rigid& r = rigid[root(i)];
    r.Count += 1.0;
    r.Centre = r.Centre + x0[i];
    r.Shift = r.Shift + (x[i] - x0[i]);
  }
  for (Rigid& r : rigid)
  {
    if (r.Count > 0.0)
    {
      r.Centre = (1.0 / r.Count) * r.Centre;
      r.Shift = (1.0 / r.Count) * r.Shift;
    }
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    Rigid& r = rigid[root(i)];
    const Vec2 q = x0[i] - r.Centre;
    r.Turn += Cross(q, x[i] - x0[i] - r.Shift);
    r.Spread += Dot(q, q);
  }
  auto move = [&](std::size_t i) {
    const Rigid& r = rigid[root(i)];
    const double w = r.Spread > 0.0 ? r.Turn / r.Spread : 0.0;
    const Vec2 q = x0[i] - r.Centre;
    return x[i] - x0[i] - r.Shift - w * Vec2{ -q.y, q.x };
  };
  double worst = 0.0;
  for (const FoamFilm& f : this->Net.Films)
  {
    const std::vector<std::size_t>& p = f.Points;
    const bool closed = f.Closed();
    const std::size_t m = closed ? p.size() - 1 : p.size();
    if (!closed)
    {
      worst = std::max({ worst, Norm(move(p[0])), Norm(move(p[m - 1])) });
    }
    for (std::size_t k = closed ? 0 : 1; k < (closed ? m : m - 1); ++k)
    {
      const Vec2 dx = move(p[k]);
      const Vec2 chord = x[p[k + 1 == m ? 0 : k + 1]] - x[p[k == 0 ? m - 1 : k - 1]];
      const double c = Norm(chord);
      worst = std::max(worst, c > 0.0 ? std::abs(Cross(chord, dx)) / c : Norm(dx));
    }
  }
  return worst;
}

double FoamSolver::NetForceResidual()
{
  // sigma grad L - sum_r p_r grad A_r at the new positions, p_r = Lambda_r
  // / (sigma dt^2) in units of sigma (Lambda is the pressure x dt^2).
  const std::vector<Vec2>& x = this->Net.X;
  const double sigma = this->Params.SurfaceTension;
  const double dt2 = this->StepDt * this->StepDt;
  std::vector<Vec2> force(x.size(), Vec2{});
  for (const FoamFilm& f : this->Net.Films)
  {
    for (std::size_t k = 0; k + 1 < f.Points.size(); ++k)
    {
      const std::size_t a = f.Points[k], b = f.Points[k + 1];
      const Vec2 e = x[b] - x[a];
      const double l = Norm(e);
      if (l > 0.0)
      {
        const Vec2 u = (1.0 / l) * e; // -grad L pulls both ends together
        force[a] = force[a] + u;
        force[b] = force[b] - u;
      }
    }
  }
  std::vector<Vec2> grad;
  std::vector<JunctionGradient> junction;
  AreaGradients(this->Net.Films, x, grad, junction);
  auto pressure = [&](int r) { return r >= 0 ? this->Lambda[r] / (sigma * dt2) : 0.0; };
  // Inside a film only the normal part counts: the tangential one only
  // spaces the vertices along the film (second order in the curvature, and
  // reset by remeshing), it does not change the shape.
  double worst = 0.0;
  for (const FoamFilm& f : this->Net.Films)
  {
    const std::vector<std::size_t>& p = f.Points;
    const bool closed = f.Closed();
    const std::size_t n = closed ? p.size() - 1 : p.size();
    const double dp = pressure(f.Left) - pressure(f.Right);
    for (std::size_t k = closed ? 0 : 1; k < (closed ? n : n - 1); ++k)
    {
      const Vec2 g = grad[p[k]];
      const double gn = Norm(g);
      if (gn > 0.0)
      {
        worst = std::max(worst, std::abs(Dot(force[p[k]], g) / gn + dp * gn));
      }
    }
  }
  for (const JunctionGradient& j : junction)
  {
    if (j.Region >= 0)
    {
      force[j.Vertex] = force[j.Vertex] + pressure(j.Region) * j.G;
    }
  }
  for (const JunctionGradient& j : junction)
  {
    worst = std::max(worst, Norm(force[j.Vertex]));
  }
  return worst;
}

} // namespace bubbleflow
