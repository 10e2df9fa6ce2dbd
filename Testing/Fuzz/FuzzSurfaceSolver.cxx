/**
 * @file FuzzSurfaceSolver.cxx
 * @brief libFuzzer entry point for bubbleflow::CleanSurface and SurfaceSolver.
 *
 * The bytes are read front to back (tools/make_surface_seeds.py writes the
 * seeds):
 *
 *   byte  flags: bit 0 Remesh, bit 1 start from an icosphere (else raw
 *         points and triangles), bit 2 NormalForceOnly, bit 3 a uniform
 *         drive, bit 4 two threads
 *   byte  number of steps (taken modulo MaxSteps + 1)
 *   7 x   wide double: SurfaceTension, Attenuation, TimeStep, EdgeLength,
 *         AreaRampTime, DrivingStrength, target volume of bubble 0
 *   [drive] 3 x wide double: its acceleration
 *   icosphere: byte frequency (1 + value % 6), wide double radius, 3 x wide
 *         double centre; byte count of point moves, each a byte point index
 *         (modulo the point count) and three int8 (radius / 64 each; an x of
 *         -128 means three raw little-endian doubles follow instead); byte
 *         count of triangle edits, each byte triangle, byte corner (% 3),
 *         byte point (both modulo their counts): the corner's new point
 *   raw: wide double scale; byte point count, per point three int8 (times
 *         scale); byte triangle count, per triangle three bytes (point
 *         indices, an index past the points is kept: out of range)
 *
 * A "wide double" is one tag byte: tags below the size of the table of
 * special values (0, +-1, tiny, huge, denormals, +-inf, NaN, ...) give that
 * value; 0xFF is followed by 8 raw bytes; any other tag t gives
 * (t - 128) x 10^(e - 32) with e the next byte % 64. Missing bytes read as 0.
 *
 * Checked (std::abort otherwise, besides ASan/UBSan): CleanSurface either
 * fails with a message or gives a surface whose corner table builds, with
 * finite points and a positive volume per bubble; SetSurface agrees with
 * CleanSurface; a Status other than Ok comes with a LastError(); after every
 * Ok step the surface is still closed and manifold (its corner table builds
 * from scratch), its points finite and its arrays consistent.
 */
#include "SurfaceSolver.h"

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
using bubbleflow::Vec3;

constexpr int MaxSteps = 16;
/// Bounds the work per input: a small EdgeLength legitimately quadruples
/// the triangles each step, and a huge TimeStep makes every step take the
/// solver's full 200 conjugate-gradient iterations (slow, not a bug: about
/// 0.6 ms per point-step under the fuzzer's instrumentation). Stepping stops
/// once the points summed over the steps taken pass this.
constexpr std::size_t MaxPointSteps = 6000;

class Reader
{
public:
  Reader(const std::uint8_t* data, std::size_t size)
    : Data(data)
    , Size(size)
  {
  }
  std::uint8_t Byte() { return this->Pos < this->Size ? this->Data[this->Pos++] : 0; }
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
    static const double special[] = { 0.0, -0.0, 1.0, -1.0, 0.5, 0.05, 0.1, 2.0, 1e9, -1e9, 1e-9, 1e300, -1e300,
      1e-300, std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::min(),
      std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
      std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
      std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::epsilon(), 100.0, 1e6 };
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

[[noreturn]] void Fail(const char* why)
{
  std::fprintf(stderr, "FuzzSurfaceSolver: %s\n", why);
  std::abort();
}

struct ConstantDrive : bubbleflow::SurfaceDrive
{
  Vec3 G{};
  void Acceleration(const Vec3*, const Vec3*, std::size_t count, double, Vec3* out) const override
  {
    for (std::size_t i = 0; i < count; ++i)
    {
      out[i] = this->G;
    }
  }
};

bubbleflow::SurfaceMesh ReadSurface(Reader& in, bool icosphere)
{
  bubbleflow::SurfaceMesh m;
  if (icosphere)
  {
    const int frequency = 1 + in.Byte() % 6;
    const double radius = in.Wide();
    const Vec3 center{ in.Wide(), in.Wide(), in.Wide() };
    m = bubbleflow::MakeIcosphere(center, radius, frequency);
    const int moves = in.Byte();
    for (int k = 0; k < moves; ++k)
    {
      Vec3& p = m.X[in.Byte() % m.X.size()];
      const std::int8_t x = in.Int8();
      if (x == -128)
      {
        p = { in.RawDouble(), in.RawDouble(), in.RawDouble() };
      }
      else
      {
        const double s = radius / 64.0;
        p = p + Vec3{ s * x, s * in.Int8(), s * in.Int8() };
      }
    }
    const int edits = in.Byte();
    for (int k = 0; k < edits; ++k)
    {
      bubbleflow::Triangle& t = m.Triangles[in.Byte() % m.Triangles.size()];
      const int corner = in.Byte() % 3;
      t[corner] = in.Byte() % m.X.size();
    }
    return m;
  }
  const double scale = in.Wide();
  const int points = in.Byte();
  for (int k = 0; k < points; ++k)
  {
    const double x = in.Int8(), y = in.Int8(), z = in.Int8();
    m.X.push_back({ scale * x, scale * y, scale * z });
  }
  const int triangles = in.Byte();
  for (int k = 0; k < triangles; ++k)
  {
    m.Triangles.push_back({ in.Byte(), in.Byte(), in.Byte() });
  }
  m.Component.assign(m.Triangles.size(), 0);
  return m;
}

void CheckSurface(const bubbleflow::SurfaceMesh& m, const char* where)
{
  if (m.V.size() != m.X.size() || m.Component.size() != m.Triangles.size())
  {
    Fail(where);
  }
  for (const Vec3& p : m.X)
  {
    if (!bubbleflow::Finite(p))
    {
      Fail(where);
    }
  }
  bubbleflow::HalfedgeTopology topology;
  std::string error;
  if (!bubbleflow::BuildHalfedgeTopology(m, topology, error))
  {
    std::fprintf(stderr, "FuzzSurfaceSolver: %s: %s\n", where, error.c_str());
    std::abort();
  }
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  Reader in(data, size);
  const std::uint8_t flags = in.Byte();
  const int steps = in.Byte() % (MaxSteps + 1);
  bubbleflow::SolverParameters p;
  p.Remesh = (flags & 1) != 0;
  p.NormalForceOnly = (flags & 4) != 0;
  p.SurfaceTension = in.Wide();
  p.Attenuation = in.Wide();
  p.TimeStep = in.Wide();
  p.EdgeLength = in.Wide();
  p.AreaRampTime = in.Wide();
  p.DrivingStrength = in.Wide();
  const double target = in.Wide();
  ConstantDrive drive;
  if (flags & 8)
  {
    drive.G = { in.Wide(), in.Wide(), in.Wide() };
  }
  const bubbleflow::SurfaceMesh raw = ReadSurface(in, (flags & 2) != 0);

  bubbleflow::SurfaceMesh cleaned = raw;
  std::string cleanError;
  const bool clean = bubbleflow::CleanSurface(cleaned, cleanError);
  if (!clean && cleanError.empty())
  {
    Fail("CleanSurface refused without a message");
  }
  if (clean)
  {
    CheckSurface(cleaned, "CleanSurface accepted a surface whose corner table does not build");
    for (double v : bubbleflow::ComponentVolumes(cleaned))
    {
      if (!(v > 0.0))
      {
        Fail("CleanSurface accepted a bubble without positive volume");
      }
    }
  }
  bubbleflow::SurfaceSolver solver;
  solver.SetParameters(p);
  solver.SetDrive((flags & 8) ? &drive : nullptr);
  solver.SetThreadCount((flags & 16) ? 2 : 1);
  std::string error;
  const bool accepted = solver.SetSurface(raw, { target }, error);
  if (accepted != (clean && std::isfinite(target)))
  {
    Fail("SetSurface and CleanSurface disagree");
  }
  if (!accepted)
  {
    if (error.empty())
    {
      Fail("SetSurface refused without a message");
    }
    return 0;
  }
  std::string paramError;
  const bool valid = bubbleflow::BubbleSolver::ValidateParameters(p, paramError);
  std::size_t work = 0;
  for (int s = 0; s < steps && (work += solver.Surface().X.size()) <= MaxPointSteps; ++s)
  {
    const bubbleflow::SurfaceSolver::Status st = solver.Step();
    if (st != bubbleflow::SurfaceSolver::Status::Ok)
    {
      if (solver.LastError().empty())
      {
        Fail("Step failed without LastError");
      }
      if (valid && st == bubbleflow::SurfaceSolver::Status::BadParameters)
      {
        Fail("Step refused parameters that ValidateParameters accepts");
      }
      return 0;
    }
    if (!valid)
    {
      Fail("Step accepted parameters that ValidateParameters refuses");
    }
    CheckSurface(solver.Surface(), "Step returned Ok with a broken surface");
    if (solver.MeanCurvature().size() != solver.Surface().X.size() ||
      solver.Drive().size() != solver.Surface().X.size())
    {
      Fail("Step returned Ok with per-vertex outputs of the wrong size");
    }
  }
  solver.UpdateDiagnostics();
  (void)solver.Volumes();
  (void)solver.CurrentTargetVolume(0);
  return 0;
}
