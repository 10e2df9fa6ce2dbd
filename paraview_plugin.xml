<?xml version="1.0"?>
<!--
  BubbleFlow: every proxy of the plugin. Proxy labels become pvpython names
  (label="Bubble Flow" gives BubbleFlow(...)). Lengths are world units (the
  target image's PixelSize per pixel), times are simulation time units.
-->
<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <!-- ============================================================ -->
    <SourceProxy name="TargetImageReader" class="vtkTargetImageReader" label="Target Image Reader">
      <Documentation short_help="Reads a target shape image (PNG, JPEG, BMP, TIFF, PGM, PBM)."
                     long_help="Reads the picture of the shape a bubble should take.">
        Reads a target image with OpenCV into vtkImageData: one point per pixel,
        z = 0, origin (0,0,0), spacing PixelSize, y up so the picture is upright.
        Point arrays: TargetMask (unsigned char, 1 inside the shape) and
        Intensity (float luminance in [0,1]). Field data TargetArea is the
        shape's area (inside pixels times pixel area). The shape is the dark
        part on a light background unless InvertMask is on; transparent
        pixels are background; 16-bit images are scaled; colour images use
        luminance. Files over MaximumPixels are refused before decoding.
      </Documentation>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1" animateable="0" panel_visibility="never">
        <FileListDomain name="files"/>
        <Documentation>The target image file.</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="PixelSize" command="SetPixelSize" number_of_elements="1" default_values="1.0">
        <DoubleRangeDomain name="range" min="1e-9"/>
        <Documentation>Size of one pixel in world units (output spacing). Default 1: world units are pixels.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Threshold" command="SetThreshold" number_of_elements="1" default_values="0.5">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Intensity in [0,1] below which a pixel belongs to the shape (above it with InvertMask).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="InvertMask" command="SetInvertMask" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Off: the shape is dark on a light background. On: the shape is light on a dark background.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="MaximumPixels" command="SetMaximumPixels" number_of_elements="1" default_values="67108864" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1"/>
        <Documentation>Images with more pixels than this (default 64 Mpixel) are refused before decoding, protecting the session's memory.</Documentation>
      </IdTypeVectorProperty>
      <Hints>
        <ReaderFactory extensions="png jpg jpeg bmp tif tiff pgm pbm" file_description="BubbleFlow Target Image"/>
      </Hints>
    </SourceProxy>

    <!-- ============================================================ -->
    <SourceProxy name="BubbleSeed" class="vtkBubbleSeedSource" label="Bubble Seed">
      <Documentation short_help="One circular bubble: a closed counter-clockwise loop."
                     long_help="Creates the starting bubble for Bubble Flow.">
        One closed circular loop (a polygon), counter-clockwise, z = 0, with
        Resolution points at Center with Radius (world units).
      </Documentation>
      <DoubleVectorProperty name="Center" command="SetCenter" number_of_elements="3" default_values="128 128 0">
        <DoubleRangeDomain name="range"/>
        <Documentation>Centre of the circle, world units (z is ignored: the bubble lies in z = 0).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Radius" command="SetRadius" number_of_elements="1" default_values="40">
        <DoubleRangeDomain name="range" min="1e-6"/>
        <Documentation>Radius of the circle, world units (&gt; 0).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Resolution" command="SetResolution" number_of_elements="1" default_values="256">
        <IntRangeDomain name="range" min="3" max="1000000"/>
        <Documentation>Number of points on the circle (at least 3).</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="BubbleFlow"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>

  <ProxyGroup name="filters">
    <!-- ============================================================ -->
    <SourceProxy name="ImageToDriverField" class="vtkImageToDriverField" label="Image To Driver Field">
      <Documentation short_help="Turns a target mask into the blurred outline band that drives a bubble."
                     long_help="Computes the driver field of a target shape.">
        Input: vtkImageData with a mask point array (a value above 0.5 is inside).
        Output: the same geometry with point arrays DriverField (the band of
        width BandWidth along the outline, blurred with a Gaussian of standard
        deviation BlurSigma, maximum 1), DriverGradient (its gradient per world
        unit, z = 0), SignedDistance (distance to the outline in world units,
        negative inside), the mask passed through, and field data TargetArea.
        The whole image is requested, so any number of MPI ranks give the same field.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1"/>
        <Documentation>A target image, typically from Target Image Reader.</Documentation>
      </InputProperty>
      <StringVectorProperty name="MaskArray" command="SetInputArrayToProcess" number_of_elements="5" element_types="0 0 0 0 2" default_values="0 0 0 0 TargetMask" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>Point array holding the target mask; a value above 0.5 is inside the shape. Default TargetMask.</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="BandWidth" command="SetBandWidth" number_of_elements="1" default_values="4.0">
        <DoubleRangeDomain name="range" min="1e-6" max="1000"/>
        <Documentation>Full width of the band along the target outline, world units (pixels at PixelSize 1). Default 4.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="BlurSigma" command="SetBlurSigma" number_of_elements="1" default_values="3.0">
        <DoubleRangeDomain name="range" min="1e-6" max="1000"/>
        <Documentation>Standard deviation of the Gaussian blur of the band, world units. Larger captures from farther away but rounds corners by about 0.7 x BlurSigma. Default 3.</Documentation>
      </DoubleVectorProperty>
      <Hints>
        <ShowInMenu category="BubbleFlow"/>
      </Hints>
    </SourceProxy>

    <!-- BUBBLEFLOW_FLOW_PROXY -->

    <!-- BUBBLEFLOW_METRICS_PROXY -->
  </ProxyGroup>
</ServerManagerConfiguration>
