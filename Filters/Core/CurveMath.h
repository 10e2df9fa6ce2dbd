/**
 * @file CurveMath.h
 * @brief Small pieces of curve geometry shared by the loop and film remeshers.
 */
#ifndef bubbleflow_CurveMath_h
#define bubbleflow_CurveMath_h

#include "Grid2D.h"

namespace bubbleflow
{

/// Catmull-Rom point between p1 and p2 at parameter u in [0, 1]: a new
/// vertex on the smooth curve through the old ones, so that splitting an
/// edge does not flatten the bubble's curvature there.
inline Vec2 CatmullRom(Vec2 p0, Vec2 p1, Vec2 p2, Vec2 p3, double u)
{
  const double u2 = u * u;
  const double u3 = u2 * u;
  const double w0 = -0.5 * u3 + u2 - 0.5 * u;
  const double w1 = 1.5 * u3 - 2.5 * u2 + 1.0;
  const double w2 = -1.5 * u3 + 2.0 * u2 + 0.5 * u;
  const double w3 = 0.5 * u3 - 0.5 * u2;
  return { w0 * p0.x + w1 * p1.x + w2 * p2.x + w3 * p3.x, w0 * p0.y + w1 * p1.y + w2 * p2.y + w3 * p3.y };
}

} // namespace bubbleflow

#endif
