// BubbleFlow core: the colour of a soap film of a given thickness.
#include "ThinFilmOptics.h"

#include <algorithm>
#include <cmath>

namespace bubbleflow
{
namespace
{
constexpr double Pi = 3.14159265358979323846;

// CIE D65 relative spectral power, 380 to 780 nm every 10 nm.
constexpr std::array<double, 41> D65 = { 49.98, 54.65, 82.75, 91.49, 93.43, 86.68, 104.86,
  117.01, 117.81, 114.86, 115.92, 108.81, 109.35, 107.80, 104.79, 107.69, 104.41, 104.05, 100.00,
  96.33, 95.79, 88.69, 90.01, 89.60, 87.70, 83.29, 83.70, 80.03, 80.21, 82.28, 78.28, 69.72, 71.61,
  74.35, 61.60, 69.89, 75.09, 63.59, 46.42, 66.81, 63.38 };

// One lobe of the fit: a Gaussian with different widths left and right of mu.
double Lobe(double x, double mu, double sigmaLeft, double sigmaRight)
{
  const double t = (x - mu) / (x < mu ? sigmaLeft : sigmaRight);
  return std::exp(-0.5 * t * t);
}

double SRGBEncode(double c)
{
  c = std::min(std::max(c, 0.0), 1.0);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}
} // namespace

double FilmReflectance(double thicknessNm, double wavelengthNm, double refractiveIndex)
{
  if (!(thicknessNm > 0.0) || !(wavelengthNm > 0.0))
  {
    return 0.0;
  }
  const double r = (refractiveIndex - 1.0) / (refractiveIndex + 1.0);
  const double r2 = r * r;
  const double c = std::cos(4.0 * Pi * refractiveIndex * thicknessNm / wavelengthNm);
  return 2.0 * r2 * (1.0 - c) / (1.0 + r2 * r2 - 2.0 * r2 * c);
}

std::array<double, 3> ColorMatching(double l)
{
  const double x = 1.056 * Lobe(l, 599.8, 37.9, 31.0) + 0.362 * Lobe(l, 442.0, 16.0, 26.7) -
    0.065 * Lobe(l, 501.1, 20.4, 26.2);
  const double y = 0.821 * Lobe(l, 568.8, 46.9, 40.5) + 0.286 * Lobe(l, 530.9, 16.3, 31.1);
  const double z = 1.217 * Lobe(l, 437.0, 11.8, 36.0) + 0.681 * Lobe(l, 459.0, 26.0, 13.8);
  return { x, y, z };
}

double IlluminantD65(double l)
{
  const double u = (l - 380.0) / 10.0;
  if (!(u >= 0.0) || u > 40.0)
  {
    return 0.0;
  }
  const int i = std::min(static_cast<int>(u), 39);
  const double f = u - i;
  return D65[i] * (1.0 - f) + D65[i + 1] * f;
}

std::array<double, 3> FilmXYZ(double thicknessNm, double refractiveIndex, double stepNm)
{
  std::array<double, 3> xyz{ 0.0, 0.0, 0.0 };
  double white = 0.0;
  const int steps = static_cast<int>(std::lround(400.0 / stepNm));
  for (int k = 0; k <= steps; ++k)
  {
    const double l = 380.0 + k * stepNm;
    // trapezoid weights: half at the two ends
    const double w = (k == 0 || k == steps ? 0.5 : 1.0) * IlluminantD65(l);
    const std::array<double, 3> cmf = ColorMatching(l);
    const double r = FilmReflectance(thicknessNm, l, refractiveIndex);
    for (int c = 0; c < 3; ++c)
    {
      xyz[c] += w * r * cmf[c];
    }
    white += w * cmf[1];
  }
  for (double& v : xyz)
  {
    v /= white;
  }
  return xyz;
}

std::array<double, 3> XYZToSRGB(const std::array<double, 3>& p)
{
  const double r = 3.2404542 * p[0] - 1.5371385 * p[1] - 0.4985314 * p[2];
  const double g = -0.9692660 * p[0] + 1.8760108 * p[1] + 0.0415560 * p[2];
  const double b = 0.0556434 * p[0] - 0.2040259 * p[1] + 1.0572252 * p[2];
  return { SRGBEncode(r), SRGBEncode(g), SRGBEncode(b) };
}

double BrightestFilmLuminance(double refractiveIndex)
{
  // The first-order white sits near a quarter wave at 550 nm; the search
  // covers the first order with room, every nanometre.
  double best = 0.0;
  for (int d = 1; d <= 400; ++d)
  {
    best = std::max(best, FilmXYZ(d, refractiveIndex, 2.0)[1]);
  }
  return best;
}

FilmColorTable::FilmColorTable(
  double exposure, double refractiveIndex, double maximumNm, double resolutionNm)
  : Exposure(exposure > 0.0 ? exposure : 1.0 / BrightestFilmLuminance(refractiveIndex))
  , ResolutionNm(resolutionNm > 0.0 ? resolutionNm : 1.0)
{
  const int n = std::max(1, static_cast<int>(std::ceil(maximumNm / this->ResolutionNm))) + 1;
  this->Table.resize(n);
  for (int k = 0; k < n; ++k)
  {
    std::array<double, 3> xyz = FilmXYZ(k * this->ResolutionNm, refractiveIndex, 2.0);
    for (double& v : xyz)
    {
      v *= this->Exposure;
    }
    this->Table[k] = XYZToSRGB(xyz);
  }
}

std::array<double, 3> FilmColorTable::Color(double thicknessNm) const
{
  if (!(thicknessNm > 0.0))
  {
    return this->Table.front();
  }
  const double u = thicknessNm / this->ResolutionNm;
  const std::size_t k = u >= static_cast<double>(this->Table.size() - 1)
    ? this->Table.size() - 1
    : static_cast<std::size_t>(std::lround(u));
  return this->Table[k];
}

std::array<std::uint8_t, 3> FilmColorTable::Color8(double thicknessNm) const
{
  const std::array<double, 3> c = this->Color(thicknessNm);
  return { static_cast<std::uint8_t>(std::lround(255.0 * c[0])),
    static_cast<std::uint8_t>(std::lround(255.0 * c[1])),
    static_cast<std::uint8_t>(std::lround(255.0 * c[2])) };
}

} // namespace bubbleflow
