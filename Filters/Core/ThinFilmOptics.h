// BubbleFlow core: the colour of a soap film of a given thickness.
/**
 * @file ThinFilmOptics.h
 * @brief Thin-film interference colours of a soap film (VTK-free).
 *
 * A soap film is a water layer of refractive index n (1.33) and thickness d
 * in air. At normal incidence (the view-independent colour) the light
 * reflected by its two faces interferes with a phase difference
 * delta = 4 pi n d / lambda, and the Airy reflectance of the lossless film is
 *
 *   R(d, lambda) = 2 r^2 (1 - cos delta) / (1 + r^4 - 2 r^2 cos delta),
 *   r = (n - 1) / (n + 1),
 *
 * zero for a film much thinner than the wavelength (the black film) and at
 * most 4 r^2 / (1 + r^2)^2 (7.7 % at n = 1.33). The colour is that spectrum
 * under the D65 illuminant seen by the CIE 1931 standard observer:
 * X = sum S R xbar / sum S ybar (and Y, Z likewise) over 380..780 nm, so a
 * perfect white reflector has Y = 1; then linear sRGB (D65 white) and the
 * sRGB transfer curve. The colour matching functions are the multi-lobe
 * Gaussian fit of Wyman, Sloan and Shirley (JCGT 2(2), 2013) to the CIE 1931
 * 2-degree observer; the illuminant is the CIE D65 table at 10 nm,
 * interpolated linearly.
 *
 * A film reflects little, so colours are scaled by an exposure: 1 / Y of
 * the brightest first-order white (about 100 nm), the default, shows that
 * film as white and the interference orders as the familiar sequence
 * black, silver-white, yellow, magenta, blue, green, ...
 */
#ifndef BubbleFlow_ThinFilmOptics_h
#define BubbleFlow_ThinFilmOptics_h

#include <array>
#include <cstdint>
#include <vector>

namespace bubbleflow
{

/// Refractive index of a soap film (water with surfactant).
constexpr double SoapFilmRefractiveIndex = 1.33;

/// Airy reflectance of a lossless film of index n and thickness d (nm) in air
/// at normal incidence for light of vacuum wavelength lambda (nm), in [0, 1).
double FilmReflectance(double thicknessNm, double wavelengthNm,
  double refractiveIndex = SoapFilmRefractiveIndex);

/// CIE 1931 colour matching functions (the fit named above) at lambda (nm).
std::array<double, 3> ColorMatching(double wavelengthNm);

/// Relative spectral power of the CIE D65 illuminant (100 at 560 nm).
double IlluminantD65(double wavelengthNm);

/// CIE XYZ of the film under D65, normalised so that a perfect white
/// reflector has Y = 1 (integrated every stepNm from 380 to 780 nm).
std::array<double, 3> FilmXYZ(double thicknessNm, double refractiveIndex = SoapFilmRefractiveIndex,
  double stepNm = 1.0);

/// XYZ (Y of white = 1) to gamma-encoded sRGB in [0, 1], each component
/// clamped after the linear transform.
std::array<double, 3> XYZToSRGB(const std::array<double, 3>& xyz);

/// Y of the brightest film thinner than 400 nm: the exposure 1 / this shows
/// the first-order white as white.
double BrightestFilmLuminance(double refractiveIndex = SoapFilmRefractiveIndex);

/**
 * A lookup table of film colours against thickness, for colouring many
 * points per step: colours every ResolutionNm from 0 to MaximumNm, the
 * nearest entry is returned (thicker films are given the last entry's
 * colour: past a few micrometres the orders wash out to a pale pink-white).
 */
class FilmColorTable
{
public:
  explicit FilmColorTable(double exposure = 0.0, double refractiveIndex = SoapFilmRefractiveIndex,
    double maximumNm = 3000.0, double resolutionNm = 1.0);

  /// sRGB in [0, 1] of a film of this thickness (nm; NaN or negative: black).
  std::array<double, 3> Color(double thicknessNm) const;
  /// The same as 8-bit RGB.
  std::array<std::uint8_t, 3> Color8(double thicknessNm) const;

  double GetExposure() const { return this->Exposure; }

private:
  double Exposure;
  double ResolutionNm;
  std::vector<std::array<double, 3>> Table;
};

} // namespace bubbleflow

#endif
