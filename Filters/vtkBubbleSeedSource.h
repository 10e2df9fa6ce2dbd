// BubbleFlow seed source.
/**
 * @class vtkBubbleSeedSource
 * @brief The starting bubbles: closed counter-clockwise loops in z = 0.
 *
 * Output: vtkPolyData with one polygon per bubble, counter-clockwise so its
 * signed area is positive, and the cell array TargetArea (world units
 * squared: the area that bubble is meant to reach). Without a Target (or
 * with PlaceOnTarget off): one circle of Resolution points and Radius (world
 * units) about Center (z ignored), TargetArea its own area.
 *
 * Optional input (port 0, "Target"): a vtkImageData with a mask point array
 * (default TargetMask, > 0.5 inside), e.g. the reader's or the driver field's
 * output. With it and PlaceOnTarget on (default), Center and Radius are
 * ignored and the seed is placed from the target, by SeedShape:
 *  - TARGET_INSET (default): the target's outline pulled InsetDepth pixels
 *    inward (the level set of the inside distance, Filters/Core/InsetSeed.h),
 *    shallower where the shape is thinner than twice that; the loop already
 *    has the target's branches, so a comb, a spiral band or a hand is reached
 *    by a small growth instead of a circle that wrinkles;
 *  - CIRCLE: a circle at the target's centroid when that lies inside the
 *    shape, otherwise at the inside point farthest from the outline, radius
 *    sqrt(area / pi) limited to the room there (Filters/Core/SeedPlacement.h).
 * With OneBubblePerComponent on (default) a target of several 8-connected
 * parts (a word) gives one loop per part, left to right, each placed on its
 * part alone with TargetArea its part's pixel area (parts under 1 % of the
 * largest are specks and are skipped, with a warning); off, one loop for the
 * largest part gets the whole target's area. A Target that changes in time
 * (a moving target, a series) is read at its first time, where the
 * animation starts; the seed itself publishes no time. A part with holes
 * (a ring, an O with its counter open) cannot be one bubble: the loop
 * covers the holes and a warning says so and names the way to keep them,
 * Foam Seed On Target with SeedScale 0.9 (METHOD.md section 9).
 *
 * Resolution 0 (default) picks one point per 0.75 pixel of the target along
 * each loop (per 0.75 world units without a target), at least 32; a
 * Resolution N > 0 gives every loop N points. Under MPI only piece 0 holds
 * the loops; other pieces are empty, so a parallel pipeline simulates the
 * bubbles once.
 *
 * @sa vtkBubbleFlowFilter
 */
#ifndef vtkBubbleSeedSource_h
#define vtkBubbleSeedSource_h

#include "BubbleFlowFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"

#include <array>
#include <vector>

class vtkImageData;
class vtkPolyData;
namespace bubbleflow
{
struct MaskComponent;
}

class BUBBLEFLOWFILTERS_EXPORT vtkBubbleSeedSource : public vtkPolyDataAlgorithm
{
public:
  static vtkBubbleSeedSource* New();
  vtkTypeMacro(vtkBubbleSeedSource, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// DIMENSION_AUTOMATIC (0, default): 3 with a 3D Target (a volume, more
  /// than one point along z) and PlaceOnTarget on, else 2; so a user who
  /// connects a 3D target gets a 3D bubble without setting anything.
  /// 2: loops in z = 0, as described above. 3: a 3D bubble, a
  /// geodesic icosphere of Radius about Center (z used) whose triangles make
  /// about Resolution edges per great circle (0: 96), for Bubble Flow's 3D
  /// flow. With a 3D Target (a volume with a mask point array, e.g. a .vti
  /// TargetMask, Surface To Target Volume or the 3D Image To Driver Field
  /// output) and PlaceOnTarget on, Center and Radius are ignored
  /// (Filters/Core/SeedPlacement3D.h): each 26-connected part of the target
  /// (with OneBubblePerComponent; parts under 1 % of the largest are skipped
  /// with a warning; off: the largest part only, with the whole volume) gets
  /// a sphere at its inside voxel farthest from the target's surface (the
  /// exact signed distance of Filters/Core/DriverField3D.h), of radius half
  /// that distance (at most the radius of a sphere of the part's volume),
  /// with Resolution 0 edges of about one voxel; the cell array TargetVolume
  /// holds each sphere's part volume, which Bubble Flow grows it to over
  /// AreaRampTime. A 2D Target with Dimension 3, or a 3D Target with
  /// Dimension 2, is an error (1 is an error too).
  enum DimensionType
  {
    DIMENSION_AUTOMATIC = 0,
    DIMENSION_2D = 2,
    DIMENSION_3D = 3
  };
  vtkSetClampMacro(Dimension, int, DIMENSION_AUTOMATIC, DIMENSION_3D);
  vtkGetMacro(Dimension, int);
  ///@}

  ///@{
  /// Centre of the circle, world units (z is ignored in 2D). Default (128, 128, 0).
  vtkSetVector3Macro(Center, double);
  vtkGetVector3Macro(Center, double);
  ///@}

  ///@{
  /// Radius, world units, > 0. Default 40.
  vtkSetClampMacro(Radius, double, 1e-12, VTK_DOUBLE_MAX);
  vtkGetMacro(Radius, double);
  ///@}

  ///@{
  /// Number of points on each loop: >= 3, or 0 (default) for automatic.
  vtkSetClampMacro(Resolution, int, 0, 100000000);
  vtkGetMacro(Resolution, int);
  ///@}

  ///@{
  /// With a Target connected, place and size the circle from it. Default on.
  vtkSetMacro(PlaceOnTarget, vtkTypeBool);
  vtkGetMacro(PlaceOnTarget, vtkTypeBool);
  vtkBooleanMacro(PlaceOnTarget, vtkTypeBool);
  ///@}

  enum SeedShapeType
  {
    CIRCLE = 0,      ///< a circle at the deepest or central inside point
    TARGET_INSET = 1 ///< the target's outline pulled InsetDepth pixels inward (default)
  };

  ///@{
  /// How the seed is shaped on a Target (SeedShapeType). Default TARGET_INSET.
  vtkSetClampMacro(SeedShape, int, CIRCLE, TARGET_INSET);
  vtkGetMacro(SeedShape, int);
  ///@}

  ///@{
  /// Depth of the TARGET_INSET loop below the target's outline, in pixels of
  /// the target (>= 0; halved where the shape is thinner than twice it).
  /// Default 2.
  vtkSetClampMacro(InsetDepth, double, 0.0, 1e6);
  vtkGetMacro(InsetDepth, double);
  ///@}

  ///@{
  /// A Target of several connected parts gives one bubble per part. Default on.
  vtkSetMacro(OneBubblePerComponent, vtkTypeBool);
  vtkGetMacro(OneBubblePerComponent, vtkTypeBool);
  vtkBooleanMacro(OneBubblePerComponent, vtkTypeBool);
  ///@}

  ///@{
  /// The centre and radius actually used by the last execution: for CIRCLE
  /// the (first) circle's; for TARGET_INSET the first loop's area centroid
  /// and its equivalent radius sqrt(area / pi).
  vtkGetVector3Macro(PlacedCenter, double);
  vtkGetMacro(PlacedRadius, double);
  ///@}

protected:
  vtkBubbleSeedSource();
  ~vtkBubbleSeedSource() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  /// One starting bubble: a circle (Radius > 0) or a loop of Points.
  struct SeedLoop
  {
    double Center[2] = { 0.0, 0.0 };
    double Radius = 0.0;
    std::vector<std::array<double, 2>> Points;
    double TargetArea = 0.0;
  };
  /// The bubbles placed on the target; false after reporting an error.
  bool PlaceOnTargetImage(vtkImageData* target, vtkInformationVector** inputVector, std::vector<SeedLoop>& seeds);
  /// The bubble of one connected part (`pixel`: the target's pixel size).
  bool SeedOnPart(const bubbleflow::MaskComponent& part, double pixel, SeedLoop& seed);
  /// One warning when parts have holes: a bubble cannot keep them open.
  void WarnAboutHoles(const std::vector<bubbleflow::MaskComponent>& parts);

  /// The Dimension 3 seed: an icosphere; false after reporting an error.
  bool MakeSphere(vtkImageData* target, vtkInformationVector** inputVector, vtkPolyData* output);
  struct SeedSphere
  {
    std::array<double, 3> Center{};
    double Radius = 0.0;
    double TargetVolume = 0.0; ///< 0: no target
    double VoxelSize = 0.0;    ///< the 3D Target's spacing (0: no target)
  };
  /// The Dimension 3 seeds on a 3D Target (one per part with
  /// OneBubblePerComponent); false after reporting an error.
  bool PlaceSpheresOnTarget(
    vtkImageData* target, vtkInformationVector** inputVector, std::vector<SeedSphere>& spheres);

  int Dimension = DIMENSION_AUTOMATIC;
  double Center[3] = { 128.0, 128.0, 0.0 };
  double Radius = 40.0;
  int Resolution = 0;
  vtkTypeBool PlaceOnTarget = 1;
  int SeedShape = TARGET_INSET;
  double InsetDepth = 2.0;
  vtkTypeBool OneBubblePerComponent = 1;
  /// A Target that changes in time is read at its first time.
  bool TargetIsTemporal = false;
  double TargetStartTime = 0.0;
  double PlacedCenter[3] = { 0.0, 0.0, 0.0 };
  double PlacedRadius = 0.0;

private:
  vtkBubbleSeedSource(const vtkBubbleSeedSource&) = delete;
  void operator=(const vtkBubbleSeedSource&) = delete;
};

#endif
