set(classes
  vtkTargetImageReader
  vtkTargetMeshReader)

vtk_module_add_module(BubbleFlow::Readers
  CLASSES ${classes})
vtk_module_link(BubbleFlow::Readers PRIVATE BubbleFlow::ReadersCore)
