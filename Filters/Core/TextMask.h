/**
 * @file TextMask.h
 * @brief From rendered text to a target mask (VTK-free): words, threshold,
 * hole filling, components, layout of several words, the word shown at a time.
 *
 * The text is rendered elsewhere (vtkTextTargetSource uses VTK's FreeType
 * tools); this file gets its anti-aliased coverage and makes the target a
 * bubble can take:
 * - inside is coverage > CoverageThreshold (0.5), the same rule as Target
 *   Image Reader's (intensity = 1 - coverage < 0.5 is inside);
 * - holes (the counters of A, B, O, ...: every connected part of the
 *   background that does not reach the image border) are kept as drawn, or
 *   filled on request (one bubble, a closed curve, cannot keep a hole, so a
 *   word for one bubble per letter is filled; a foam keeps them open);
 * - the connected parts of the (filled) mask are counted ("Hi" has three:
 *   the H, the stem and the dot of the i), for one bubble per part later.
 *
 * Connectivity: the inside is 8-connected (pixels touching at a corner are
 * one part) and the background 4-connected, the usual pair for which every
 * hole lies inside exactly one part. So a background pixel that reaches the
 * outside only through a corner where two inside pixels touch diagonally is
 * a hole, consistently with the parts being one.
 *
 * Images are cv::Mat with row 0 at the lowest y (the core's Grid2D order);
 * nothing here flips rows.
 */
#ifndef bubbleflow_TextMask_h
#define bubbleflow_TextMask_h

#include <opencv2/core.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace bubbleflow
{

/// A pixel whose coverage (in [0,1]) is above this is inside the text.
constexpr double CoverageThreshold = 0.5;
/// Separates the words of a temporal text ("S|O|N").
constexpr char WordSeparator = '|';
/// Relative tolerance of WordAtTime: a time within 1e-9 word durations below
/// a word's start (round-off of k * duration) already shows that word.
constexpr double WordTimeTolerance = 1e-9;

/**
 * Splits `text` at WordSeparator into words, each trimmed of leading and
 * trailing white space (spaces inside a word stay: "HI THERE" is one word).
 * Returns false with `error` set when the text is empty or blank, or when a
 * word is empty ("A||B", a trailing '|').
 */
bool SplitWords(const std::string& text, std::vector<std::string>& words, std::string& error);

/// The characters (UTF-8 code points) of `text` in order, each as its bytes;
/// a byte that does not start a valid sequence is one character.
std::vector<std::string> SplitCharacters(const std::string& text);

/// True for the ASCII white space characters (space, tab, newline, ...).
bool IsBlank(const std::string& character);

/// Index of the word shown at time t when each word lasts `duration` (> 0):
/// the word whose start k * duration is at or before t, clamped to
/// [0, count - 1]. NaN shows word 0. count 0 returns 0.
std::size_t WordAtTime(double t, double duration, std::size_t count);

/// Mask CV_8UC1 (0/1) of coverage > threshold; `coverage` is CV_32FC1 in [0,1].
cv::Mat ThresholdCoverage(const cv::Mat& coverage, double threshold = CoverageThreshold);

/// Number of holes of a CV_8UC1 mask (non-zero inside): the 4-connected
/// background parts that do not touch the image border.
int CountHoles(const cv::Mat& mask);

/// Makes the holes of a CV_8UC1 mask inside (value 1). Returns how many
/// holes were filled; `filled`, if given, gets 1 on the pixels that changed.
int FillHoles(cv::Mat& mask, cv::Mat* filled = nullptr);

/// Number of 8-connected parts of the non-zero pixels of a CV_8UC1 mask.
int CountComponents(const cv::Mat& mask);

/// One rendered word, cropped to its ink.
struct WordMask
{
  cv::Mat Mask;     ///< CV_8UC1, 1 inside (holes filled if asked), 0 outside
  cv::Mat Coverage; ///< CV_32FC1 in [0,1], the anti-aliased ink; 1 on filled holes
  int HolesFilled{ 0 }; ///< holes made inside (0 when they are kept)
  int Holes{ 0 };       ///< holes Mask still has (0 when they were filled)
  int Components{ 0 };
  std::size_t InsideCount{ 0 }; ///< inside pixels of Mask (filled holes included)
};

/**
 * Crops a word's coverage (CV_32FC1 in [0,1]) to the box of its ink (every
 * pixel with coverage > 0, so the anti-aliased fringe is kept), thresholds
 * it, fills the holes when `fillHoles` (else counts them) and counts the
 * parts. Returns false with `error` set when nothing is inside (a blank
 * word, or strokes too thin to cover half a pixel).
 */
bool MakeWordMask(const cv::Mat& coverage, WordMask& word, std::string& error, bool fillHoles = true);

/// Size of the image that holds any of `words` with `padding` pixels of
/// background on every side: the largest width and height, plus 2 padding.
cv::Size CommonCanvas(const std::vector<WordMask>& words, int padding);

/**
 * The word placed in a canvas of `canvas` pixels, centred (offsets rounded
 * down): `mask` gets CV_8UC1 0/1 and `coverage` CV_32FC1, zero outside the
 * word. Returns false if the word does not fit.
 */
bool PlaceCentered(const WordMask& word, cv::Size canvas, cv::Mat& mask, cv::Mat& coverage);

/**
 * The warning for letters whose holes were filled, naming them:
 * "the letters 'A', 'B' have holes; they are filled because FillHoles is
 * on ..." (or "the
 * letter 'O' has a hole; it is filled ..."). `letterHoles` is the number of
 * holes of the named letters together (it picks "a hole" or "holes" for a
 * single letter); `extraHoles` counts holes that no single letter has
 * (letters touching each other), mentioned if above 0. Empty if there is
 * nothing to report.
 */
std::string HoleWarning(const std::vector<std::string>& letters, int letterHoles, int extraHoles);

} // namespace bubbleflow

#endif
