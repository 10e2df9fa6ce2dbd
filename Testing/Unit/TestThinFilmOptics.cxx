// Thin-film interference colours (Filters/Core/ThinFilmOptics.h) against the
// optics: the Airy reflectance's closed-form values, the colour of a film at
// 0, 100, 300, 500 and 1000 nm against a table of our own numeric
// integration (trapezoid rule every 0.1 nm in a separate program, the same
// colour matching fit and D65 table, exposure 1 / Y of the brightest film
// under 400 nm), and the order of the first interference colours.
#include "ThinFilmOptics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace bubbleflow;

namespace
{
constexpr double Pi = 3.14159265358979323846;

// Hue in degrees, saturation and value of an sRGB colour.
struct Hsv
{
  double h, s, v;
};
Hsv ToHsv(const std::array<double, 3>& c)
{
  const double mx = std::max({ c[0], c[1], c[2] });
  const double mn = std::min({ c[0], c[1], c[2] });
  Hsv out{ 0.0, mx > 0.0 ? (mx - mn) / mx : 0.0, mx };
  if (mx - mn < 1e-12)
  {
    return out;
  }
  double h;
  if (mx == c[0])
  {
    h = std::fmod((c[1] - c[2]) / (mx - mn), 6.0);
  }
  else if (mx == c[1])
  {
    h = (c[2] - c[0]) / (mx - mn) + 2.0;
  }
  else
  {
    h = (c[0] - c[1]) / (mx - mn) + 4.0;
  }
  out.h = std::fmod(60.0 * h + 360.0, 360.0);
  return out;
}

// The colour names of the interference sequence, by hue, for saturated colours.
std::string Name(const std::array<double, 3>& c)
{
  const Hsv p = ToHsv(c);
  // The black film and the dark grey of the thinnest films (under about
  // 40 nm): dark and unsaturated.
  if (p.v < 0.25 || (p.v < 0.75 && p.s < 0.4))
  {
    return "black";
  }
  if (p.s < 0.12)
  {
    return "white";
  }
  if (p.s < 0.25)
  {
    return "pale";
  }
  if (p.h >= 35 && p.h < 70)
  {
    return "yellow";
  }
  if (p.h >= 270 && p.h < 340)
  {
    return "magenta";
  }
  if (p.h >= 190 && p.h < 250)
  {
    return "blue";
  }
  if (p.h >= 90 && p.h < 160)
  {
    return "green";
  }
  return "other";
}
} // namespace

TEST(ThinFilmOptics, AiryReflectanceClosedForms)
{
  const double n = SoapFilmRefractiveIndex;
  const double r = (n - 1.0) / (n + 1.0);
  const double peak = 4.0 * r * r / ((1.0 + r * r) * (1.0 + r * r));
  // A quarter-wave film reflects the most, a half-wave film nothing.
  EXPECT_NEAR(FilmReflectance(550.0 / (4.0 * n), 550.0), peak, 1e-14);
  EXPECT_NEAR(FilmReflectance(550.0 / (2.0 * n), 550.0), 0.0, 1e-14);
  EXPECT_NEAR(peak, 0.0771, 2e-4); // 7.7 % at n = 1.33
  // Much thinner than the wavelength: R ~ (2 pi n d / lambda)^2 ... times
  // 4 r^2 / (1 - r^2)^2, the black film.
  const double d = 1.0;
  const double delta = 4.0 * Pi * n * d / 550.0;
  const double small = 2.0 * r * r * (delta * delta / 2.0) / ((1.0 - r * r) * (1.0 - r * r));
  EXPECT_NEAR(FilmReflectance(d, 550.0) / small, 1.0, 1e-3);
  EXPECT_EQ(FilmReflectance(0.0, 550.0), 0.0);
  EXPECT_EQ(FilmReflectance(-5.0, 550.0), 0.0);
  EXPECT_EQ(FilmReflectance(std::nan(""), 550.0), 0.0);
  // Never above the peak, never negative.
  for (double t = 0.0; t < 2000.0; t += 7.3)
  {
    for (double l = 380.0; l <= 780.0; l += 13.0)
    {
      const double R = FilmReflectance(t, l);
      EXPECT_GE(R, 0.0);
      EXPECT_LE(R, peak + 1e-15);
    }
  }
}

TEST(ThinFilmOptics, WhiteReflectorAndObserver)
{
  // The colour matching fit: ybar peaks near 555 nm at about 1, the
  // illuminant table is 100 at 560 nm.
  EXPECT_NEAR(ColorMatching(555.0)[1], 1.0, 0.02);
  EXPECT_NEAR(IlluminantD65(560.0), 100.0, 1e-12);
  EXPECT_NEAR(IlluminantD65(565.0), 0.5 * (100.0 + 96.33), 1e-12);
  // D65 white through the observer gives sRGB white: a reflector of R = 1
  // is (Y = 1) X/Y and Z/Y of D65, (0.9505, 1.0890).
  double X = 0.0, Y = 0.0, Z = 0.0;
  for (double l = 380.0; l <= 780.0; l += 1.0)
  {
    const std::array<double, 3> c = ColorMatching(l);
    X += IlluminantD65(l) * c[0];
    Y += IlluminantD65(l) * c[1];
    Z += IlluminantD65(l) * c[2];
  }
  EXPECT_NEAR(X / Y, 0.9505, 0.01);
  EXPECT_NEAR(Z / Y, 1.0890, 0.01);
  const std::array<double, 3> white = XYZToSRGB({ X / Y, 1.0, Z / Y });
  for (double c : white)
  {
    EXPECT_NEAR(c, 1.0, 0.02);
  }
}

TEST(ThinFilmOptics, ColoursMatchOurNumericIntegration)
{
  // From a separate program: the trapezoid rule every 0.1 nm (ours: 2 nm in
  // the table, 1 nm in FilmXYZ), exposure 1 / 0.076133.
  struct Row
  {
    double nm;
    int rgb[3];
    double xyz[3];
  };
  const Row rows[] = {
    { 0, { 0, 0, 0 }, { 0.0, 0.0, 0.0 } },
    { 100, { 250, 255, 247 }, { 0.070430, 0.075935, 0.077882 } },
    { 300, { 198, 255, 176 }, { 0.051675, 0.067492, 0.041736 } },
    { 500, { 94, 252, 97 }, { 0.031530, 0.055270, 0.017583 } },
    { 1000, { 235, 175, 176 }, { 0.043706, 0.039099, 0.036447 } },
  };
  const FilmColorTable table;
  EXPECT_NEAR(1.0 / table.GetExposure(), 0.076133, 2e-5);
  for (const Row& row : rows)
  {
    const std::array<double, 3> xyz = FilmXYZ(row.nm);
    for (int c = 0; c < 3; ++c)
    {
      EXPECT_NEAR(xyz[c], row.xyz[c], 2e-5) << row.nm << " nm, XYZ component " << c;
    }
    const std::array<std::uint8_t, 3> rgb = table.Color8(row.nm);
    for (int c = 0; c < 3; ++c)
    {
      EXPECT_NEAR(rgb[c], row.rgb[c], 2) << row.nm << " nm, sRGB component " << c;
    }
  }
}

TEST(ThinFilmOptics, InterferenceSequence)
{
  // Thickening from nothing, a soap film shows black, silver-white, yellow,
  // magenta, blue, green (the first orders of Newton's sequence).
  const FilmColorTable table;
  std::vector<std::string> seen;
  for (double d = 0.0; d <= 520.0; d += 2.0)
  {
    const std::string name = Name(table.Color(d));
    if (name == "pale" || name == "other")
    {
      continue;
    }
    if (seen.empty() || seen.back() != name)
    {
      seen.push_back(name);
    }
  }
  const std::vector<std::string> expected = { "black", "white", "yellow", "magenta", "blue",
    "green" };
  ASSERT_GE(seen.size(), expected.size());
  EXPECT_EQ(std::vector<std::string>(seen.begin(), seen.begin() + expected.size()), expected)
    << "first colours seen: " << [&] {
         std::string s;
         for (const std::string& n : seen)
         {
           s += n + " ";
         }
         return s;
       }();
  // Films thicker than a few micrometres lose their colour (the orders
  // overlap): pale, close to white.
  EXPECT_LT(ToHsv(table.Color(3000.0)).s, 0.2);
  // Beyond the table the last colour is kept; nonsense is black.
  EXPECT_EQ(table.Color8(1e9), table.Color8(3000.0));
  EXPECT_EQ(table.Color8(std::nan("")), table.Color8(0.0));
  EXPECT_EQ(table.Color8(-1.0)[0], 0);
}
