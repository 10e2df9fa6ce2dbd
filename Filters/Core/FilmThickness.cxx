/**
 * @file FilmThickness.cxx
 * @brief Film thickness on triangle surfaces (FilmThickness.h): the initial
 * liquid, the remeshing rule and the drainage step.
 */
#include "FilmThickness.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bubbleflow
{

namespace
{
bool FiniteNumber(double v) { return std::isfinite(v); }
} // namespace

bool ValidateFilmParameters(const FilmParameters& p, std::string& error)
{
  if (!(p.InitialThickness > 0.0) || !FiniteNumber(p.InitialThickness))
  {
    error = "InitialThickness must be a positive finite number of nanometres (a soap film is 10-2000 nm; "
            "500 is typical)";
    return false;
  }
  if (!FiniteNumber(p.InitialThicknessGradient))
  {
    error = "InitialThicknessGradient must be a finite number of nanometres per world unit";
    return false;
  }
  if (!Finite(p.Gravity))
  {
    error = "every component of Gravity must be a finite number (world units per time^2; 0 0 0: no drainage)";
    return false;
  }
  if (!(p.DrainageRate >= 0.0) || !FiniteNumber(p.DrainageRate))
  {
    error = "DrainageRate must be a finite number of time units, 0 or more (0: no drainage)";
    return false;
  }
  if (!(p.Diffusion >= 0.0) || !FiniteNumber(p.Diffusion))
  {
    error = "the film's Diffusion must be a finite number of world units^2 per time, 0 or more (0: none)";
    return false;
  }
  return true;
}

std::vector<double> InitialFilmLiquid(const SurfaceMesh& mesh, const FilmParameters& p)
{
  const std::vector<double> areas = VertexAreas(mesh);
  std::vector<double> liquid(mesh.X.size(), 0.0);
  const double g = Norm(p.Gravity);
  const Vec3 up = g > 0.0 ? (-1.0 / g) * p.Gravity : Vec3{ 0.0, 0.0, 1.0 };
  // Height range of each bubble (component of its vertices' first triangle).
  const int nc = ComponentCount(mesh);
  std::vector<double> lo(static_cast<std::size_t>(nc), HUGE_VAL), hi(static_cast<std::size_t>(nc), -HUGE_VAL);
  std::vector<int> vertexComponent(mesh.X.size(), 0);
  for (std::size_t f = 0; f < mesh.Triangles.size(); ++f)
  {
    for (std::size_t v : mesh.Triangles[f])
    {
      vertexComponent[v] = mesh.Component[f];
    }
  }
  for (std::size_t v = 0; v < mesh.X.size(); ++v)
  {
    const std::size_t c = static_cast<std::size_t>(vertexComponent[v]);
    const double z = Dot(mesh.X[v], up);
    lo[c] = std::min(lo[c], z);
    hi[c] = std::max(hi[c], z);
  }
  for (std::size_t v = 0; v < mesh.X.size(); ++v)
  {
    const std::size_t c = static_cast<std::size_t>(vertexComponent[v]);
    double h = p.InitialThickness;
    if (p.InitialThicknessGradient != 0.0)
    {
      const double height = Dot(mesh.X[v], up) - 0.5 * (lo[c] + hi[c]);
      h = std::max(FilmFloorThickness, h + p.InitialThicknessGradient * height);
    }
    liquid[v] = h * areas[v];
  }
  return liquid;
}

std::vector<double> FilmLiquidFromThickness(const SurfaceMesh& mesh, const std::vector<double>& thicknessNm)
{
  const std::vector<double> areas = VertexAreas(mesh);
  std::vector<double> liquid(mesh.X.size(), 0.0);
  for (std::size_t v = 0; v < liquid.size() && v < thicknessNm.size(); ++v)
  {
    liquid[v] = thicknessNm[v] * areas[v];
  }
  return liquid;
}

std::vector<double> FilmThicknessFromLiquid(const std::vector<double>& liquid, const std::vector<double>& areas)
{
  std::vector<double> h(liquid.size(), 0.0);
  for (std::size_t v = 0; v < liquid.size() && v < areas.size(); ++v)
  {
    h[v] = areas[v] > 0.0 ? liquid[v] / areas[v] : 0.0;
  }
  return h;
}

double TotalLiquid(const std::vector<double>& liquid)
{
  double sum = 0.0, compensation = 0.0;
  for (double v : liquid)
  {
    const double t = sum + v;
    compensation += std::abs(sum) >= std::abs(v) ? (sum - t) + v : (v - t) + sum;
    sum = t;
  }
  return sum + compensation;
}

void LumpedAreas(const SurfaceMesh& mesh, const HalfedgeTopology& topology, std::vector<double>& faceArea2,
  std::vector<double>& areas, int threads)
{
  const std::size_t nf = mesh.Triangles.size(), nv = mesh.X.size();
  faceArea2.resize(nf);
  areas.resize(nv);
  const Vec3* x = mesh.X.data();
  const Triangle* tri = mesh.Triangles.data();
  const std::size_t* opp = topology.Opposite.data();
  const std::size_t* vh = topology.VertexHalfedge.data();
  double* fa = faceArea2.data();
  double* a = areas.data();
  const long long faces = static_cast<long long>(nf), verts = static_cast<long long>(nv);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (long long jf = 0; jf < faces; ++jf)
  {
    const Triangle& t = tri[jf];
    const Vec3 &p0 = x[t[0]], &p1 = x[t[1]], &p2 = x[t[2]];
    fa[jf] = Norm(Cross(p1 - p0, p2 - p0));
  }
#pragma omp parallel for num_threads(threads) schedule(static)
  for (long long jv = 0; jv < verts; ++jv)
  {
    const std::size_t h0 = vh[jv];
    std::size_t h = h0;
    double sum = 0.0;
    do
    {
      sum += fa[h / 3];
      h = opp[PrevHalfedge(h)];
    } while (h != h0);
    a[jv] = sum / 6.0;
  }
}

void FilmDrainage::Step(const SurfaceMesh& mesh, const HalfedgeTopology& topology, const FilmParameters& p,
  double dt, std::vector<double>& liquid, int threads)
{
  if (!(p.DrainageRate > 0.0) || !(Norm(p.Gravity) > 0.0) || !(dt > 0.0) || liquid.size() != mesh.X.size())
  {
    return;
  }
  const std::size_t nf = mesh.Triangles.size(), nv = mesh.X.size();
  LumpedAreas(mesh, topology, this->FaceArea2, this->Area, threads);
  this->Thickness.resize(nv);
  this->Flux.resize(3 * nf);
  this->Share.resize(nv);
  const Vec3* x = mesh.X.data();
  const Triangle* tri = mesh.Triangles.data();
  const std::size_t* opp = topology.Opposite.data();
  const std::size_t* vh = topology.VertexHalfedge.data();
  const double* area = this->Area.data();
  double* h = this->Thickness.data();
  double* flux = this->Flux.data();
  double* share = this->Share.data();
  double* V = liquid.data();
  const Vec3 g = p.Gravity;
  const double rate = p.DrainageRate;
  const long long faces = static_cast<long long>(nf), verts = static_cast<long long>(nv);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (long long jv = 0; jv < verts; ++jv)
  {
    h[jv] = area[jv] > 0.0 ? V[jv] / area[jv] : 0.0;
  }
  // Fluxes per halfedge 3 f + k (corner k to corner k + 1 of face f),
  // positive from its origin to its target.
#pragma omp parallel for num_threads(threads) schedule(static)
  for (long long jf = 0; jf < faces; ++jf)
  {
    const Triangle& t = tri[jf];
    const double corner[3] = { h[t[0]], h[t[1]], h[t[2]] };
    DrainageTriangleFluxes(x[t[0]], x[t[1]], x[t[2]], corner, g, rate, flux + 3 * jf);
  }
  // Each donor's share of its outgoing fluxes that it can afford above the floor.
#pragma omp parallel for num_threads(threads) schedule(static)
  for (long long jv = 0; jv < verts; ++jv)
  {
    const std::size_t h0 = vh[jv];
    std::size_t e = h0;
    double out = 0.0;
    do
    {
      const double leaving = flux[e], arriving = flux[PrevHalfedge(e)];
      out += (leaving > 0.0 ? leaving : 0.0) + (arriving < 0.0 ? -arriving : 0.0);
      e = opp[PrevHalfedge(e)];
    } while (e != h0);
    const double available = std::max(0.0, V[jv] - FilmFloorThickness * area[jv]);
    share[jv] = out * dt > available ? available / (out * dt) : 1.0;
  }
  // The same amount leaves the donor and reaches the receiver: each reads
  // the flux of the halfedge and the donor's share.
#pragma omp parallel for num_threads(threads) schedule(static)
  for (long long jv = 0; jv < verts; ++jv)
  {
    const std::size_t h0 = vh[jv];
    std::size_t e = h0;
    double change = 0.0;
    do
    {
      const std::size_t f = e / 3, k = e - 3 * f;
      const std::size_t next = tri[f][k == 2 ? 0 : k + 1];
      const std::size_t before = PrevHalfedge(e);
      const std::size_t prev = tri[f][k == 0 ? 2 : k - 1];
      // Edge (jv, next): flux[e] > 0 leaves jv; edge (prev, jv): flux[before] > 0 arrives.
      const double a = flux[e], b = flux[before];
      change += a > 0.0 ? -((share[jv] * a) * dt) : (share[next] * -a) * dt;
      change += b > 0.0 ? (share[prev] * b) * dt : -((share[jv] * -b) * dt);
      e = opp[before];
    } while (e != h0);
    V[jv] += change;
  }
}

Vec3 FitFilmTranslation(const std::array<double, 9>& S)
{
  // Cramer's rule on the symmetric 3 x 3 system (well conditioned for a
  // closed surface: about a third of its area on the diagonal).
  const double a = S[0], b = S[3], d = S[4], e = S[1], f = S[5], g = S[2];
  const double det = a * (e * g - f * f) - b * (b * g - f * d) + d * (b * f - e * d);
  const double scale = a + e + g;
  if (!(std::abs(det) > 1e-12 * scale * scale * scale))
  {
    return Vec3{};
  }
  const double r0 = S[6], r1 = S[7], r2 = S[8];
  return { (r0 * (e * g - f * f) - b * (r1 * g - f * r2) + d * (r1 * f - e * r2)) / det,
    (a * (r1 * g - f * r2) - r0 * (b * g - f * d) + d * (b * r2 - r1 * d)) / det,
    (a * (e * r2 - r1 * f) - b * (b * r2 - r1 * d) + r0 * (b * f - e * d)) / det };
}

void DiffuseFilm(const SurfaceMesh& mesh, const HalfedgeTopology& topology, const double* halfWeight,
  const std::vector<double>& area, double D, double dt, std::vector<double>& liquid,
  std::vector<double>& scratch)
{
  const std::size_t nv = mesh.X.size(), nh = 3 * mesh.Triangles.size();
  if (!(D > 0.0) || !(dt > 0.0) || liquid.size() != nv || area.size() != nv)
  {
    return;
  }
  // The stable substep: D dt_s sum_j w_ij / A_i <= 0.45 at every vertex.
  scratch.assign(nv, 0.0);
  for (std::size_t h = 0; h < nh; ++h)
  {
    const std::size_t o = topology.Opposite[h];
    if (h < o)
    {
      const double w = std::max(0.0, halfWeight[h] + halfWeight[o]);
      scratch[HalfedgeOrigin(mesh, h)] += w;
      scratch[HalfedgeTarget(mesh, h)] += w;
    }
  }
  double rate = 0.0;
  for (std::size_t v = 0; v < nv; ++v)
  {
    if (area[v] > 0.0)
    {
      rate = std::max(rate, D * scratch[v] / area[v]);
    }
  }
  const int substeps = static_cast<int>(std::min(256.0, std::max(1.0, std::ceil(dt * rate / 0.45))));
  const double ds = dt / substeps;
  std::vector<double>& h = scratch;
  for (int k = 0; k < substeps; ++k)
  {
    for (std::size_t v = 0; v < nv; ++v)
    {
      h[v] = area[v] > 0.0 ? liquid[v] / area[v] : 0.0;
    }
    for (std::size_t e = 0; e < nh; ++e)
    {
      const std::size_t o = topology.Opposite[e];
      if (e < o)
      {
        const double w = std::max(0.0, halfWeight[e] + halfWeight[o]);
        const std::size_t i = HalfedgeOrigin(mesh, e), j = HalfedgeTarget(mesh, e);
        const double flux = D * ds * w * (h[i] - h[j]);
        liquid[i] -= flux;
        liquid[j] += flux;
      }
    }
  }
}

} // namespace bubbleflow
