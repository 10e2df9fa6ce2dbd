/**
 * @file FuzzBubbleSolver.cxx
 * @brief libFuzzer entry point for bubbleflow::CleanLoop and BubbleSolver.
 *
 * The bytes are read front to back (so seeds are easy to write by hand, see
 * tools/make_solver_seeds.py, which writes the seeds):
 *
 *   byte  flags: bits 0-1 force model, bit 2 NormalForceOnly, bit 3 Remesh,
 *         bit 4 driver field present, bit 5 field without gradients,
 *         bit 6 field without signed distance
 *   byte  number of steps (taken modulo MaxSteps + 1)
 *   8 x   wide double: SurfaceTension, DrivingStrength, Attenuation,
 *         TimeStep, EdgeLength, RegionWidth, LogEpsilon, AreaRampTime
 *   [field] byte nx, byte ny (2 + value % 31), wide double origin x, y,
 *         spacing x, y, then per grid point one byte (rho = b / 255, or NaN
 *         for 0xFF) and one int8 (phi = v * spacing x / 4)
 *   byte  number of loops (1 + value % MaxLoops)
 *   per loop: wide double scale, wide double offset x, y, wide double
 *         clean tolerance, wide double target area, byte point count, then
 *         per point two int8 (x, y) giving offset + scale * (x, y); an x of
 *         -128 means two raw little-endian doubles follow instead.
 *
 * A "wide double" is one tag byte: tags below the size of the table of
 * special values (0, +-1, tiny, huge, denormals, +-inf, NaN, ...) give that
 * value; 0xFF is followed by 8 raw bytes; any other tag t gives
 * (t - 128) x 10^(e - 32) with e the next byte % 64 (so 1e-32 .. 1e31).
 * Missing bytes read as zero.
 *
 * Checked (std::abort otherwise, besides ASan/UBSan): CleanLoop either fails
 * with a non-empty LoopStatusMessage or gives >= 3 finite points with
 * positive signed area; ValidateParameters either passes or gives a message;
 * a Status other than Ok always comes with a non-empty LastError(); after
 * every Ok step each loop has >= 3 vertices and only finite positions.
 */
#include "BubbleSolver.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace
{
using bubbleflow::Vec2;

constexpr int MaxSteps = 24;
constexpr int MaxLoops = 4;
/// Bounds the work per input: a small EdgeLength legitimately makes the
/// remesher create up to 2e7 vertices per loop (its own cap), which is slow,
/// not a bug. Stepping stops when the next remesh would create between
/// MaxTotalVertices and the solver's cap; above the cap the solver declines
/// to split (cheap), so that path is still fuzzed.
constexpr double MaxTotalVertices = 20000;
constexpr double SolverVertexCap = 2.1e7;

/// Vertices loop x would have after splitting to edge length h.
double PredictedVertices(const std::vector<Vec2>& x, double h)
{
  double count = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i)
  {
    const Vec2 d = x[(i + 1) % x.size()] - x[i];
    const double l = std::sqrt(d.x * d.x + d.y * d.y);
    count += (l > 1.5 * h) ? std::ceil(l / h) : 1.0;
  }
  return count;
}

class Reader
{
public:
  Reader(const std::uint8_t* data, std::size_t size)
    : Data(data)
    , Size(size)
  {
  }
  std::uint8_t Byte()
  {
    return this->Pos < this->Size ? this->Data[this->Pos++] : 0;
  }
  std::int8_t Int8()
  {
    const std::uint8_t b = this->Byte();
    std::int8_t v;
    std::memcpy(&v, &b, 1);
    return v;
  }
  double RawDouble()
  {
    std::uint8_t b[8] = { 0 };
    for (auto& c : b)
    {
      c = this->Byte();
    }
    double v;
    std::memcpy(&v, b, sizeof v);
    return v;
  }
  double Wide()
  {
    static const double special[] = {
      0.0,
      -0.0,
      1.0,
      -1.0,
      0.5,
      0.05,
      0.1,
      2.0,
      1e9,
      -1e9,
      1e-9,
      1e300,
      -1e300,
      1e-300,
      std::numeric_limits<double>::denorm_min(),
      std::numeric_limits<double>::min(),
      std::numeric_limits<double>::max(),
      -std::numeric_limits<double>::max(),
      std::numeric_limits<double>::infinity(),
      -std::numeric_limits<double>::infinity(),
      std::numeric_limits<double>::quiet_NaN(),
      std::numeric_limits<double>::epsilon(),
      100.0,
      1e6,
    };
    constexpr std::size_t count = sizeof(special) / sizeof(special[0]);
    const std::uint8_t tag = this->Byte();
    if (tag < count)
    {
      return special[tag];
    }
    if (tag == 0xFF)
    {
      return this->RawDouble();
    }
    const int e = static_cast<int>(this->Byte() % 64) - 32;
    return (static_cast<int>(tag) - 128) * std::pow(10.0, e);
  }

private:
  const std::uint8_t* Data;
  std::size_t Size;
  std::size_t Pos{ 0 };
};

bool Finite(Vec2 p)
{
  return std::isfinite(p.x) && std::isfinite(p.y);
}

/// double -> float without the undefined behaviour of an out-of-range cast.
float ToFloat(double v)
{
  constexpr double big = std::numeric_limits<float>::max();
  if (std::isnan(v))
  {
    return std::numeric_limits<float>::quiet_NaN();
  }
  return static_cast<float>(v > big ? big : (v < -big ? -big : v));
}

[[noreturn]] void Fail(const char* why)
{
  std::fprintf(stderr, "FuzzBubbleSolver: %s\n", why);
  std::abort();
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  Reader in(data, size);
  const std::uint8_t flags = in.Byte();
  const int steps = in.Byte() % (MaxSteps + 1);

  bubbleflow::SolverParameters p;
  p.Model = static_cast<bubbleflow::ForceModel>(flags & 3);
  p.NormalForceOnly = (flags & 4) != 0;
  p.Remesh = (flags & 8) != 0;
  p.SurfaceTension = in.Wide();
  p.DrivingStrength = in.Wide();
  p.Attenuation = in.Wide();
  p.TimeStep = in.Wide();
  p.EdgeLength = in.Wide();
  p.RegionWidth = in.Wide();
  p.LogEpsilon = in.Wide();
  p.AreaRampTime = in.Wide();

  bubbleflow::DriverFieldView view;
  std::vector<float> rho, gx, gy, phi;
  const bool haveField = (flags & 16) != 0;
  if (haveField)
  {
    view.Grid.nx = 2 + in.Byte() % 31;
    view.Grid.ny = 2 + in.Byte() % 31;
    view.Grid.origin[0] = in.Wide();
    view.Grid.origin[1] = in.Wide();
    view.Grid.spacing[0] = in.Wide();
    view.Grid.spacing[1] = in.Wide();
    const std::size_t n = view.Grid.Size();
    rho.resize(n);
    phi.resize(n);
    for (std::size_t k = 0; k < n; ++k)
    {
      const std::uint8_t b = in.Byte();
      rho[k] = b == 0xFF ? std::numeric_limits<float>::quiet_NaN() : b / 255.0f;
      phi[k] = ToFloat(in.Int8() * view.Grid.spacing[0] / 4.0);
    }
    // Gradients by central differences of rho, as the real field provides.
    gx.assign(n, 0.0f);
    gy.assign(n, 0.0f);
    const int nx = view.Grid.nx, ny = view.Grid.ny;
    for (int j = 0; j < ny; ++j)
    {
      for (int i = 0; i < nx; ++i)
      {
        const std::size_t k = static_cast<std::size_t>(j) * nx + i;
        const int i0 = i > 0 ? i - 1 : i, i1 = i + 1 < nx ? i + 1 : i;
        const int j0 = j > 0 ? j - 1 : j, j1 = j + 1 < ny ? j + 1 : j;
        gx[k] = ToFloat(
          (rho[static_cast<std::size_t>(j) * nx + i1] - rho[static_cast<std::size_t>(j) * nx + i0]) /
          ((i1 - i0) * view.Grid.spacing[0]));
        gy[k] = ToFloat(
          (rho[static_cast<std::size_t>(j1) * nx + i] - rho[static_cast<std::size_t>(j0) * nx + i]) /
          ((j1 - j0) * view.Grid.spacing[1]));
      }
    }
    view.Field = rho.data();
    view.GradientX = (flags & 32) ? nullptr : gx.data();
    view.GradientY = (flags & 32) ? nullptr : gy.data();
    view.SignedDistance = (flags & 64) ? nullptr : phi.data();
  }

  bubbleflow::BubbleSolver solver;
  solver.SetParameters(p);
  solver.SetField(haveField ? &view : nullptr);

  const int loops = 1 + in.Byte() % MaxLoops;
  std::size_t added = 0;
  for (int l = 0; l < loops; ++l)
  {
    const double scale = in.Wide();
    const double ox = in.Wide();
    const double oy = in.Wide();
    const double tolerance = in.Wide();
    const double targetArea = in.Wide();
    const int count = in.Byte();
    std::vector<Vec2> pts;
    pts.reserve(static_cast<std::size_t>(count));
    for (int i = 0; i < count; ++i)
    {
      const std::int8_t x = in.Int8();
      if (x == -128)
      {
        const double rx = in.RawDouble();
        const double ry = in.RawDouble();
        pts.push_back({ rx, ry });
      }
      else
      {
        const std::int8_t y = in.Int8();
        pts.push_back({ ox + scale * x, oy + scale * y });
      }
    }
    const bubbleflow::LoopStatus st = bubbleflow::CleanLoop(pts, tolerance);
    if (st != bubbleflow::LoopStatus::Ok)
    {
      const char* msg = bubbleflow::LoopStatusMessage(st);
      if (!msg || !*msg)
      {
        Fail("CleanLoop failed without a message");
      }
      continue;
    }
    if (pts.size() < 3 || !(bubbleflow::SignedArea(pts) > 0.0))
    {
      Fail("CleanLoop said Ok but the loop has < 3 points or is not counter-clockwise");
    }
    for (const Vec2& q : pts)
    {
      if (!Finite(q))
      {
        Fail("CleanLoop said Ok with a non-finite point");
      }
    }
    solver.AddLoop(pts, targetArea);
    ++added;
  }

  std::string error;
  const bool valid = bubbleflow::BubbleSolver::ValidateParameters(p, error);
  if (!valid && error.empty())
  {
    Fail("ValidateParameters refused without a message");
  }
  if (added == 0)
  {
    // Stepping nothing must still be well-defined.
    const auto st = solver.Step();
    if (st != bubbleflow::BubbleSolver::Status::Ok && solver.LastError().empty())
    {
      Fail("Step of an empty solver failed without LastError");
    }
    return 0;
  }
  solver.UpdateDiagnostics();
  // The edge length the solver resolves at its first step.
  double h = p.EdgeLength;
  if (!(h > 0.0))
  {
    double perimeter = 0.0;
    std::size_t vertices = 0;
    for (const bubbleflow::BubbleLoop& loop : solver.Loops())
    {
      perimeter += bubbleflow::Perimeter(loop.X);
      vertices += loop.X.size();
    }
    h = perimeter / static_cast<double>(vertices);
  }
  for (int s = 0; s < steps; ++s)
  {
    if (p.Remesh && h > 0.0)
    {
      double predicted = 0.0;
      for (const bubbleflow::BubbleLoop& loop : solver.Loops())
      {
        const double c = PredictedVertices(loop.X, h);
        predicted += c > SolverVertexCap ? static_cast<double>(loop.X.size()) : c;
      }
      if (predicted > MaxTotalVertices)
      {
        break; // legitimately expensive, see MaxTotalVertices
      }
    }
    const bubbleflow::BubbleSolver::Status st = solver.Step();
    if (st != bubbleflow::BubbleSolver::Status::Ok)
    {
      if (solver.LastError().empty())
      {
        Fail("Step failed without LastError");
      }
      if (valid && st == bubbleflow::BubbleSolver::Status::BadParameters)
      {
        Fail("Step refused parameters that ValidateParameters accepts");
      }
      return 0;
    }
    if (!valid)
    {
      Fail("Step accepted parameters that ValidateParameters refuses");
    }
    for (const bubbleflow::BubbleLoop& loop : solver.Loops())
    {
      if (loop.X.size() < 3 || loop.V.size() != loop.X.size())
      {
        Fail("Step returned Ok with a loop of < 3 vertices or mismatched velocities");
      }
      for (const Vec2& q : loop.X)
      {
        if (!Finite(q))
        {
          Fail("Step returned Ok with a non-finite position");
        }
      }
    }
  }
  solver.UpdateDiagnostics();
  for (std::size_t k = 0; k < solver.Loops().size(); ++k)
  {
    (void)solver.CurrentTargetArea(k);
  }
  return 0;
}
