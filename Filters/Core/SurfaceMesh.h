/**
 * @file SurfaceMesh.h
 * @brief Closed triangle surfaces for 3D bubbles: geometry (volume, area,
 * lumped vertex areas, cotangent mean curvature, normals), an icosphere, a
 * halfedge (corner table) view of the connectivity, and the checks that turn
 * raw input into a surface the solver can trust (METHOD.md section 7).
 *
 * VTK-free. A SurfaceMesh is positions X, velocities V, triangles (vertex
 * indices, counter-clockwise seen from outside, so every component's signed
 * volume is positive) and a bubble id per triangle (Component). Units: world
 * lengths; surface density 1, so a vertex's mass is its lumped area.
 */
#ifndef bubbleflow_SurfaceMesh_h
#define bubbleflow_SurfaceMesh_h

#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace bubbleflow
{

struct Vec3
{
  double x{ 0.0 };
  double y{ 0.0 };
  double z{ 0.0 };
};

inline Vec3 operator+(Vec3 a, Vec3 b) { return { a.x + b.x, a.y + b.y, a.z + b.z }; }
inline Vec3 operator-(Vec3 a, Vec3 b) { return { a.x - b.x, a.y - b.y, a.z - b.z }; }
inline Vec3 operator*(double s, Vec3 a) { return { s * a.x, s * a.y, s * a.z }; }
inline Vec3& operator+=(Vec3& a, Vec3 b)
{
  a.x += b.x;
  a.y += b.y;
  a.z += b.z;
  return a;
}
inline double Dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 Cross(Vec3 a, Vec3 b)
{
  return { a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x };
}
inline double Norm(Vec3 a) { return std::sqrt(Dot(a, a)); }
inline bool Finite(Vec3 a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }

using Triangle = std::array<std::size_t, 3>;

struct SurfaceMesh
{
  std::vector<Vec3> X;               ///< positions
  std::vector<Vec3> V;               ///< velocities (same size as X, or empty: at rest)
  std::vector<Triangle> Triangles;   ///< counter-clockwise seen from outside
  std::vector<int> Component;        ///< bubble id per triangle, 0 .. ComponentCount - 1
};

/// Number of bubbles: 1 + the largest Component (0 for an empty mesh).
int ComponentCount(const SurfaceMesh& mesh);
/// Signed enclosed volume per component (divergence theorem, sums taken
/// relative to a point of each component so that the result does not depend
/// on the distance to the origin).
std::vector<double> ComponentVolumes(const SurfaceMesh& mesh);
/// Total surface area.
double SurfaceArea(const SurfaceMesh& mesh);
/// Lumped (barycentric) vertex areas: a third of each incident triangle.
std::vector<double> VertexAreas(const SurfaceMesh& mesh);
/// Unit vertex normals: the area-weighted mean of the incident triangle
/// normals (zero where they cancel).
std::vector<Vec3> VertexNormals(const SurfaceMesh& mesh);
/// The cotangent mean-curvature normal per vertex, (dArea/dx_i) / m_i: equal
/// to H n with n the outward unit normal and H = kappa_1 + kappa_2 (2/R on a
/// sphere). Surface tension accelerates vertex i by -sigma times this.
std::vector<Vec3> MeanCurvatureNormals(const SurfaceMesh& mesh);
/// Mean edge length over all edges.
double MeanEdgeLength(const SurfaceMesh& mesh);

/**
 * A geodesic icosphere: each of the icosahedron's 20 faces cut into
 * frequency^2 triangles, projected onto the sphere. 10 frequency^2 + 2
 * vertices (frequency 100: 100002), one component `component`, at rest.
 */
SurfaceMesh MakeIcosphere(Vec3 center, double radius, int frequency, int component = 0);
/// The frequency whose icosphere of `radius` has a mean edge length close to
/// `edgeLength` (at least 1).
int IcosphereFrequencyForEdgeLength(double radius, double edgeLength);
/// Appends `other` to `mesh`, its components numbered after mesh's.
void AppendSurface(SurfaceMesh& mesh, const SurfaceMesh& other);

/**
 * Connectivity of a closed, consistently oriented, manifold surface as a
 * corner table. Halfedge h = 3 f + k runs from Triangles[f][k] to
 * Triangles[f][(k + 1) % 3]; Opposite[h] is the halfedge of the neighbour
 * triangle running the other way; VertexHalfedge[v] is one halfedge leaving v.
 */
struct HalfedgeTopology
{
  std::vector<std::size_t> Opposite;
  std::vector<std::size_t> VertexHalfedge;
};

inline std::size_t NextHalfedge(std::size_t h) { return h - h % 3 + (h % 3 + 1) % 3; }
inline std::size_t PrevHalfedge(std::size_t h) { return h - h % 3 + (h % 3 + 2) % 3; }
inline std::size_t HalfedgeOrigin(const SurfaceMesh& m, std::size_t h) { return m.Triangles[h / 3][h % 3]; }
inline std::size_t HalfedgeTarget(const SurfaceMesh& m, std::size_t h)
{
  return m.Triangles[h / 3][(h % 3 + 1) % 3];
}

/**
 * Builds the corner table in linear time. False, with a message, if the
 * surface has a boundary edge (a hole), an edge shared by more than two
 * triangles or twice in the same direction (non-manifold or inconsistently
 * oriented), a vertex whose triangles do not form one fan (two surfaces
 * touching at a point), or a vertex used by no triangle.
 */
bool BuildHalfedgeTopology(const SurfaceMesh& mesh, HalfedgeTopology& topology, std::string& error);

/// What CleanSurface changed.
struct SurfaceCleanReport
{
  std::size_t MergedVertices{ 0 };       ///< exactly coincident points merged into one
  std::size_t DroppedTriangles{ 0 };     ///< triangles with a repeated vertex (after merging)
  std::size_t DroppedVertices{ 0 };      ///< points used by no triangle
  std::size_t ReorientedTriangles{ 0 };  ///< triangles turned to agree with their component
  int Components{ 0 };
};

/**
 * Turns raw triangles into a surface the solver accepts, or says why not.
 *
 * Repaired: exactly coincident points are merged (STL files repeat every
 * point per triangle); triangles that then repeat a vertex (collapsed
 * triangles) are dropped; unused points are dropped; each connected
 * component is reoriented consistently (breadth-first over shared edges) and
 * turned inside out if its volume is negative, so every bubble's volume is
 * positive; Component is renumbered by connected component, in the order of
 * each component's first triangle. Velocities are kept (zero if V was empty).
 *
 * Refused (false, mesh unspecified, `error` says what and what to do): an
 * index out of range, a NaN or infinite coordinate, fewer than 4 triangles,
 * an open surface (boundary edges, with their count), an edge shared by more
 * than two triangles, a non-orientable component, a vertex where two sheets
 * touch, a zero-area triangle with three distinct corners (collinear points:
 * it cannot be dropped without opening a hole), a component enclosing no
 * volume, and triangles that cross each other (SurfaceSelfIntersects).
 */
bool CleanSurface(SurfaceMesh& mesh, std::string& error, SurfaceCleanReport* report = nullptr);

/// Checks without changing anything: true only if CleanSurface would accept
/// the mesh and leave it as it is (consistent positive orientation, no
/// duplicate or unused points, Component numbered as CleanSurface numbers it).
bool ValidateSurface(const SurfaceMesh& mesh, std::string& error);

/**
 * True if two triangles that share no vertex cross (an edge of one passes
 * through the other), found through a uniform grid of triangle bounding
 * boxes; `first` and `second` receive one such pair. Coplanar overlaps and
 * crossings of triangles that share a vertex are not detected.
 */
bool SurfaceSelfIntersects(const SurfaceMesh& mesh, std::size_t* first = nullptr, std::size_t* second = nullptr);

} // namespace bubbleflow

#endif
