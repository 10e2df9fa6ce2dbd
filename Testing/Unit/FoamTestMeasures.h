/**
 * @file FoamTestMeasures.h
 * @brief Measures of a relaxed foam for the equilibrium test and benchmark:
 * junction angles, circle fits of films and the Young-Laplace law.
 *
 * A junction's angles are taken between its films' tangents there, each the
 * tangent of the circle through the junction and the film's 3rd and 6th
 * vertices from it (as TestFoamSolver.cxx measures them): exact on a
 * circular arc, so neither the one-edge noise at the junction nor the
 * chord's turning (kappa h / 2 per edge) enters. A film's circle is the one
 * through its ends and its middle (a least-squares fit is ill-conditioned
 * on the nearly straight walls of a foam).
 */
#ifndef bubbleflow_FoamTestMeasures_h
#define bubbleflow_FoamTestMeasures_h

#include "FoamNetwork.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace bubbleflow
{
namespace foamtest
{

/// Unit tangent at p0 of the circle through p0, p1, p2, pointing towards p1.
inline Vec2 CircleTangentAt(Vec2 p0, Vec2 p1, Vec2 p2)
{
  const Vec2 a = p1 - p0, b = p2 - p0;
  const double d = 2.0 * Cross(a, b);
  if (std::abs(d) < 1e-14 * Dot(a, a) * Norm(b))
  {
    return (1.0 / Norm(a)) * a; // collinear: a straight film
  }
  const Vec2 c{ (b.y * Dot(a, a) - a.y * Dot(b, b)) / d, (a.x * Dot(b, b) - b.x * Dot(a, a)) / d };
  Vec2 t{ -c.y, c.x };
  if (Dot(t, a) < 0.0)
  {
    t = -1.0 * t;
  }
  return (1.0 / Norm(t)) * t;
}

/// Largest |angle - 120 deg| over every junction of degree 3, in degrees
/// (count: how many junctions were measured).
inline double WorstPlateauError(const FoamNetwork& net, int* count = nullptr)
{
  const double pi = 3.14159265358979323846;
  const std::vector<int> deg = JunctionDegrees(net);
  double worst = 0.0;
  int n = 0;
  for (std::size_t v = 0; v < net.X.size(); ++v)
  {
    if (deg[v] < 3)
    {
      continue;
    }
    std::vector<double> angle;
    for (const FoamFilm& f : net.Films)
    {
      if (f.Closed())
      {
        continue;
      }
      for (int end = 0; end < 2; ++end)
      {
        if ((end == 0 ? f.Points.front() : f.Points.back()) != v)
        {
          continue;
        }
        std::vector<std::size_t> p = f.Points;
        if (end == 1)
        {
          std::reverse(p.begin(), p.end());
        }
        const std::size_t k = std::min<std::size_t>(3, (p.size() - 1) / 2);
        const Vec2 t = k >= 1 ? CircleTangentAt(net.X[p[0]], net.X[p[k]], net.X[p[2 * k]])
                              : (1.0 / Norm(net.X[p[1]] - net.X[p[0]])) * (net.X[p[1]] - net.X[p[0]]);
        angle.push_back(std::atan2(t.y, t.x));
      }
    }
    std::sort(angle.begin(), angle.end());
    ++n;
    for (std::size_t i = 0; i < angle.size(); ++i)
    {
      const double next = i + 1 < angle.size() ? angle[i + 1] : angle[0] + 2.0 * pi;
      worst = std::max(worst, std::abs((next - angle[i]) * 180.0 / pi - 120.0));
    }
  }
  if (count)
  {
    *count = n;
  }
  return worst;
}

/// The circle of a film: through its two ends and its middle vertex (the
/// middle one of a closed film's three thirds), which is the film's own
/// circle when it is a circular arc, and its signed curvature (Menger's,
/// 2 sin(angle) / chord: zero for a straight film without dividing by
/// zero), positive when the film bends towards its Left region. MaxResidual
/// is the largest distance of the film's vertices from that circle (from the
/// chord's line when straight).
struct FilmCircle
{
  Vec2 Centre;
  double Radius{ 0.0 };      ///< infinite for a straight film
  double Curvature{ 0.0 };   ///< signed 1 / Radius
  double MaxResidual{ 0.0 }; ///< max | |x - c| - R |
};

inline FilmCircle FitFilmCircle(const FoamNetwork& net, const FoamFilm& f)
{
  const std::vector<std::size_t>& p = f.Points;
  const std::size_t n = f.Closed() ? p.size() - 1 : p.size();
  const Vec2 a = net.X[p[0]];
  const Vec2 b = net.X[p[f.Closed() ? n / 3 : n / 2]];
  const Vec2 c = net.X[p[f.Closed() ? 2 * n / 3 : n - 1]];
  const double turn = Cross(b - a, c - b);
  FilmCircle fit;
  fit.Curvature = 2.0 * turn / (Norm(b - a) * Norm(c - b) * Norm(c - a));
  fit.Radius = fit.Curvature != 0.0 ? 1.0 / std::abs(fit.Curvature) : HUGE_VAL;
  if (fit.Curvature != 0.0)
  {
    // Circumcentre, relative to a.
    const Vec2 u = b - a, v = c - a;
    const double d = 2.0 * Cross(u, v);
    fit.Centre = a + Vec2{ (v.y * Dot(u, u) - u.y * Dot(v, v)) / d, (u.x * Dot(v, v) - v.x * Dot(u, u)) / d };
  }
  for (std::size_t k = 0; k < n; ++k)
  {
    const Vec2 x = net.X[p[k]];
    const double r = fit.Curvature != 0.0 ? std::abs(Norm(x - fit.Centre) - fit.Radius)
                                          : std::abs(Cross(c - a, x - a)) / Norm(c - a);
    fit.MaxResidual = std::max(fit.MaxResidual, r);
  }
  return fit;
}

/// Young-Laplace on every film: the largest |sigma kappa - (p_Left -
/// p_Right)| over max(|p_Left - p_Right|, pScale), pScale the mean bubble
/// pressure (walls between bubbles at equal pressure are measured against
/// it, their own difference being zero); pressures from the solver, the
/// outside at 0. Films of fewer than 5 points are skipped (no circle to
/// fit).
inline double WorstLaplaceError(const FoamNetwork& net, const std::vector<double>& pressure, double sigma)
{
  double scale = 0.0;
  for (double p : pressure)
  {
    scale += std::abs(p) / static_cast<double>(pressure.size());
  }
  double worst = 0.0;
  for (const FoamFilm& f : net.Films)
  {
    if (f.Points.size() < 5)
    {
      continue;
    }
    const double dp =
      (f.Left >= 0 ? pressure[f.Left] : 0.0) - (f.Right >= 0 ? pressure[f.Right] : 0.0);
    const FilmCircle c = FitFilmCircle(net, f);
    worst = std::max(worst, std::abs(sigma * c.Curvature - dp) / std::max(std::abs(dp), scale));
  }
  return worst;
}

} // namespace foamtest
} // namespace bubbleflow

#endif
