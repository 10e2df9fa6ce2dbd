// SPDX-FileCopyrightText: Copyright (c) BubbleFlow contributors
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkTextTargetSource
 * @brief A target image made of typed text: a word, or several words shown
 * one after another in time.
 *
 * Input: none (a source). Text is rendered with VTK's FreeType tools
 * (vtkFreeTypeTools::RenderString: no render window, no X display) in the
 * font of FontFile, FontSize pixels to the em (FreeType at 72 dpi, so a
 * capital letter is about 0.73 x FontSize tall in DejaVu Sans). The
 * anti-aliased coverage is thresholded at 0.5 (bubbleflow::CoverageThreshold).
 *
 * Output: the same image as vtkTargetImageReader's, so it plugs into Image
 * To Driver Field and Bubble Seed unchanged: vtkImageData, one point per
 * pixel, extent (0..w-1, 0..h-1, 0..0), origin (0,0,0), spacing (PixelSize,
 * PixelSize, 1) in world units, y up (the text reads upright). The image is
 * the text's ink box (every pixel with any coverage) plus Padding pixels of
 * background on every side. Point arrays:
 * - `TargetMask` (vtkUnsignedCharArray, active scalars): 1 inside, 0 outside.
 * - `Intensity` (vtkFloatArray): 1 - coverage in [0,1], as if the text were
 *   printed black on white paper and read by the reader: TargetMask is
 *   exactly Intensity < 0.5. Filled holes (below) have Intensity 0.
 * Field data:
 * - `TargetArea` (vtkDoubleArray): inside pixels (filled holes included)
 *   times PixelSize^2, world units squared;
 * - `ComponentCount` (vtkIntArray): connected parts of the mask (8-connected;
 *   "Hi" has 3);
 * - `FilledHoleCount` (vtkIntArray): holes filled in the word shown (0
 *   with FillHoles off);
 * - `HoleCount` (vtkIntArray): holes the mask shown has (the counters kept
 *   open; 0 with FillHoles on);
 * - `Word` (vtkStringArray): the word shown.
 *
 * Holes: with FillHoles off (default) the glyphs are the target as drawn,
 * counters open, as Target Image Reader gives a picture of the same text:
 * a foam (Foam Seed On Target) keeps them open, one bubble per letter
 * (Bubble Seed On Target) cannot and says so. With FillHoles on every part
 * of the background that does not reach the border becomes inside
 * (TargetArea counts it) and a warning names the letters that had holes:
 * the target one bubble per letter can take exactly.
 *
 * Time: Text may hold several words separated by '|' ("S|O|N"; white space
 * around each word is dropped). The source then publishes TIME_STEPS 0, d,
 * 2d, ... (d = WordDuration, one per word) and TIME_RANGE [0, n d], so each
 * word, the last one included, is shown for d time units; a request for time
 * t shows the word whose step is at or before t (clamped to the first and
 * last word) and stamps DATA_TIME_STEP with that step. Every word has the
 * same extent: the largest ink width and height of all words plus the
 * padding, each word centred in it, so a temporal blend downstream can mix
 * two words pixel by pixel. A single word publishes no time. (ParaView's
 * TimeRange information property is filled from TIME_STEPS, so the GUI shows
 * 0 to (n - 1) d; downstream VTK filters see the TIME_RANGE above.)
 *
 * Parallel: every rank produces the whole (small) image, like the reader.
 *
 * Errors (vtkErrorMacro, the request returns 0, the output is empty): empty
 * text or an empty word, a FontFile that does not exist or is not a font,
 * FontSize outside [1, MaximumFontSize], several words with WordDuration not
 * a positive number, a PixelSize that is not a positive number, and a text
 * whose image would exceed MaximumPixels (checked from the font's line box
 * before anything is rendered).
 */
#ifndef vtkTextTargetSource_h
#define vtkTextTargetSource_h

#include "BubbleFlowFiltersModule.h"
#include "vtkImageAlgorithm.h"

#include <cstddef> // for std::size_t
#include <memory>  // for std::unique_ptr
#include <string>  // for std::string

class BUBBLEFLOWFILTERS_EXPORT vtkTextTargetSource : public vtkImageAlgorithm
{
public:
  static vtkTextTargetSource* New();
  vtkTypeMacro(vtkTextTargetSource, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Smallest accepted PixelSize (world units), as the reader's.
  static constexpr double MinimumPixelSize = 1e-9;
  /// Largest accepted FontSize (pixels): FreeType's 26.6 fixed-point metrics
  /// overflow a little above 32000 px, and even one letter at 10000 px is a
  /// 7000 x 7000 image.
  static constexpr int MaximumFontSize = 10000;
  /// Largest Padding (pixels); MaximumPixels limits the image long before.
  static constexpr int MaximumPadding = 100000;
  /// Largest Depth (pixels); MaximumPixels limits the volume long before.
  static constexpr int MaximumDepth = 100000;

  ///@{
  /// The text to show: one word (letters, digits, spaces inside are kept),
  /// or several words separated by '|' shown one after another (see
  /// WordDuration). UTF-8. Default "S".
  vtkSetStringMacro(Text);
  vtkGetStringMacro(Text);
  ///@}

  ///@{
  /// TrueType or OpenType font file. Default
  /// /usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf (Debian package
  /// fonts-dejavu-core). An empty string uses VTK's built-in Arial Bold.
  vtkSetStringMacro(FontFile);
  vtkGetStringMacro(FontFile);
  ///@}

  ///@{
  /// Font size in pixels (the em height), 1 to MaximumFontSize; other values
  /// are an error at update time rather than silently clamped. Default 200.
  vtkSetMacro(FontSize, int);
  vtkGetMacro(FontSize, int);
  ///@}

  ///@{
  /// Size of one pixel in world units (the output spacing in x and y).
  /// Default 1; clamped to [MinimumPixelSize, max double].
  vtkSetClampMacro(PixelSize, double, MinimumPixelSize, VTK_DOUBLE_MAX);
  vtkGetMacro(PixelSize, double);
  ///@}

  ///@{
  /// Background pixels around the text's ink on every side. Default 24;
  /// clamped to [0, MaximumPadding].
  vtkSetClampMacro(Padding, int, 0, MaximumPadding);
  vtkGetMacro(Padding, int);
  ///@}

  ///@{
  /// Time units each word is shown when Text holds several words; must be a
  /// positive finite number then (an error otherwise, not clamped); ignored
  /// for a single word. Default 30.
  vtkSetMacro(WordDuration, double);
  vtkGetMacro(WordDuration, double);
  ///@}

  ///@{
  /// Fill the counters of letters with holes (A, B, O, ...) so that one
  /// bubble per letter can take the word (with a warning naming them).
  /// Default off: the glyphs as drawn, counters open, for a foam; a single
  /// bubble covers a counter (Bubble Seed On Target warns).
  vtkSetMacro(FillHoles, vtkTypeBool);
  vtkGetMacro(FillHoles, vtkTypeBool);
  vtkBooleanMacro(FillHoles, vtkTypeBool);
  ///@}

  ///@{
  /// Extrusion depth in pixels: 0 (default) makes today's 2D image; above
  /// 0 the text becomes a 3D target volume: the glyph mask repeated on
  /// Depth slices along z, with Padding background slices before and
  /// after, cubic voxels of PixelSize (the point array TargetMask and field
  /// data TargetVolume, as a 3D target's .vti; no Intensity). Clamped to
  /// [0, MaximumDepth]; the volume counts against MaximumPixels.
  vtkSetClampMacro(Depth, int, 0, MaximumDepth);
  vtkGetMacro(Depth, int);
  ///@}

  ///@{
  /// Images with more pixels than this are refused before rendering.
  /// Default 64 Mpixel, as Target Image Reader; at least 1.
  vtkSetClampMacro(MaximumPixels, vtkIdType, 1, VTK_ID_MAX);
  vtkGetMacro(MaximumPixels, vtkIdType);
  ///@}

  /// Number of words in Text (0 if it is empty or malformed).
  int GetNumberOfWords();

protected:
  vtkTextTargetSource();
  ~vtkTextTargetSource() override;

  int RequestInformation(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  char* Text = nullptr;
  char* FontFile = nullptr;
  int FontSize;
  double PixelSize;
  int Padding;
  int Depth{ 0 };
  double WordDuration;
  vtkTypeBool FillHoles;
  vtkIdType MaximumPixels;

private:
  vtkTextTargetSource(const vtkTextTargetSource&) = delete;
  void operator=(const vtkTextTargetSource&) = delete;

  /// z slices of the output: 1, or Depth + 2 Padding for an extruded text.
  int Slices() const;
  /// Checks FontSize, PixelSize and (for several words) WordDuration.
  bool CheckProperties(std::size_t words, std::string& error) const;
  /// Checks the properties and renders the words (cached while Text,
  /// FontFile, FontSize and FillHoles do not change); false with `error` set.
  bool Prepare(std::string& error);
  /// Empties the output and reports the message.
  void Fail(vtkInformationVector* outputVector, const std::string& message);

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
