// Unit tests of the VTK-free text mask core (Filters/Core/TextMask.h):
// word splitting, the word shown at a time, threshold, hole filling with the
// 8/4 connectivity pair, component counts, centring in a common canvas and
// the hole warning's wording.
#include "TextMask.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <limits>
#include <string>
#include <vector>

namespace
{
using bubbleflow::CountComponents;
using bubbleflow::CountHoles;
using bubbleflow::FillHoles;
using bubbleflow::MakeWordMask;
using bubbleflow::WordAtTime;
using bubbleflow::WordMask;

/// Mask from rows of '#' (inside) and '.' (outside), first string = row 0.
cv::Mat Art(const std::vector<std::string>& rows)
{
  cv::Mat m(static_cast<int>(rows.size()), static_cast<int>(rows[0].size()), CV_8UC1, cv::Scalar(0));
  for (int r = 0; r < m.rows; ++r)
  {
    for (int c = 0; c < m.cols; ++c)
    {
      m.at<unsigned char>(r, c) = rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] == '#' ? 1 : 0;
    }
  }
  return m;
}

/// A ring (annulus) as coverage in [0,1]: 1 between radii r0 and r1.
cv::Mat RingCoverage(int n, double r0, double r1)
{
  cv::Mat cov(n, n, CV_32FC1, cv::Scalar(0));
  cv::circle(cov, cv::Point(n / 2, n / 2), static_cast<int>(r1), cv::Scalar(1.0), cv::FILLED);
  cv::circle(cov, cv::Point(n / 2, n / 2), static_cast<int>(r0), cv::Scalar(0.0), cv::FILLED);
  return cov;
}
} // namespace

TEST(TextMask, SplitWordsTrimsAndKeepsInnerSpaces)
{
  std::vector<std::string> words;
  std::string error;
  ASSERT_TRUE(bubbleflow::SplitWords("S|O|N", words, error)) << error;
  EXPECT_EQ(words, (std::vector<std::string>{ "S", "O", "N" }));
  ASSERT_TRUE(bubbleflow::SplitWords("  HI THERE | you ", words, error)) << error;
  EXPECT_EQ(words, (std::vector<std::string>{ "HI THERE", "you" }));
  ASSERT_TRUE(bubbleflow::SplitWords("L", words, error));
  EXPECT_EQ(words.size(), 1u);
}

TEST(TextMask, SplitWordsRefusesEmptyTextAndEmptyWords)
{
  std::vector<std::string> words{ "stale" };
  std::string error;
  EXPECT_FALSE(bubbleflow::SplitWords("", words, error));
  EXPECT_NE(error.find("empty"), std::string::npos) << error;
  EXPECT_TRUE(words.empty());
  EXPECT_FALSE(bubbleflow::SplitWords(" \t\n", words, error));
  EXPECT_FALSE(bubbleflow::SplitWords("A||B", words, error));
  EXPECT_NE(error.find("word 2 of 3"), std::string::npos) << error;
  EXPECT_FALSE(bubbleflow::SplitWords("A|", words, error));
  EXPECT_NE(error.find("word 2 of 2"), std::string::npos) << error;
  EXPECT_FALSE(bubbleflow::SplitWords("|", words, error));
}

TEST(TextMask, SplitCharactersIsUtf8Aware)
{
  const auto chars = bubbleflow::SplitCharacters("A\xC3\xA9\xE2\x82\xAC\xF0\x9F\x99\x82 \xFF");
  ASSERT_EQ(chars.size(), 6u);
  EXPECT_EQ(chars[0], "A");
  EXPECT_EQ(chars[1], "\xC3\xA9");         // e acute
  EXPECT_EQ(chars[2], "\xE2\x82\xAC");     // euro sign
  EXPECT_EQ(chars[3], "\xF0\x9F\x99\x82"); // emoji
  EXPECT_TRUE(bubbleflow::IsBlank(chars[4]));
  EXPECT_EQ(chars[5], "\xFF"); // invalid byte: one character
  EXPECT_FALSE(bubbleflow::IsBlank(chars[0]));
  // A truncated sequence does not swallow the next character.
  const auto cut = bubbleflow::SplitCharacters("\xC3" "A");
  ASSERT_EQ(cut.size(), 2u);
  EXPECT_EQ(cut[1], "A");
}

TEST(TextMask, WordAtTimeSnapsDownAndClamps)
{
  EXPECT_EQ(WordAtTime(0.0, 10.0, 3), 0u);
  EXPECT_EQ(WordAtTime(9.99, 10.0, 3), 0u);
  EXPECT_EQ(WordAtTime(10.0, 10.0, 3), 1u);
  EXPECT_EQ(WordAtTime(15.0, 10.0, 3), 1u);
  EXPECT_EQ(WordAtTime(20.0, 10.0, 3), 2u);
  EXPECT_EQ(WordAtTime(29.0, 10.0, 3), 2u);
  EXPECT_EQ(WordAtTime(1e9, 10.0, 3), 2u);
  EXPECT_EQ(WordAtTime(-5.0, 10.0, 3), 0u);
  EXPECT_EQ(WordAtTime(std::numeric_limits<double>::infinity(), 10.0, 3), 2u);
  EXPECT_EQ(WordAtTime(-std::numeric_limits<double>::infinity(), 10.0, 3), 0u);
  EXPECT_EQ(WordAtTime(std::nan(""), 10.0, 3), 0u);
  EXPECT_EQ(WordAtTime(5.0, 10.0, 0), 0u);
  // 0.1 + 0.2 is 0.30000000000000004 and 3 * 0.1 too: round-off of a step
  // time shows that step's word, in both directions.
  EXPECT_EQ(WordAtTime(0.1 + 0.2, 0.1, 10), 3u);
  EXPECT_EQ(WordAtTime(0.3 * (1.0 - 1e-12), 0.1, 10), 3u);
  EXPECT_EQ(WordAtTime(0.7, 0.1, 10), 7u); // 0.7 / 0.1 = 6.999999999999999
}

TEST(TextMask, ThresholdIsStrictlyAboveOneHalf)
{
  cv::Mat cov = (cv::Mat_<float>(1, 5) << 0.0f, 127.0f / 255.0f, 0.5f, 128.0f / 255.0f, 1.0f);
  cv::Mat mask = bubbleflow::ThresholdCoverage(cov);
  ASSERT_EQ(mask.type(), CV_8UC1);
  EXPECT_EQ(mask.at<unsigned char>(0, 0), 0);
  EXPECT_EQ(mask.at<unsigned char>(0, 1), 0);
  EXPECT_EQ(mask.at<unsigned char>(0, 2), 0); // 1 - 0.5 = 0.5 is not < 0.5 in the reader
  EXPECT_EQ(mask.at<unsigned char>(0, 3), 1);
  EXPECT_EQ(mask.at<unsigned char>(0, 4), 1);
  cv::Mat nan = (cv::Mat_<float>(1, 1) << std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(bubbleflow::ThresholdCoverage(nan).at<unsigned char>(0, 0), 0);
}

TEST(TextMask, HolesAreFilledAndCounted)
{
  cv::Mat o = Art({ ".......",
                    ".#####.",
                    ".#...#.",
                    ".#...#.",
                    ".#####.",
                    "......." });
  EXPECT_EQ(CountHoles(o), 1);
  EXPECT_EQ(CountComponents(o), 1);
  cv::Mat filled;
  cv::Mat m = o.clone();
  EXPECT_EQ(FillHoles(m, &filled), 1);
  EXPECT_EQ(cv::countNonZero(m), 20);
  EXPECT_EQ(cv::countNonZero(filled), 6);
  EXPECT_EQ(CountHoles(m), 0);

  // B: two holes.
  cv::Mat b = Art({ "####.",
                    "#..#.",
                    "####.",
                    "#..#.",
                    "####." });
  EXPECT_EQ(CountHoles(b), 2);
  EXPECT_EQ(FillHoles(b), 2);
  EXPECT_EQ(cv::countNonZero(b), 20);
}

TEST(TextMask, BackgroundReachingTheBorderIsNoHole)
{
  // A "C" and a shape whose "hole" opens at the image border.
  cv::Mat c = Art({ "####",
                    "#...",
                    "####" });
  EXPECT_EQ(CountHoles(c), 0);
  cv::Mat edge = Art({ "#.#",
                       "#.#",
                       "###" });
  EXPECT_EQ(CountHoles(edge), 0);
  cv::Mat before = edge.clone();
  EXPECT_EQ(FillHoles(edge), 0);
  EXPECT_EQ(cv::countNonZero(edge != before), 0);
}

TEST(TextMask, InsideIsEightConnectedBackgroundFourConnected)
{
  // Two pixels touching at a corner are one part; the background pixel
  // closed in by corners only is a hole (background is 4-connected).
  cv::Mat diag = Art({ "#.",
                       ".#" });
  EXPECT_EQ(CountComponents(diag), 1);
  cv::Mat diamond = Art({ ".#.",
                          "#.#",
                          ".#." });
  EXPECT_EQ(CountComponents(diamond), 1);
  EXPECT_EQ(CountHoles(diamond), 1);
  cv::Mat two = Art({ "#..#",
                      "#..#" });
  EXPECT_EQ(CountComponents(two), 2);
  EXPECT_EQ(CountComponents(cv::Mat(3, 3, CV_8UC1, cv::Scalar(0))), 0);
  EXPECT_EQ(CountComponents(cv::Mat()), 0);
  EXPECT_EQ(CountHoles(cv::Mat()), 0);
}

TEST(TextMask, MakeWordMaskCropsFillsAndCounts)
{
  // A ring with an island inside its hole: filling the hole swallows the
  // island, so one part remains.
  cv::Mat cov = RingCoverage(64, 12, 20);
  cv::circle(cov, cv::Point(32, 32), 3, cv::Scalar(1.0), cv::FILLED);
  cov.at<float>(5, 5) = 0.3f; // faint fringe: kept in the crop, outside the mask
  WordMask word;
  std::string error;
  ASSERT_TRUE(MakeWordMask(cov, word, error)) << error;
  EXPECT_EQ(word.HolesFilled, 1);
  EXPECT_EQ(word.Components, 1);
  EXPECT_EQ(word.Mask.cols, (32 + 20) - 5 + 1); // from the fringe pixel to the ring's right
  EXPECT_EQ(word.Mask.rows, (32 + 20) - 5 + 1);
  EXPECT_EQ(static_cast<int>(word.InsideCount), cv::countNonZero(word.Mask));
  // Coverage agrees with the filled mask: > 0.5 exactly on the mask.
  cv::Mat agree = bubbleflow::ThresholdCoverage(word.Coverage) != word.Mask;
  EXPECT_EQ(cv::countNonZero(agree), 0);
  // Filled, the ring is the whole disk of radius 20.
  cv::Mat disk(64, 64, CV_8UC1, cv::Scalar(0));
  cv::circle(disk, cv::Point(32, 32), 20, cv::Scalar(1), cv::FILLED);
  EXPECT_EQ(static_cast<int>(word.InsideCount), cv::countNonZero(disk));
}

TEST(TextMask, MakeWordMaskKeepsHolesOpenUnlessAsked)
{
  // The same ring with the hole kept: the mask is the ring itself, its
  // hole counted, nothing filled, the coverage untouched in the hole.
  const cv::Mat cov = RingCoverage(64, 12, 20);
  WordMask open, filled;
  std::string error;
  ASSERT_TRUE(MakeWordMask(cov, open, error, false)) << error;
  ASSERT_TRUE(MakeWordMask(cov, filled, error, true)) << error;
  EXPECT_EQ(open.Holes, 1);
  EXPECT_EQ(open.HolesFilled, 0);
  EXPECT_EQ(filled.Holes, 0);
  EXPECT_EQ(filled.HolesFilled, 1);
  EXPECT_EQ(CountHoles(open.Mask), 1);
  EXPECT_EQ(CountHoles(filled.Mask), 0);
  cv::Mat ring(64, 64, CV_8UC1, cv::Scalar(0));
  cv::circle(ring, cv::Point(32, 32), 20, cv::Scalar(1), cv::FILLED);
  cv::circle(ring, cv::Point(32, 32), 12, cv::Scalar(0), cv::FILLED);
  EXPECT_NEAR(static_cast<double>(open.InsideCount), cv::countNonZero(ring), 0.02 * cv::countNonZero(ring));
  EXPECT_GT(filled.InsideCount, open.InsideCount + 400); // the hole: about pi 12^2 = 452 px
  const cv::Point centre(open.Mask.cols / 2, open.Mask.rows / 2);
  EXPECT_EQ(open.Mask.at<unsigned char>(centre), 0);
  EXPECT_EQ(open.Coverage.at<float>(centre), 0.0f);
  EXPECT_EQ(filled.Mask.at<unsigned char>(centre), 1);
}

TEST(TextMask, MakeWordMaskRefusesNoInk)
{
  WordMask word;
  std::string error;
  EXPECT_FALSE(MakeWordMask(cv::Mat(8, 8, CV_32FC1, cv::Scalar(0)), word, error));
  EXPECT_NE(error.find("no visible glyph"), std::string::npos) << error;
  EXPECT_FALSE(MakeWordMask(cv::Mat(8, 8, CV_32FC1, cv::Scalar(0.4)), word, error));
  EXPECT_NE(error.find("FontSize"), std::string::npos) << error;
  EXPECT_FALSE(MakeWordMask(cv::Mat(), word, error));
  EXPECT_FALSE(MakeWordMask(cv::Mat(4, 4, CV_8UC1, cv::Scalar(1)), word, error));
}

TEST(TextMask, WordsAreCentredInOneCanvas)
{
  WordMask wide, tall;
  std::string error;
  cv::Mat a(20, 40, CV_32FC1, cv::Scalar(0));
  a(cv::Rect(5, 5, 30, 4)).setTo(1.0);
  cv::Mat b(50, 20, CV_32FC1, cv::Scalar(0));
  b(cv::Rect(3, 2, 5, 41)).setTo(1.0);
  ASSERT_TRUE(MakeWordMask(a, wide, error));
  ASSERT_TRUE(MakeWordMask(b, tall, error));
  const cv::Size canvas = bubbleflow::CommonCanvas({ wide, tall }, 7);
  EXPECT_EQ(canvas, cv::Size(30 + 14, 41 + 14));
  cv::Mat mask, cov;
  ASSERT_TRUE(bubbleflow::PlaceCentered(wide, canvas, mask, cov));
  EXPECT_EQ(mask.size(), canvas);
  EXPECT_EQ(cv::boundingRect(mask), cv::Rect(7, (55 - 4) / 2, 30, 4));
  ASSERT_TRUE(bubbleflow::PlaceCentered(tall, canvas, mask, cov));
  EXPECT_EQ(cv::boundingRect(mask), cv::Rect((44 - 5) / 2, 7, 5, 41));
  EXPECT_FALSE(bubbleflow::PlaceCentered(tall, cv::Size(4, 4), mask, cov));
}

TEST(TextMask, HoleWarningNamesTheLetters)
{
  EXPECT_EQ(bubbleflow::HoleWarning({}, 0, 0), "");
  EXPECT_EQ(bubbleflow::HoleWarning({ "A", "B" }, 3, 0),
    "the letters 'A', 'B' have holes; they are filled because FillHoles is on (one bubble per "
    "letter cannot keep a hole; turn FillHoles off and fill the word with Foam Seed On Target to "
    "keep the counters open)");
  const std::string o = bubbleflow::HoleWarning({ "O" }, 1, 0);
  EXPECT_EQ(o.rfind("the letter 'O' has a hole; it is filled", 0), 0u) << o;
  const std::string b = bubbleflow::HoleWarning({ "B" }, 2, 1);
  EXPECT_EQ(b.rfind("the letter 'B' has holes; they are filled", 0), 0u) << b;
  EXPECT_NE(b.find("; touching letters enclose 1 more hole"), std::string::npos) << b;
  EXPECT_EQ(bubbleflow::HoleWarning({}, 0, 2), "touching letters enclose 2 more holes, filled too");
}
