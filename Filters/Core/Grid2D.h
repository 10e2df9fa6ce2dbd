/**
 * @file Grid2D.h
 * @brief Plain description of a 2D image lattice shared by the VTK-free core.
 *
 * Values are stored row-major with row 0 at the lowest y (VTK order, y up):
 * the value of pixel (i, j) is at index j * nx + i and sits at world position
 * (origin[0] + i * spacing[0], origin[1] + j * spacing[1]).
 */
#ifndef bubbleflow_Grid2D_h
#define bubbleflow_Grid2D_h

#include <cmath>
#include <cstddef>

namespace bubbleflow
{

struct Vec2
{
  double x{ 0.0 };
  double y{ 0.0 };
};

inline Vec2 operator+(Vec2 a, Vec2 b) { return { a.x + b.x, a.y + b.y }; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return { a.x - b.x, a.y - b.y }; }
inline Vec2 operator*(double s, Vec2 a) { return { s * a.x, s * a.y }; }
inline double Dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double Cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double Norm(Vec2 a) { return std::sqrt(a.x * a.x + a.y * a.y); }

struct Grid2D
{
  int nx{ 0 };
  int ny{ 0 };
  double origin[2]{ 0.0, 0.0 };
  double spacing[2]{ 1.0, 1.0 };

  std::size_t Size() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
  double PixelArea() const { return spacing[0] * spacing[1]; }
};

} // namespace bubbleflow

#endif
