set(classes
  vtkBubbleFlowFilter
  vtkBubbleSeedSource
  vtkImageToDriverField
)

vtk_module_add_module(BubbleFlow::Filters
  CLASSES ${classes})
vtk_module_link(BubbleFlow::Filters PRIVATE BubbleFlow::FiltersCore)
