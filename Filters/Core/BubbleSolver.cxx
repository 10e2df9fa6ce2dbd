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

/// Unit outward vertex normal from the chord x_{i+1} - x_{i-1}: the
/// length-weighted mean of the two edge normals (zero for a zero chord).
inline Vec2 ChordNormal(Vec2 chord)
{
  const double len = Norm(chord);
  return len > 0.0 ? (1.0 / len) * Perp(chord) : Vec2{};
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

bool DriverFieldView::SampleAt(Vec2 p, Sample& s, unsigned want) const
{
  const int nx = this->Grid.nx;
  const int ny = this->Grid.ny;
  if (nx < 2 || ny < 2)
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
  s.Rho = ((want & WantRho) && this->Field) ? lerp2(this->Field) : 0.0;
  if ((want & WantGradient) && this->GradientX && this->GradientY)
  {
    s.Gradient = { lerp2(this->GradientX), lerp2(this->GradientY) };
  }
  else
  {
    s.Gradient = { 0.0, 0.0 };
  }
  if ((want & WantCoarse) && this->HasCoarse())
  {
    s.RhoCoarse = lerp2(this->FieldCoarse);
    s.GradientCoarse = { lerp2(this->GradientCoarseX), lerp2(this->GradientCoarseY) };
  }
  else
  {
    s.RhoCoarse = 0.0;
    s.GradientCoarse = { 0.0, 0.0 };
  }
  const float* d = this->SignedDistance;
  s.Phi = ((want & WantPhi) && d) ? lerp2(d) : 0.0;
  if ((want & WantPhiGradient) && d)
  {
    // Exact gradient of the bilinear interpolant.
    s.PhiGradient = { ((1.0 - ty) * (d[k10] - d[k00]) + ty * (d[k11] - d[k01])) / this->Grid.spacing[0],
      ((1.0 - tx) * (d[k01] - d[k00]) + tx * (d[k11] - d[k10])) / this->Grid.spacing[1] };
  }
  else
  {
    s.PhiGradient = { 0.0, 0.0 };
  }
  return true;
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

void BubbleSolver::RemeshLoop(BubbleLoop& loop) const
{
  const double h = this->EdgeLength;
  if (!(h > 0.0))
  {
    return;
  }
  std::vector<Vec2>& x = loop.X;
  std::vector<Vec2>& v = loop.V;
  const double refine = this->Params.CurvatureRefinement;

  // Target length of edge (i, i+1): EdgeLength, or with CurvatureRefinement
  // c > 0, EdgeLength / (1 + c h kappa) where the curve bends (kappa the
  // larger curvature of the edge's ends), never below EdgeLength / 8.
  std::vector<double> target;
  auto updateTargets = [&]() {
    if (!(refine > 0.0))
    {
      return;
    }
    const std::size_t n = x.size();
    std::vector<double> kappa(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      const Vec2 ep = x[i] - x[(i + n - 1) % n];
      const Vec2 en = x[(i + 1) % n] - x[i];
      const double lp = Norm(ep), ln = Norm(en);
      kappa[i] = (lp > 0.0 && ln > 0.0) ? std::abs(Cross(ep, en)) / (lp * ln) / (0.5 * (lp + ln)) : 0.0;
    }
    target.resize(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      const double k = std::max(kappa[i], kappa[(i + 1) % n]);
      target[i] = std::max(h / 8.0, h / (1.0 + refine * h * k));
    }
  };
  auto edgeTarget = [&](std::size_t i) { return refine > 0.0 ? target[i] : h; };

  // Collapse edges shorter than half their target into their midpoint
  // (repeat until none).
  for (int pass = 0; pass < 64; ++pass)
  {
    const std::size_t n = x.size();
    if (n <= 3)
    {
      break;
    }
    updateTargets();
    bool any = false;
    if (refine > 0.0)
    {
      for (std::size_t i = 0; i < n; ++i)
      {
        const Vec2 e = x[i + 1 == n ? 0 : i + 1] - x[i];
        const double lo = 0.5 * target[i];
        any = any || Dot(e, e) < lo * lo;
      }
    }
    else
    {
      // The common case, uniform edges: a branch-free scan (every step).
      const double lo2 = 0.25 * h * h;
      for (std::size_t i = 0; i + 1 < n; ++i)
      {
        const Vec2 e = x[i + 1] - x[i];
        any |= Dot(e, e) < lo2;
      }
      const Vec2 e = x[0] - x[n - 1];
      any |= Dot(e, e) < lo2;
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
      if (Norm(x[j] - x[i]) < 0.5 * edgeTarget(i))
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

  // Split edges longer than 1.5 x their target into pieces of at most the
  // target, new points on a Catmull-Rom spline through the neighbours,
  // velocities interpolated.
  updateTargets();
  const std::size_t n = x.size();
  // Counted in double: with a tiny EdgeLength, l / h may not fit an integer.
  double extraCount = 0.0;
  const double hi2 = 2.25 * h * h;
  for (std::size_t i = 0; i < n; ++i)
  {
    const Vec2 e = x[i + 1 == n ? 0 : i + 1] - x[i];
    const double l2 = Dot(e, e);
    if (refine > 0.0 ? l2 > 2.25 * target[i] * target[i] : l2 > hi2)
    {
      extraCount += std::ceil(std::sqrt(l2) / edgeTarget(i)) - 1.0;
    }
  }
  if (!(extraCount > 0.0) || static_cast<double>(n) + extraCount > static_cast<double>(MaxLoopVertices))
  {
    return;
  }
  const std::size_t extra = static_cast<std::size_t>(extraCount);
  std::vector<Vec2> nx, nv;
  nx.reserve(n + extra);
  nv.reserve(n + extra);
  for (std::size_t i = 0; i < n; ++i)
  {
    const std::size_t j = (i + 1) % n;
    nx.push_back(x[i]);
    nv.push_back(v[i]);
    const double l = Norm(x[j] - x[i]);
    const double he = edgeTarget(i);
    if (l > 1.5 * he)
    {
      const int pieces = static_cast<int>(std::ceil(l / he));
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
  const SolverParameters& p = this->Params;
  const bool haveField = this->Field != nullptr && p.DrivingStrength > 0.0;
  unsigned want = 0;
  switch (p.Model)
  {
    case ForceModel::Gradient:
      want = DriverFieldView::WantGradient;
      break;
    case ForceModel::LogGradient:
      want = DriverFieldView::WantRho | DriverFieldView::WantGradient;
      break;
    case ForceModel::SignedDistance:
      want = DriverFieldView::WantPhi | DriverFieldView::WantPhiGradient;
      break;
    case ForceModel::Region:
      break; // phi is sampled inline below
  }
  // Coarse-to-fine anneal of the band blur (Gradient and LogGradient only):
  // the fine field's weight; the coarse field is not sampled once it is 1.
  const bool bandModel = p.Model == ForceModel::Gradient || p.Model == ForceModel::LogGradient;
  const double fineWeight = this->FineBlurWeightAt(this->CurrentTime);
  const bool anneal = haveField && bandModel && fineWeight < 1.0 && this->Field->HasCoarse();
  if (anneal)
  {
    want |= DriverFieldView::WantCoarse;
  }
  const double invW = 1.0 / p.RegionWidth;
  const bool regionFast = haveField && p.Model == ForceModel::Region &&
    this->Field->SignedDistance != nullptr && this->Field->Grid.nx >= 2 && this->Field->Grid.ny >= 2;
  const int gnx = haveField ? this->Field->Grid.nx : 0;
  const int gny = haveField ? this->Field->Grid.ny : 0;
  const double ox = haveField ? this->Field->Grid.origin[0] : 0.0;
  const double oy = haveField ? this->Field->Grid.origin[1] : 0.0;
  const double isx = haveField ? 1.0 / this->Field->Grid.spacing[0] : 0.0;
  const double isy = haveField ? 1.0 / this->Field->Grid.spacing[1] : 0.0;
  const double maxX = gnx - 1, maxY = gny - 1;
  const float* phiData = haveField ? this->Field->SignedDistance : nullptr;
  const double regionScale = p.DrivingStrength * p.RegionWidth;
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
    Vec2 a{};
    if (regionFast)
    {
      // The hot path of the default model: phi sampled inline (bilinear, as
      // SampleAt), and the normal's and the sigmoid's square roots folded
      // into one. The sigmoid u / sqrt(1 + u^2) is linear near the outline,
      // saturates far away, and is far cheaper than tanh.
      const double lc2 = Dot(chord, chord);
      const double fx = (x[i].x - ox) * isx;
      const double fy = (x[i].y - oy) * isy;
      if (fx >= 0.0 && fy >= 0.0 && fx <= maxX && fy <= maxY && lc2 > 0.0)
      {
        const int i0 = std::min(static_cast<int>(fx), gnx - 2);
        const int j0 = std::min(static_cast<int>(fy), gny - 2);
        const double tx = fx - i0, ty = fy - j0;
        const float* d = phiData + static_cast<std::size_t>(j0) * gnx + i0;
        const double phi = (1.0 - ty) * ((1.0 - tx) * d[0] + tx * d[1]) +
          ty * ((1.0 - tx) * d[gnx] + tx * d[gnx + 1]);
        const double u = phi * invW;
        a = (-regionScale * u / std::sqrt((1.0 + u * u) * lc2)) * Perp(chord); // along the normal
      }
      loop.Drive[i] = a;
      continue;
    }
    DriverFieldView::Sample s;
    if (haveField && p.Model != ForceModel::Region && this->Field->SampleAt(x[i], s, want))
    {
      if (anneal)
      {
        const double c = 1.0 - fineWeight;
        s.Rho = c * s.RhoCoarse + fineWeight * s.Rho;
        s.Gradient = c * s.GradientCoarse + fineWeight * s.Gradient;
      }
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
          break; // the inline path above; without a SignedDistance it has no force
      }
      if (p.NormalForceOnly)
      {
        const Vec2 nrm = ChordNormal(chord);
        a = Dot(a, nrm) * nrm;
      }
    }
    loop.Drive[i] = a;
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
  std::vector<double>& len = this->ScratchT;
  this->ComputeDrive(loop, &len, false);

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
    const double alpha = c[n - 1]; // row n-1, column 0
    const double beta = a[0];      // row 0, column n-1
    const double gamma = -b[0];
    std::vector<double>& bb = b; // modified in place: b is not needed afterwards
    bb[0] -= gamma;
    bb[n - 1] -= alpha * beta / gamma;
    std::vector<double>& u = this->ScratchU;
    u.resize(n);
    u[0] = gamma;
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
  loop.LastCorrection = d;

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
