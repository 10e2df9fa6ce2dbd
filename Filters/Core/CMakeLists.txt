# VTK-free core: curve physics, driver field, shape metrics.
# Nothing here may include a VTK header (Testing/Unit/CoreIsVtkFree checks).
add_library(BubbleFlowCore STATIC
  BubbleRemesh.cxx
  BubbleSolver.cxx
  DriverField.cxx
  DriverFieldDistance.cxx
  DriverField3D.cxx
  DriverField3DBlur.cxx
  DriverFieldView.cxx
  FilmThickness.cxx
  FlowSimulation.cxx
  FoamContact.cxx
  FoamEquilibrium.cxx
  FoamGeometry.cxx
  FoamNetwork.cxx
  FoamPinch.cxx
  FoamRemesh.cxx
  FoamSolver.cxx
  FoamSurface.cxx
  FoamSurfaceLabels.cxx
  FoamSurfaceBalls.cxx
  FoamSurfaceBallLabels.cxx
  FoamSurfaceLabelRepair.cxx
  FoamSurfaceFill.cxx
  FoamSurfaceContact.cxx
  FoamSurfaceVoxels.cxx
  FoamSurfaceFromSurfaces.cxx
  FoamSurfaceRemesh.cxx
  FoamSurfaceRelax.cxx
  FoamSurfaceCoarsen.cxx
  FoamSurfaceFilm.cxx
  FoamSurfaceSolver.cxx
  FoamSurfaceTension.cxx
  FoamTopology.cxx
  FoamFill.cxx
  FoamLabels.cxx
  FoamSeed.cxx
  InsetSeed.cxx
  KeyframedSurfaceDrive.cxx
  LoopChecks.cxx
  MaskTopology.cxx
  MovedImage.cxx
  RigidMotion.cxx
  RigidMotion3D.cxx
  SeedPlacement.cxx
  SeedPlacement3D.cxx
  SurfaceChecks.cxx
  SurfaceMesh.cxx
  SurfaceRegionDrive.cxx
  SurfaceRemesh.cxx
  SurfaceSolver.cxx
  SurfaceSolverFilm.cxx
  SurfaceVoxels.cxx
  ShapeMetrics.cxx
  ShapeMetrics3D.cxx
  TargetField.cxx
  TextMask.cxx
  ThinFilmOptics.cxx)
add_library(BubbleFlow::FiltersCore ALIAS BubbleFlowCore)
target_include_directories(BubbleFlowCore PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
# Eigen 3.4 (header-only): the sparse area system of foams (FoamSolver.cxx).
target_include_directories(BubbleFlowCore SYSTEM PRIVATE /usr/include/eigen3)
target_link_libraries(BubbleFlowCore PUBLIC opencv_core opencv_imgproc)
target_compile_options(BubbleFlowCore PRIVATE -Wall -Wextra)
# The 3D surface solver's per-vertex loops use both cores where OpenMP exists
# (PRIVATE: consumers only link the runtime, their compile flags stay as they are).
find_package(OpenMP)
if (OpenMP_CXX_FOUND)
  target_link_libraries(BubbleFlowCore PRIVATE OpenMP::OpenMP_CXX)
endif ()
