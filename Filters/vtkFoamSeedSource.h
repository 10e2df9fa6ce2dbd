// BubbleFlow foam seed source.
/**
 * @class vtkFoamSeedSource
 * @brief A starting foam: bubbles sharing walls, from disks or filling a target.
 *
 * Without a Target: the union of the disks (Centers[k], Radii[k]) split into
 * bubbles by their power diagram (a point belongs to the disk k of smallest
 * |x - c_k|^2 - r_k^2): two overlapping disks make a double bubble, three a
 * triple bubble, a lattice a cluster, separate disks separate bubbles.
 * Bubble k is disk k. The defaults give an equal double bubble.
 *
 * Optional input (port 0, "Target"): a vtkImageData with a mask point array
 * (default TargetMask, > 0.5 inside: Target Image Reader, Text Target or
 * Image To Driver Field output; or a 3D volume: a .vti target, Surface To
 * Target Volume or its driver field). With it the source fills the mask with
 * NumberOfBubbles bubbles of a centroidal Voronoi tessellation (at most
 * LloydIterations of Lloyd's method), each with its pixels' area, so the
 * targets add up to the mask's area; Centers and Radii are then ignored. A
 * Target that changes in time is read at its first time. SeedScale < 1
 * shrinks that filled foam about the mask's area centroid while the
 * TargetArea values stay the full cells' areas: Bubble Flow's area ramp
 * then grows the foam back into the target, the driver field steering its
 * outer films.
 *
 * A 3D Target is filled the same way in 3D (FillVolumeWithFoam,
 * FoamSurfaceBuild.h): the Voronoi cells of the inside voxels, each part of
 * the target (26-connected) with at least one bubble, a part with a hole (a
 * torus, a chain link) going around it with at least three per hole
 * (more than NumberOfBubbles where the holes need them), each bubble's
 * TargetVolume its voxels' volume; the labels resampled at EdgeLength (0:
 * one voxel), their voxel topology repaired and extracted as films with a
 * shared sheet between two bubbles; SeedScale shrinks each part of the
 * target about its own centroid (a word's letters stay on themselves).
 * Output as for balls (below). Voxels must be cubes.
 *
 * TargetAreas (optional, one per disk; 0 = keep) override the bubbles'
 * target areas, which are otherwise their initial areas (disks only).
 *
 * Output (OutputMode): Films (default), one polyline per film with shared
 * junction points, cell array Regions (2 components: bubble on the left and
 * on the right of the polyline, -1 outside), point array JunctionDegree,
 * field data TargetArea per bubble: what Bubble Flow reads as a network. Or
 * Bubbles: one closed polyline per bubble (shared walls repeated), cell
 * arrays BubbleId, Area, TargetArea. Units: world units, z = 0. EdgeLength 0
 * (default) spaces vertices 0.75 pixel of the Target apart (0.75 world units
 * without one, finer on disks too small for 32 points), as Bubble Seed does.
 * Under MPI only piece 0 holds the foam.
 *
 * @sa vtkBubbleSeedSource, vtkBubbleFlowFilter
 */
#ifndef vtkFoamSeedSource_h
#define vtkFoamSeedSource_h

#include "BubbleFlowFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"

#include <vector>

class BUBBLEFLOWFILTERS_EXPORT vtkFoamSeedSource : public vtkPolyDataAlgorithm
{
public:
  static vtkFoamSeedSource* New();
  vtkTypeMacro(vtkFoamSeedSource, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum OutputModes
  {
    FILMS = 0,
    BUBBLES = 1
  };

  ///@{
  /// DIMENSION_AUTOMATIC (0, default) and DIMENSION_2D: a 2D foam of disks
  /// (or filling a 2D Target). DIMENSION_3D, without a Target: a 3D foam,
  /// the union of the balls (Centers, Radii) split by their power diagram
  /// (two overlapping balls: two spherical caps and a flat disk wall on the
  /// radical plane; three a triple bubble; four in a tetrahedron the
  /// tetrahedral cluster), meshed at EdgeLength (0: the smallest radius /
  /// 8), TargetAreas read as target volumes. Output then: triangles, Films
  /// (each once, cell Regions: the normal points from the first region into
  /// the second) or Bubbles (one closed surface per bubble, cell BubbleId),
  /// point JunctionDegree, field TargetVolume and Volume per bubble; what
  /// Bubble Flow runs as a 3D foam. A 3D Target (a volume with more than
  /// one slice) is filled by a 3D foam with Automatic or 3; a 3D Target
  /// with 2, or a 2D Target with 3, is an error.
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
  /// Disk or ball centres (x, y, z), world units, one per bubble; z is
  /// ignored by 2D foams. Default (100, 128, 0), (156, 128, 0).
  void AddCenter(double x, double y, double z);
  /// A centre in z = 0.
  void AddCenter(double x, double y) { this->AddCenter(x, y, 0.0); }
  void RemoveAllCenters();
  int GetNumberOfCenters() const { return static_cast<int>(this->Centers.size() / 3); }
  ///@}

  ///@{
  /// Disk radii (world units, > 0), one per centre. Default 40, 40.
  void AddRadius(double r);
  void RemoveAllRadii();
  int GetNumberOfRadii() const { return static_cast<int>(this->Radii.size()); }
  ///@}

  ///@{
  /// Optional target area per disk (world units squared; 0 keeps the
  /// bubble's own area). Default none.
  void AddTargetArea(double a);
  void RemoveAllTargetAreas();
  ///@}

  ///@{
  /// Bubbles filling a connected Target (at least one per separate part of
  /// the mask, at most one per inside pixel). Default 12.
  vtkSetMacro(NumberOfBubbles, int);
  vtkGetMacro(NumberOfBubbles, int);
  ///@}

  ///@{
  /// Distance between neighbouring vertices along a film, world units; 0
  /// (default) for automatic. Negative values are an error. With SeedScale
  /// < 1 this is the spacing of the shrunk foam.
  vtkSetMacro(EdgeLength, double);
  vtkGetMacro(EdgeLength, double);
  ///@}

  ///@{
  /// Lloyd iterations of the Voronoi fill (0: the deterministic starting sites). Default 50.
  vtkSetMacro(LloydIterations, int);
  vtkGetMacro(LloydIterations, int);
  ///@}

  ///@{
  /// With a Target: the filled foam is shrunk about the mask's area centroid
  /// by this factor, in (0, 1]; the TargetArea values stay the unshrunk
  /// cells' areas, so the flow grows the foam into the target. Default 1
  /// (the foam fills the target). Ignored without a Target; values outside
  /// (0, 1] are an error.
  vtkSetMacro(SeedScale, double);
  vtkGetMacro(SeedScale, double);
  ///@}

  ///@{
  /// FILMS (default) or BUBBLES.
  vtkSetClampMacro(OutputMode, int, FILMS, BUBBLES);
  vtkGetMacro(OutputMode, int);
  void SetOutputModeToFilms() { this->SetOutputMode(FILMS); }
  void SetOutputModeToBubbles() { this->SetOutputMode(BUBBLES); }
  ///@}

  /// Edge length used by the last execution.
  vtkGetMacro(UsedEdgeLength, double);

protected:
  vtkFoamSeedSource();
  ~vtkFoamSeedSource() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  std::vector<double> Centers{ 100.0, 128.0, 0.0, 156.0, 128.0, 0.0 };
  int Dimension = DIMENSION_AUTOMATIC;
  std::vector<double> Radii{ 40.0, 40.0 };
  std::vector<double> TargetAreas;
  int NumberOfBubbles = 12;
  double EdgeLength = 0.0;
  int LloydIterations = 50;
  double SeedScale = 1.0;
  int OutputMode = FILMS;
  double UsedEdgeLength = 0.0;
  bool TargetIsTemporal = false;
  double TargetStartTime = 0.0;

private:
  vtkFoamSeedSource(const vtkFoamSeedSource&) = delete;
  void operator=(const vtkFoamSeedSource&) = delete;
};

#endif
