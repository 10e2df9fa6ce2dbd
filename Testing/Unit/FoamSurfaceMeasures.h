/**
 * @file FoamSurfaceMeasures.h
 * @brief What the 3D foam tests measure against Plateau's laws (METHOD.md
 * section 8): sphere fits of films, the angles at which films meet along
 * Plateau borders (by the fitted spheres and by the first triangles at each
 * border edge) and the angles between borders at a vertex.
 */
#ifndef bubbleflow_FoamSurfaceMeasures_h
#define bubbleflow_FoamSurfaceMeasures_h

#include "FoamSurface.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <vector>

namespace bubbleflow
{
namespace foam_measures
{

constexpr double Pi = 3.14159265358979323846;
constexpr double Degrees = 180.0 / Pi;

/// A least-squares sphere (|x|^2 + D.x + F = 0) or, when the points are
/// flat to `flatTolerance` of their extent, a plane: Curvature = 1/R (0 for
/// a plane), Residual = RMS distance of the points from the fit.
struct Fit
{
  Vec3 Center{};
  double Radius{ 0.0 };
  bool Plane{ false };
  Vec3 Normal{}; ///< the plane's unit normal (Plane)
  double Offset{ 0.0 };
  double Residual{ 0.0 };
  double Curvature() const { return this->Plane ? 0.0 : 1.0 / this->Radius; }
  /// Unit normal of the fitted surface at p (away from the sphere's centre).
  Vec3 NormalAt(Vec3 p) const
  {
    if (this->Plane)
    {
      return this->Normal;
    }
    const Vec3 d = p - this->Center;
    return (1.0 / Norm(d)) * d;
  }
};

inline Fit FitSphereOrPlane(const std::vector<Vec3>& pts, double flatTolerance = 1e-6)
{
  Fit fit;
  Vec3 mean{};
  for (const Vec3& p : pts)
  {
    mean += p;
  }
  mean = (1.0 / static_cast<double>(pts.size())) * mean;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  double extent = 0.0;
  for (const Vec3& p : pts)
  {
    const Eigen::Vector3d d(p.x - mean.x, p.y - mean.y, p.z - mean.z);
    cov += d * d.transpose();
    extent = std::max(extent, d.norm());
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d n = eig.eigenvectors().col(0);
  const double flat = std::sqrt(std::max(0.0, eig.eigenvalues()[0]) / static_cast<double>(pts.size()));
  Fit plane;
  plane.Plane = true;
  plane.Normal = { n[0], n[1], n[2] };
  plane.Offset = Dot(plane.Normal, mean);
  plane.Residual = flat;
  if (flat <= flatTolerance * extent)
  {
    return plane;
  }
  // Algebraic fit in coordinates relative to the mean, then the residual
  // as a true distance.
  Eigen::MatrixXd A(pts.size(), 4);
  Eigen::VectorXd b(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i)
  {
    const Vec3 d = pts[i] - mean;
    A.row(static_cast<int>(i)) << d.x, d.y, d.z, 1.0;
    b[static_cast<int>(i)] = -Dot(d, d);
  }
  const Eigen::Vector4d s = A.colPivHouseholderQr().solve(b);
  const Vec3 c{ -0.5 * s[0], -0.5 * s[1], -0.5 * s[2] };
  fit.Center = mean + c;
  fit.Radius = std::sqrt(std::max(0.0, Dot(c, c) - s[3]));
  double r2 = 0.0;
  for (const Vec3& p : pts)
  {
    const double e = Norm(p - fit.Center) - fit.Radius;
    r2 += e * e;
  }
  fit.Residual = std::sqrt(r2 / static_cast<double>(pts.size()));
  // A nearly flat film fits a sphere of any huge radius about as well as a
  // plane, with an ill-conditioned centre: keep the sphere only where it
  // explains the points clearly better.
  return fit.Residual < 0.5 * plane.Residual ? fit : plane;
}

/// The vertices of each film (FoamConnectivity::Film), its region pair,
/// and the fit of each film's vertices (borders included).
struct FilmFits
{
  std::vector<RegionPair> Pair;
  std::vector<std::vector<std::size_t>> Vertices;
  std::vector<Fit> Fits;
};

inline FilmFits FitFilms(const FoamSurface& foam, const FoamConnectivity& c, double flatTolerance = 1e-6)
{
  FilmFits out;
  out.Pair.assign(c.FilmCount, RegionPair{ 0, 0 });
  std::vector<std::set<std::size_t>> verts(c.FilmCount);
  for (std::size_t t = 0; t < foam.Triangles.size(); ++t)
  {
    RegionPair r = foam.Regions[t];
    if (r[0] > r[1])
    {
      std::swap(r[0], r[1]);
    }
    out.Pair[c.Film[t]] = r;
    for (std::size_t v : foam.Triangles[t])
    {
      verts[c.Film[t]].insert(v);
    }
  }
  for (int f = 0; f < c.FilmCount; ++f)
  {
    out.Vertices.emplace_back(verts[f].begin(), verts[f].end());
    std::vector<Vec3> pts;
    for (std::size_t v : out.Vertices.back())
    {
      pts.push_back(foam.X[v]);
    }
    out.Fits.push_back(FitSphereOrPlane(pts, flatTolerance));
  }
  return out;
}

/// The unit conormal of triangle t at its edge (a, b): in the triangle's
/// plane, perpendicular to the edge, pointing to the apex.
inline Vec3 Conormal(const FoamSurface& foam, std::size_t t, std::size_t a, std::size_t b)
{
  const Triangle& tri = foam.Triangles[t];
  std::size_t apex = tri[0];
  for (std::size_t v : tri)
  {
    if (v != a && v != b)
    {
      apex = v;
    }
  }
  const Vec3 e = foam.X[b] - foam.X[a];
  const Vec3 w = foam.X[apex] - foam.X[a];
  const Vec3 u = w - (Dot(w, e) / Dot(e, e)) * e;
  return (1.0 / Norm(u)) * u;
}

/// The three pairwise angles (degrees) between three unit vectors.
inline std::vector<double> PairAngles(const std::vector<Vec3>& u)
{
  std::vector<double> a;
  for (std::size_t i = 0; i < u.size(); ++i)
  {
    for (std::size_t j = i + 1; j < u.size(); ++j)
    {
      a.push_back(std::acos(std::clamp(Dot(u[i], u[j]), -1.0, 1.0)) * Degrees);
    }
  }
  return a;
}

/// Each vertex's neighbours along border edges (two on a border).
inline std::vector<std::vector<std::size_t>> BorderNeighbours(const FoamSurface& foam, const FoamConnectivity& c)
{
  std::vector<std::vector<std::size_t>> nb(foam.X.size());
  for (std::size_t e = 0; e < c.Edges.size(); ++e)
  {
    if (c.BorderEdge[e])
    {
      nb[c.Edges[e][0]].push_back(c.Edges[e][1]);
      nb[c.Edges[e][1]].push_back(c.Edges[e][0]);
    }
  }
  return nb;
}

/// Border angle errors, degrees: for every border edge with three
/// triangles, |angle - 120| of each pair of its triangles' conormals (the
/// first-triangle measure). Mean and max.
struct AngleStats
{
  double Mean{ 0.0 };
  double Max{ 0.0 };
  std::size_t Count{ 0 };
};

inline AngleStats FirstTriangleBorderAngles(const FoamSurface& foam, const FoamConnectivity& c)
{
  AngleStats s;
  for (std::size_t e = 0; e < c.Edges.size(); ++e)
  {
    if (!c.BorderEdge[e] || c.EdgeTriangleCount(e) != 3)
    {
      continue;
    }
    std::vector<Vec3> u;
    for (std::size_t i = c.EdgeStart[e]; i < c.EdgeStart[e + 1]; ++i)
    {
      u.push_back(Conormal(foam, c.EdgeTriangles[i], c.Edges[e][0], c.Edges[e][1]));
    }
    for (double a : PairAngles(u))
    {
      const double err = std::abs(a - 120.0);
      s.Mean += err;
      s.Max = std::max(s.Max, err);
      ++s.Count;
    }
  }
  if (s.Count > 0)
  {
    s.Mean /= static_cast<double>(s.Count);
  }
  return s;
}

/**
 * Border angle errors by the fitted films: at every border vertex (border
 * degree 2) the three films' conormals are the fitted surfaces' tangent
 * directions perpendicular to the border (the tangent from its two border
 * neighbours), each pointing into its film (toward the film's triangles at
 * the vertex). |angle - 120| per pair.
 */
inline AngleStats FittedBorderAngles(const FoamSurface& foam, const FoamConnectivity& c, const FilmFits& fits)
{
  AngleStats s;
  const std::vector<std::vector<std::size_t>> borderNeighbours = BorderNeighbours(foam, c);
  for (std::size_t v = 0; v < foam.X.size(); ++v)
  {
    if (c.BorderDegree[v] != 2 || c.JunctionDegree[v] != 3)
    {
      continue;
    }
    const Vec3 p = foam.X[v];
    Vec3 tangent = foam.X[borderNeighbours[v][1]] - foam.X[borderNeighbours[v][0]];
    tangent = (1.0 / Norm(tangent)) * tangent;
    std::map<int, Vec3> inward; // film -> sum of directions to its triangles' centroids
    for (std::size_t i = c.VertexStart[v]; i < c.VertexStart[v + 1]; ++i)
    {
      const std::size_t t = c.VertexTriangles[i];
      const Triangle& tri = foam.Triangles[t];
      const Vec3 centroid = (1.0 / 3.0) * (foam.X[tri[0]] + foam.X[tri[1]] + foam.X[tri[2]]);
      inward[c.Film[t]] += centroid - p;
    }
    std::vector<Vec3> u;
    for (const auto& [film, dir] : inward)
    {
      const Vec3 n = fits.Fits[film].NormalAt(p);
      Vec3 w = Cross(tangent, n);
      w = (1.0 / Norm(w)) * w;
      if (Dot(w, dir) < 0.0)
      {
        w = -1.0 * w;
      }
      u.push_back(w);
    }
    for (double a : PairAngles(u))
    {
      const double err = std::abs(a - 120.0);
      s.Mean += err;
      s.Max = std::max(s.Max, err);
      ++s.Count;
    }
  }
  if (s.Count > 0)
  {
    s.Mean /= static_cast<double>(s.Count);
  }
  return s;
}

/**
 * The angles (degrees) between the borders leaving corner v: each border's
 * tangent at v from a least-squares quadratic x(s) = x_v + t s + c s^2 in
 * the arc length s through its first `reach` vertices (a border is a
 * curve: a chord would tilt with its length, a quadratic's tangent is off
 * by O(L^2)).
 */
inline std::vector<double> BorderAnglesAtCorner(
  const FoamSurface& foam, const FoamConnectivity& c, std::size_t v, int reach)
{
  const std::vector<std::vector<std::size_t>> nb = BorderNeighbours(foam, c);
  std::vector<Vec3> dirs;
  for (std::size_t start : nb[v])
  {
    std::vector<double> arc;
    std::vector<Vec3> offset;
    std::size_t prev = v, cur = start;
    double length = 0.0;
    for (int k = 0; k < reach; ++k)
    {
      length += Norm(foam.X[cur] - foam.X[prev]);
      arc.push_back(length);
      offset.push_back(foam.X[cur] - foam.X[v]);
      if (c.BorderDegree[cur] != 2)
      {
        break;
      }
      const std::size_t next = nb[cur][0] == prev ? nb[cur][1] : nb[cur][0];
      prev = cur;
      cur = next;
    }
    Vec3 t = offset[0];
    if (arc.size() >= 2)
    {
      Eigen::MatrixXd A(arc.size(), 2);
      Eigen::MatrixXd b(arc.size(), 3);
      for (std::size_t k = 0; k < arc.size(); ++k)
      {
        A.row(static_cast<int>(k)) << arc[k], arc[k] * arc[k];
        b.row(static_cast<int>(k)) << offset[k].x, offset[k].y, offset[k].z;
      }
      const Eigen::MatrixXd x = A.colPivHouseholderQr().solve(b);
      t = { x(0, 0), x(0, 1), x(0, 2) };
    }
    dirs.push_back((1.0 / Norm(t)) * t);
  }
  return PairAngles(dirs);
}

} // namespace foam_measures
} // namespace bubbleflow

#endif
