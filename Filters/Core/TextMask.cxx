#include "TextMask.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>

namespace bubbleflow
{
namespace
{
constexpr const char* kBlanks = " \t\n\r\v\f";

std::string Trim(const std::string& s)
{
  const std::size_t first = s.find_first_not_of(kBlanks);
  if (first == std::string::npos)
  {
    return std::string();
  }
  const std::size_t last = s.find_last_not_of(kBlanks);
  return s.substr(first, last - first + 1);
}

/// The mask padded by one background pixel on every side, 0 background and
/// 1 inside, with the background reached from the border (4-connected)
/// flooded to 2: what stays 0 are the holes.
cv::Mat FloodOutside(const cv::Mat& mask)
{
  cv::Mat padded(mask.rows + 2, mask.cols + 2, CV_8UC1, cv::Scalar(0));
  cv::Mat inner = padded(cv::Rect(1, 1, mask.cols, mask.rows));
  inner.setTo(1, mask != 0);
  cv::floodFill(padded, cv::Point(0, 0), cv::Scalar(2), nullptr, cv::Scalar(0), cv::Scalar(0), 4);
  return padded;
}

/// Holes (1) of a flooded padded mask, cropped back to the mask's size.
cv::Mat HolesOf(const cv::Mat& flooded)
{
  cv::Mat holes = (flooded(cv::Rect(1, 1, flooded.cols - 2, flooded.rows - 2)) == 0);
  holes /= 255;
  return holes;
}

int CountParts(const cv::Mat& binary, int connectivity)
{
  if (binary.empty() || cv::countNonZero(binary) == 0)
  {
    return 0;
  }
  cv::Mat labels;
  return cv::connectedComponents(binary, labels, connectivity, CV_32S) - 1;
}
} // namespace

//------------------------------------------------------------------------------
bool SplitWords(const std::string& text, std::vector<std::string>& words, std::string& error)
{
  words.clear();
  if (Trim(text).empty())
  {
    error = "the text is empty; type the word to show in Text (several words separated by '|' "
            "are shown one after another)";
    return false;
  }
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true)
  {
    const std::size_t end = text.find(WordSeparator, start);
    parts.push_back(Trim(text.substr(start, end == std::string::npos ? std::string::npos : end - start)));
    if (end == std::string::npos)
    {
      break;
    }
    start = end + 1;
  }
  for (std::size_t k = 0; k < parts.size(); ++k)
  {
    if (parts[k].empty())
    {
      std::ostringstream os;
      os << "word " << k + 1 << " of " << parts.size() << " in the text '" << text
         << "' is empty (two '|' in a row, or a '|' at an end); remove the extra '|' or type a "
            "word there";
      error = os.str();
      return false;
    }
  }
  words = std::move(parts);
  return true;
}

//------------------------------------------------------------------------------
std::vector<std::string> SplitCharacters(const std::string& text)
{
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < text.size())
  {
    const auto lead = static_cast<unsigned char>(text[i]);
    std::size_t length = 1;
    if (lead >= 0xC2 && lead <= 0xDF)
    {
      length = 2;
    }
    else if (lead >= 0xE0 && lead <= 0xEF)
    {
      length = 3;
    }
    else if (lead >= 0xF0 && lead <= 0xF4)
    {
      length = 4;
    }
    bool valid = i + length <= text.size();
    for (std::size_t k = 1; valid && k < length; ++k)
    {
      valid = (static_cast<unsigned char>(text[i + k]) & 0xC0) == 0x80;
    }
    if (!valid)
    {
      length = 1;
    }
    out.push_back(text.substr(i, length));
    i += length;
  }
  return out;
}

//------------------------------------------------------------------------------
bool IsBlank(const std::string& character)
{
  return character.size() == 1 && std::string(kBlanks).find(character[0]) != std::string::npos;
}

//------------------------------------------------------------------------------
std::size_t WordAtTime(double t, double duration, std::size_t count)
{
  if (count == 0 || std::isnan(t) || !(duration > 0.0))
  {
    return 0;
  }
  const double k = std::floor(t / duration + WordTimeTolerance);
  if (!(k > 0.0))
  {
    return 0;
  }
  if (k >= static_cast<double>(count - 1))
  {
    return count - 1;
  }
  return static_cast<std::size_t>(k);
}

//------------------------------------------------------------------------------
cv::Mat ThresholdCoverage(const cv::Mat& coverage, double threshold)
{
  cv::Mat mask = coverage > threshold; // 255 / 0; NaN compares false: outside
  mask /= 255;
  return mask;
}

//------------------------------------------------------------------------------
int CountHoles(const cv::Mat& mask)
{
  if (mask.empty())
  {
    return 0;
  }
  return CountParts(HolesOf(FloodOutside(mask)), 4);
}

//------------------------------------------------------------------------------
int FillHoles(cv::Mat& mask, cv::Mat* filled)
{
  if (mask.empty())
  {
    if (filled)
    {
      filled->release();
    }
    return 0;
  }
  const cv::Mat holes = HolesOf(FloodOutside(mask));
  const int count = CountParts(holes, 4);
  mask.setTo(1, holes);
  if (filled)
  {
    *filled = holes;
  }
  return count;
}

//------------------------------------------------------------------------------
int CountComponents(const cv::Mat& mask)
{
  if (mask.empty())
  {
    return 0;
  }
  return CountParts(mask != 0, 8);
}

//------------------------------------------------------------------------------
bool MakeWordMask(const cv::Mat& coverage, WordMask& word, std::string& error, bool fillHoles)
{
  word = WordMask();
  if (coverage.empty() || coverage.type() != CV_32FC1)
  {
    error = "the rendered text is empty";
    return false;
  }
  const cv::Rect box = cv::boundingRect(coverage > 0.0f);
  if (box.area() == 0)
  {
    error = "the text has no visible glyph (only spaces, or characters the font draws as "
            "nothing); type letters the font has";
    return false;
  }
  word.Coverage = coverage(box).clone();
  word.Mask = ThresholdCoverage(word.Coverage);
  if (cv::countNonZero(word.Mask) == 0)
  {
    error = "no pixel of the text is more than half covered (the strokes are thinner than a "
            "pixel); raise FontSize";
    return false;
  }
  if (fillHoles)
  {
    cv::Mat filled;
    word.HolesFilled = FillHoles(word.Mask, &filled);
    word.Coverage.setTo(1.0f, filled);
  }
  else
  {
    word.Holes = CountHoles(word.Mask);
  }
  word.Components = CountComponents(word.Mask);
  word.InsideCount = static_cast<std::size_t>(cv::countNonZero(word.Mask));
  return true;
}

//------------------------------------------------------------------------------
cv::Size CommonCanvas(const std::vector<WordMask>& words, int padding)
{
  int w = 0, h = 0;
  for (const WordMask& word : words)
  {
    w = std::max(w, word.Mask.cols);
    h = std::max(h, word.Mask.rows);
  }
  return cv::Size(w + 2 * padding, h + 2 * padding);
}

//------------------------------------------------------------------------------
bool PlaceCentered(const WordMask& word, cv::Size canvas, cv::Mat& mask, cv::Mat& coverage)
{
  const int w = word.Mask.cols, h = word.Mask.rows;
  if (w > canvas.width || h > canvas.height || word.Coverage.size() != word.Mask.size())
  {
    return false;
  }
  mask = cv::Mat(canvas, CV_8UC1, cv::Scalar(0));
  coverage = cv::Mat(canvas, CV_32FC1, cv::Scalar(0));
  const cv::Rect at((canvas.width - w) / 2, (canvas.height - h) / 2, w, h);
  word.Mask.copyTo(mask(at));
  word.Coverage.copyTo(coverage(at));
  return true;
}

//------------------------------------------------------------------------------
std::string HoleWarning(const std::vector<std::string>& letters, int letterHoles, int extraHoles)
{
  std::ostringstream os;
  if (!letters.empty())
  {
    os << (letters.size() == 1 ? "the letter " : "the letters ");
    for (std::size_t k = 0; k < letters.size(); ++k)
    {
      os << (k ? ", '" : "'") << letters[k] << "'";
    }
    const bool one = letters.size() == 1 && letterHoles <= 1;
    os << (letters.size() == 1 ? (one ? " has a hole; it is" : " has holes; they are")
                               : " have holes; they are");
    os << " filled because FillHoles is on (one bubble per letter cannot keep a hole; turn "
          "FillHoles off and fill the word with Foam Seed On Target to keep the counters open)";
  }
  if (extraHoles > 0)
  {
    os << (letters.empty() ? "" : "; ") << "touching letters enclose " << extraHoles
       << (extraHoles == 1 ? " more hole, filled too" : " more holes, filled too");
  }
  return os.str();
}

} // namespace bubbleflow
