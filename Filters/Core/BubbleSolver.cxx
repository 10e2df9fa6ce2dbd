// BubbleFlow: 2D soap bubbles as closed curves. See BubbleSolver.h and METHOD.md.
#include "BubbleSolver.h"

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

inline double Norm(Vec2 a)
{
  return std::sqrt(a.x * a.x + a.y * a.y);
}

inline bool Finite(Vec2 a)
{
  return std::isfinite(a.x) && std::isfinite(a.y);
}

/// Unit outward vertex normal: perpendicular of the chord x_{i+1} - x_{i-1}
/// (the length-weighted mean of the two edge normals).
inline Vec2 VertexNormal(const std::vector<Vec2>& x, std::size_t i)
{
  const std::size_t n = x.size();
  const Vec2 chord = x[(i + 1) % n] - x[(i + n - 1) % n];
  const double len = Norm(chord);
  if (len <= 0.0)
  {
    return { 0.0, 0.0 };
  }
  return (1.0 / len) * Perp(chord);
}

/// Catmull-Rom point between p1 and p2 at parameter u in [0,1].
inline Vec2 CatmullRom(Vec2 p0, Vec2 p1, Vec2 p2, Vec2 p3, double u)
{
  const double u2 = u * u;
  const double u3 = u2 * u;
  const double w0 = -0.5 * u3 + u2 - 0.5 * u;
  const double w1 = 1.5 * u3 - 2.5 * u2 + 1.0;
  const double w2 = -1.5 * u3 + 2.0 * u2 + 0.5 * u;
  const double w3 = 0.5 * u3 - 0.5 * u2;
  return { w0 * p0.x + w1 * p1.x + w2 * p2.x + w3 * p3.x,
    w0 * p0.y + w1 * p1.y + w2 * p2.y + w3 * p3.y };
}

/// Largest number of vertices a loop may reach before the run is called a
/// runaway (protects the session's memory against a blow-up).
constexpr std::size_t MaxLoopVertices = 20000000;
/// A loop that remeshes to more than this many times its starting vertex
/// count (and more than RunawayMinimumVertices) has wrinkled: the flow is
/// unstable with these parameters, and going on would only eat memory.
constexpr std::size_t RunawayGrowthFactor = 64;
constexpr std::size_t RunawayMinimumVertices = 100000;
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
  const std::size_t n = x.size();
  double a = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    a += Cross(x[i], x[(i + 1) % n]);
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

bool DriverFieldView::SampleAt(Vec2 p, Sample& s) const
{
  const int nx = this->Grid.nx;
  const int ny = this->Grid.ny;
  if (nx < 2 || ny < 2 || !this->Field)
  {
    return false;
  }
  const double fx = (p.x - this->Grid.origin[0]) / this->Grid.spacing[0];
  const double fy = (p.y - this->Grid.origin[1]) / this->Grid.spacing[1];
  if (!(fx >= 0.0 && fy >= 0.0 && fx <= nx - 1 && fy <= ny - 1))
  {
    return false; // outside the field (or NaN): no force
  }
  int i0 = static_cast<int>(fx);
  int j0 = static_cast<int>(fy);
  i0 = std::min(i0, nx - 2);
  j0 = std::min(j0, ny - 2);
  const double tx = fx - i0;
  const double ty = fy - j0;
  const std::size_t k00 = static_cast<std::size_t>(j0) * nx + i0;
  const std::size_t k10 = k00 + 1;
  const std::size_t k01 = k00 + nx;
  const std::size_t k11 = k01 + 1;
  auto lerp2 = [&](const float* a) {
    return (1.0 - ty) * ((1.0 - tx) * a[k00] + tx * a[k10]) + ty * ((1.0 - tx) * a[k01] + tx * a[k11]);
  };
  s.Rho = lerp2(this->Field);
  if (this->GradientX && this->GradientY)
  {
    s.Gradient = { lerp2(this->GradientX), lerp2(this->GradientY) };
  }
  else
  {
    s.Gradient = { 0.0, 0.0 };
  }
  if (this->SignedDistance)
  {
    const float* d = this->SignedDistance;
    s.Phi = lerp2(d);
    // Exact gradient of the bilinear interpolant.
    s.PhiGradient = { ((1.0 - ty) * (d[k10] - d[k00]) + ty * (d[k11] - d[k01])) / this->Grid.spacing[0],
      ((1.0 - tx) * (d[k01] - d[k00]) + tx * (d[k11] - d[k10])) / this->Grid.spacing[1] };
  }
  else
  {
    s.Phi = 0.0;
    s.PhiGradient = { 0.0, 0.0 };
  }
  return true;
}

bool BubbleSolver::ValidateParameters(const SolverParameters& p, std::string& error)
{
  if (!std::isfinite(p.TimeStep) || p.TimeStep <= 0.0)
  {
    error = "TimeStep must be a positive finite number of time units";
    return false;
  }
  if (!std::isfinite(p.SurfaceTension) || p.SurfaceTension < 0.0)
  {
    error = "SurfaceTension must be finite and >= 0 (a negative tension makes every bubble unstable)";
    return false;
  }
  if (!std::isfinite(p.DrivingStrength) || p.DrivingStrength < 0.0)
  {
    error = "DrivingStrength must be finite and >= 0";
    return false;
  }
  if (!std::isfinite(p.Attenuation) || p.Attenuation < 0.0)
  {
    error = "Attenuation must be finite and >= 0 (a rate in 1/time)";
    return false;
  }
  if (!std::isfinite(p.EdgeLength) || p.EdgeLength < 0.0)
  {
    error = "EdgeLength must be finite and >= 0 (0 selects the mean initial edge length)";
    return false;
  }
  if (!std::isfinite(p.RegionWidth) || p.RegionWidth <= 0.0)
  {
    error = "RegionWidth must be a positive finite length";
    return false;
  }
  if (!std::isfinite(p.LogEpsilon) || p.LogEpsilon <= 0.0)
  {
    error = "LogEpsilon must be positive and finite";
    return false;
  }
  if (!std::isfinite(p.AreaRampTime) || p.AreaRampTime < 0.0)
  {
    error = "AreaRampTime must be finite and >= 0";
    return false;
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

void BubbleSolver::Clear()
{
  this->LoopsData.clear();
  this->CurrentTime = 0.0;
  this->Steps = 0;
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
  if (T <= 0.0 || t >= T)
  {
    return loop.TargetArea;
  }
  const double s = std::max(0.0, t / T);
  const double smooth = s * s * (3.0 - 2.0 * s);
  return loop.StartArea + (loop.TargetArea - loop.StartArea) * smooth;
}

void BubbleSolver::RemeshLoop(BubbleLoop& loop) const
{
  const double h = this->EdgeLength;
  if (!(h > 0.0))
  {
    return;
  }
  const double lo = 0.5 * h;
  const double hi = 1.5 * h;
  std::vector<Vec2>& x = loop.X;
  std::vector<Vec2>& v = loop.V;

  // Collapse edges shorter than lo into their midpoint (repeat until none).
  for (int pass = 0; pass < 64; ++pass)
  {
    const std::size_t n = x.size();
    if (n <= 3)
    {
      break;
    }
    bool any = false;
    for (std::size_t i = 0; i < n; ++i)
    {
      if (Norm(x[(i + 1) % n] - x[i]) < lo)
      {
        any = true;
        break;
      }
    }
    if (!any)
    {
      break;
    }
    std::vector<Vec2> nx, nv;
    nx.reserve(n);
    nv.reserve(n);
    std::vector<char> removed(n, 0);
    std::size_t kept = n;
    for (std::size_t i = 0; i < n && kept > 3; ++i)
    {
      const std::size_t j = (i + 1) % n;
      if (removed[i] || removed[j])
      {
        continue;
      }
      if (Norm(x[j] - x[i]) < lo)
      {
        // merge j into i; i takes the midpoint
        x[i] = 0.5 * (x[i] + x[j]);
        v[i] = 0.5 * (v[i] + v[j]);
        removed[j] = 1;
        --kept;
        ++i; // j is gone; its next edge is checked in the next pass
      }
    }
    for (std::size_t i = 0; i < n; ++i)
    {
      if (!removed[i])
      {
        nx.push_back(x[i]);
        nv.push_back(v[i]);
      }
    }
    x.swap(nx);
    v.swap(nv);
  }

  // Split edges longer than hi into pieces of at most h, new points on a
  // Catmull-Rom spline through the neighbours, velocities interpolated.
  const std::size_t n = x.size();
  std::size_t extra = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const double l = Norm(x[(i + 1) % n] - x[i]);
    if (l > hi)
    {
      extra += static_cast<std::size_t>(std::ceil(l / h)) - 1;
    }
  }
  if (extra == 0 || n + extra > MaxLoopVertices)
  {
    return;
  }
  std::vector<Vec2> nx, nv;
  nx.reserve(n + extra);
  nv.reserve(n + extra);
  for (std::size_t i = 0; i < n; ++i)
  {
    const std::size_t j = (i + 1) % n;
    nx.push_back(x[i]);
    nv.push_back(v[i]);
    const double l = Norm(x[j] - x[i]);
    if (l > hi)
    {
      const int pieces = static_cast<int>(std::ceil(l / h));
      const Vec2 p0 = x[(i + n - 1) % n];
      const Vec2 p3 = x[(j + 1) % n];
      for (int k = 1; k < pieces; ++k)
      {
        const double u = static_cast<double>(k) / pieces;
        nx.push_back(CatmullRom(p0, x[i], x[j], p3, u));
        nv.push_back((1.0 - u) * v[i] + u * v[j]);
      }
    }
  }
  x.swap(nx);
  v.swap(nv);
}

void BubbleSolver::ComputeDrive(BubbleLoop& loop) const
{
  const std::vector<Vec2>& x = loop.X;
  const std::size_t n = x.size();
  loop.Drive.assign(n, Vec2{});
  loop.Curvature.resize(n);
  const SolverParameters& p = this->Params;
  const bool haveField = this->Field != nullptr && p.DrivingStrength > 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const Vec2 nrm = VertexNormal(x, i);
    // Discrete curvature (positive where convex): turning of the unit tangents
    // over the dual length.
    const Vec2 ePrev = x[i] - x[(i + n - 1) % n];
    const Vec2 eNext = x[(i + 1) % n] - x[i];
    const double lp = Norm(ePrev), ln = Norm(eNext);
    if (lp > 0.0 && ln > 0.0)
    {
      const Vec2 dt = (1.0 / ln) * eNext - (1.0 / lp) * ePrev;
      loop.Curvature[i] = -Dot(dt, nrm) / (0.5 * (lp + ln));
    }
    else
    {
      loop.Curvature[i] = 0.0;
    }
    if (!haveField)
    {
      continue;
    }
    DriverFieldView::Sample s;
    if (!this->Field->SampleAt(x[i], s))
    {
      continue; // outside the field: no driving force
    }
    Vec2 a{};
    switch (p.Model)
    {
      case ForceModel::Gradient:
        a = p.DrivingStrength * s.Gradient;
        break;
      case ForceModel::LogGradient:
        a = (p.DrivingStrength / (std::max(s.Rho, 0.0) + p.LogEpsilon)) * s.Gradient;
        break;
      case ForceModel::SignedDistance:
        a = (-p.DrivingStrength * s.Phi) * s.PhiGradient;
        break;
      case ForceModel::Region:
        a = (-p.DrivingStrength * p.RegionWidth * std::tanh(s.Phi / p.RegionWidth)) * nrm;
        break;
    }
    if (p.NormalForceOnly)
    {
      a = Dot(a, nrm) * nrm;
    }
    loop.Drive[i] = a;
  }
}

void BubbleSolver::UpdateDiagnostics()
{
  for (BubbleLoop& loop : this->LoopsData)
  {
    this->ComputeDrive(loop);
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
    if (this->Field)
    {
      const Grid2D& g = this->Field->Grid;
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
  std::vector<Vec2>& x = loop.X;
  std::vector<Vec2>& v = loop.V;
  const std::size_t n = x.size();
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
  this->ComputeDrive(loop);

  const double dt = p.TimeStep;
  const double s = p.SurfaceTension * dt * dt;

  // Semi-implicit tension: (I - dt^2 sigma L) x* = x + dt v + dt^2 a_drive,
  // with L the discrete length gradient over lumped masses, frozen at x.
  // A cyclic tridiagonal system, solved by Thomas + Sherman-Morrison.
  std::vector<double>& a = this->ScratchA; // sub-diagonal (x_{i-1})
  std::vector<double>& b = this->ScratchB; // diagonal
  std::vector<double>& c = this->ScratchC; // super-diagonal (x_{i+1})
  std::vector<double>& len = this->ScratchT;
  a.resize(n);
  b.resize(n);
  c.resize(n);
  len.resize(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    len[i] = Norm(x[(i + 1) % n] - x[i]);
    if (!(len[i] > 0.0))
    {
      len[i] = std::numeric_limits<double>::min() * 1e10 + this->EdgeLength * 1e-9;
    }
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    const double lPrev = len[(i + n - 1) % n];
    const double lNext = len[i];
    const double m = 0.5 * (lPrev + lNext);
    a[i] = -s / (lPrev * m);
    c[i] = -s / (lNext * m);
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
    const double alpha = c[n - 1]; // row n-1, column 0
    const double beta = a[0];      // row 0, column n-1
    const double gamma = -b[0];
    std::vector<double>& bb = this->ScratchBB;
    bb.assign(b.begin(), b.end());
    bb[0] -= gamma;
    bb[n - 1] -= alpha * beta / gamma;
    std::vector<double>& u = this->ScratchU;
    u.assign(n, 0.0);
    u[0] = gamma;
    u[n - 1] = alpha;
    // Thomas forward sweep on three right-hand sides.
    std::vector<double>& cp = this->ScratchCP;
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
      u[i] = (u[i] - a[i] * u[i - 1]) * inv;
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
  else
  {
    for (std::size_t i = 0; i < n; ++i)
    {
      xs[i] = { rx[i], ry[i] };
    }
  }

  // Exact area correction along unit vertex normals: A(d) = A + B d + C d^2.
  std::vector<Vec2>& nrm = this->ScratchN;
  nrm.resize(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    nrm[i] = VertexNormal(xs, i);
  }
  double A = 0.0, B = 0.0, C = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const std::size_t j = (i + 1) % n;
    A += Cross(xs[i], xs[j]);
    B += Cross(xs[i], nrm[j]) + Cross(nrm[i], xs[j]);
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
  loop.LastCorrection = d;

  const double damp = std::exp(-p.Attenuation * dt);
  const double limit = 1e6 * std::max(this->InitialScale, 1e-300);
  for (std::size_t i = 0; i < n; ++i)
  {
    const Vec2 xn = xs[i] + d * nrm[i];
    if (!Finite(xn))
    {
      this->Error = "the simulation produced a NaN or infinite position; lower TimeStep or DrivingStrength";
      return Status::NonFinite;
    }
    if (std::abs(xn.x) > limit || std::abs(xn.y) > limit)
    {
      this->Error = "a bubble ran away (a vertex moved beyond a million times the scene size); "
                    "lower TimeStep or DrivingStrength";
      return Status::Runaway;
    }
    v[i] = (damp / dt) * (xn - x[i]);
    x[i] = xn;
  }
  if (!std::isfinite(A) || !std::isfinite(d))
  {
    this->Error = "the area correction failed (non-finite area); lower TimeStep";
    return Status::NonFinite;
  }
  return Status::Ok;
}

} // namespace bubbleflow
