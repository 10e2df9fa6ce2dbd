<?xml version="1.0"?>
<!--
  BubbleFlow: every proxy of the plugin. Proxy labels become pvpython names
  (label="Bubble Flow" gives BubbleFlow(...)). Lengths are world units (the
  target image's PixelSize per pixel), times are simulation time units.
-->
<ServerManagerConfiguration>
  <ProxyGroup name="internal_sources">
    <!-- ============================================================ -->
    <!-- The Target Image Reader proper: one file. The "sources" proxy
         TargetImageReader below wraps it in ParaView's file-series reader,
         as ParaView wraps its own readers (readers_ioxml.xml). -->
    <SourceProxy name="TargetImageReaderCore" class="vtkTargetImageReader" label="Target Image Reader Core">
      <Documentation short_help="Reads one target shape image (the reader inside Target Image Reader).">
        Reads one target image; Target Image Reader sets its FileName to the
        file of the requested time step.
      </Documentation>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1" animateable="0" panel_visibility="never">
        <FileListDomain name="files"/>
        <Documentation>The target image file: PNG, JPEG, BMP, TIFF (first page), PGM, PPM or PBM, recognised by content. An all-white image gives an empty mask (TargetArea 0).</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="PixelSize" command="SetPixelSize" number_of_elements="1" default_values="1.0">
        <DoubleRangeDomain name="range" min="1e-9"/>
        <Documentation>Size of one pixel in world units (the output spacing in x and y), greater than 0 (at least 1e-9). Default 1: world units are pixels.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Threshold" command="SetThreshold" number_of_elements="1" default_values="0.5">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Intensity (luminance, dimensionless, range [0,1]) below which a pixel belongs to the shape; with InvertMask, at or above which. Default 0.5.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="InvertMask" command="SetInvertMask" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Off (default): the shape is dark on a light background. On: the shape is light on a dark background. Transparent pixels are background either way.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="MaximumPixels" command="SetMaximumPixels" number_of_elements="1" default_values="67108864" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1"/>
        <Documentation>Largest accepted image, in pixels (width times height), at least 1; default 67108864 (64 Mpixel); for an image stack, the whole volume (width times height times slices). Larger images are refused from their header before decoding, protecting the session's memory; downscale the image or raise this if the machine has the memory.</Documentation>
      </IdTypeVectorProperty>
      <StringVectorProperty name="FileNames" command="AddFileName" clean_command="RemoveAllFileNames" repeat_command="1" number_of_elements="1" animateable="0" panel_visibility="never">
        <Documentation>The slices of an image stack (linked to Target Image Reader's FileName list); read only with ReadAsImageStack on.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="ReadAsImageStack" command="SetReadAsImageStack" number_of_elements="1" default_values="0" panel_visibility="never">
        <BooleanDomain name="bool"/>
        <Documentation>On: read FileNames as the slices of one volume (linked to Target Image Reader's ReadAsImageStack).</Documentation>
      </IntVectorProperty>
    </SourceProxy>
  </ProxyGroup>

  <ProxyGroup name="sources">
    <!-- ============================================================ -->
    <SourceProxy name="TargetImageReader" class="vtkImageFileSeriesReader" si_class="vtkSIMetaReaderProxy" file_name_method="SetFileName" label="Target Image Reader">
      <Documentation short_help="Reads a target shape image (PNG, JPEG, BMP, TIFF, PGM, PPM, PBM), or a series of them in time."
                     long_help="Reads the picture of the shape a bubble should take; a series of pictures gives a target that changes in time.">
        Reads a target image with OpenCV into vtkImageData: one point per pixel,
        z = 0, origin (0,0,0), spacing PixelSize, y up so the picture is upright.
        Point arrays: TargetMask (unsigned char, 1 inside the shape, the active
        scalars) and Intensity (float luminance in [0,1]). Field data
        TargetArea is the shape's area in world units squared (inside pixels
        times PixelSize squared). The shape is the dark part on a light
        background unless InvertMask is on; pixels with alpha below 0.5 are
        background; 16-bit images are scaled to [0,1], not truncated; colour
        images use Rec. 601 luminance (0.299 R + 0.587 G + 0.114 B). The
        format is recognised by the file's content, not its extension; only
        the first page of a multi-page TIFF is read. Files over MaximumPixels
        are refused from their header, before decoding. Every rank of a
        parallel run reads the whole image. File series, as ParaView's own
        readers: a list of files (numbered files are grouped in the Open
        dialog) gives one time step per file at times 0, 1, 2, ...; a
        NAME.png.series JSON file ({"file-series-version": "1.0", "files":
        [{"name": "a.png", "time": 0}, ...]}, names relative to it) gives
        its own times. A request between two times gets the file at or before
        it. A single file publishes no time. The images of a series must share
        their size: a file of another size than the first is an error naming
        both. ReadAsImageStack (as ParaView's own image readers): the list
        of files (numbered files grouped in the Open dialog) is read as the
        slices of one 3D volume instead of time steps, slice k at
        z = k x PixelSize (cubic voxels), with field data TargetVolume (inside
        voxels times PixelSize cubed) instead of TargetArea and no time
        steps; the volume goes to Image To Driver Field as a 3D target.
      </Documentation>
      <SubProxy>
        <Proxy name="Reader" proxygroup="internal_sources" proxyname="TargetImageReaderCore"/>
        <ExposedProperties>
          <Property name="PixelSize"/>
          <Property name="Threshold"/>
          <Property name="InvertMask"/>
          <Property name="MaximumPixels"/>
        </ExposedProperties>
        <LinkProperties>
          <Property name="FileNames" with_property="FileName"/>
          <Property name="ReadAsImageStack" with_property="ReadAsImageStack"/>
        </LinkProperties>
      </SubProxy>
      <IntVectorProperty name="ReadAsImageStack" command="SetReadAsImageStack" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Off (default): a list of files is a series in time, one time step per file. On: the files, in the order given, are the slices of one 3D volume (slice k at z = k x PixelSize, cubic voxels), with no time steps and field data TargetVolume (world units cubed) instead of TargetArea. All slices must have the first one's size (an error names both files and sizes otherwise) and MaximumPixels caps the whole volume. A NAME.png.series file is a time series and is refused here: open the slice images themselves. One file gives its 2D image either way.</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="FileNameInfo" command="GetCurrentFileName" information_only="1">
        <SimpleStringInformationHelper/>
        <Documentation>The file read for the current time step.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="FileName" command="AddFileName" clean_command="RemoveAllFileNames" repeat_command="1" number_of_elements="1" information_property="FileNameInfo" animateable="0" panel_visibility="never">
        <FileListDomain name="files"/>
        <Documentation>The target image file (PNG, JPEG, BMP, TIFF first page, PGM, PPM or PBM, recognised by content), or several: a list of files is a series, one time step per file at times 0, 1, 2, ...; a NAME.png.series JSON file gives explicit times. The images of a series must share their size. An all-white image gives an empty mask (TargetArea 0).</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="TimestepValues" information_only="1" repeatable="1">
        <TimeStepsInformationHelper/>
        <Documentation>One time per file of a series (0, 1, 2, ... for a list, the file's time from a .series file); empty for a single file.</Documentation>
      </DoubleVectorProperty>
      <Hints>
        <ReaderFactory extensions="png jpg jpeg bmp tif tiff pgm ppm pbm png.series jpg.series jpeg.series bmp.series tif.series tiff.series pgm.series ppm.series pbm.series" file_description="BubbleFlow Target Image"/>
      </Hints>
    </SourceProxy>

    <!-- ============================================================ -->
    <SourceProxy name="TargetMeshReader" class="vtkTargetMeshReader" label="Target Mesh Reader">
      <Documentation short_help="Reads a closed surface mesh (STL, OBJ, PLY) as a 3D target, checking the file first."
                     long_help="Reads the closed surface a 3D bubble should take, after checking that the file is a sound mesh.">
        Reads an STL (binary or ASCII), OBJ or PLY (ASCII or binary) surface
        mesh into triangles (polygons split into triangles, exactly coincident
        points merged, no point or cell arrays), for Surface To Target Volume.
        The format is recognised by the file's content. Before any VTK reader
        sees the file it is checked: a binary STL's size must match the
        triangle count in its header, a PLY's header, list types and counts
        must match the bytes or lines that follow and its face indices its
        vertices, an OBJ must be text with face indices within its vertices.
        A truncated, garbage or oversized file (over MaximumTriangles) gives
        an error naming the file, what is wrong and what to do, and an empty
        output, instead of crashing the session.
      </Documentation>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1" animateable="0" panel_visibility="never">
        <FileListDomain name="files"/>
        <Documentation>The mesh file: STL (binary or ASCII), OBJ or PLY, recognised by content. It should be a closed surface (Surface To Target Volume refuses an open one).</Documentation>
      </StringVectorProperty>
      <IdTypeVectorProperty name="MaximumTriangles" command="SetMaximumTriangles" number_of_elements="1" default_values="16777216" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1"/>
        <Documentation>Largest accepted mesh, in triangles (a polygon of n vertices counts n - 2) and in vertices, at least 1; default 16777216 (2^24). Larger meshes are refused before they are read, protecting the session's memory; simplify the mesh (Decimate) or raise this if the machine has the memory.</Documentation>
      </IdTypeVectorProperty>
      <StringVectorProperty name="FileCheckMessage" command="GetFileCheckMessage" information_only="1">
        <SimpleStringInformationHelper/>
        <Documentation>Why the last file could not be read (empty after a good read).</Documentation>
      </StringVectorProperty>
      <Hints>
        <ReaderFactory extensions="stl obj ply" file_description="BubbleFlow Target Mesh"/>
      </Hints>
    </SourceProxy>

    <!-- ============================================================ -->
    <SourceProxy name="BubbleSeed" class="vtkBubbleSeedSource" label="Bubble Seed">
      <Documentation short_help="A starting bubble placed by hand: a circle (2D) or a sphere (3D) of Radius about Center."
                     long_help="Creates one starting bubble for Bubble Flow where you put it: a circle or a sphere of Radius about Center.">
        One closed counter-clockwise loop (2D, in z = 0) or one closed
        triangle surface (3D, a geodesic icosphere), of Radius about Center,
        with the cell array TargetArea (2D) or TargetVolume (3D): the bubble
        keeps its own size. This source takes no input, so it never reads a
        target: to place and size the seed from a target image or volume
        (one bubble per part, the outline inset), select the target and use
        Filters &gt; BubbleFlow &gt; Bubble Seed On Target instead. In
        pvpython, BubbleSeed(Center=..., Radius=...) gives the circle asked
        for whatever the active source is.
      </Documentation>
      <IntVectorProperty name="Dimension" command="SetDimension" number_of_elements="1" default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="2" text="2D"/>
          <Entry value="3" text="3D"/>
        </EnumerationDomain>
        <Documentation>2D (default): a circle in z = 0 (z of Center ignored), Resolution points. 3D: a sphere, a geodesic icosphere with about Resolution triangle edges along each great circle (0: 96, about 3200 points), about Center (z used); Bubble Flow then runs the 3D flow.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Center" command="SetCenter" number_of_elements="3" default_values="128 128 0">
        <DoubleRangeDomain name="range"/>
        <Documentation>Centre of the circle or sphere, world units (in 2D z is ignored: the bubble lies in z = 0). Default (128, 128, 0).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Radius" command="SetRadius" number_of_elements="1" default_values="40">
        <DoubleRangeDomain name="range" min="1e-6"/>
        <Documentation>Radius of the circle or sphere, world units (&gt; 0; zero, negative or NaN is an error). Default 40.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Resolution" command="SetResolution" number_of_elements="1" default_values="0">
        <IntRangeDomain name="range" min="0" max="10000000"/>
        <Documentation>2D: number of points on the circle (at least 3), or 0 (default) for one point per 0.75 world units (at least 32). 3D: triangle edges along a great circle, 0 for 96. The flow remeshes to the resulting edge length unless its EdgeLength is set.</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="BubbleFlow"/>
      </Hints>
    </SourceProxy>

    <!-- ============================================================ -->
    <SourceProxy name="FoamSeed" class="vtkFoamSeedSource" label="Foam Seed">
      <Documentation short_help="A starting foam placed by hand: overlapping disks split into bubbles that share walls."
                     long_help="Creates several bubbles with shared walls and junctions for Bubble Flow: the power diagram of a union of disks.">
        The union of the disks (Centers, Radii) split into bubbles by their
        power diagram (a point belongs to the disk k of smallest
        |x - c_k|^2 - r_k^2). Two overlapping disks make a double bubble (two
        outer arcs and one straight wall between two junctions), three a
        triple bubble, a lattice a cluster; separate disks are separate
        bubbles. Bubble k is disk k. The defaults make an equal double bubble.
        This source takes no input: to fill a target with bubbles, select the
        target and use Filters &gt; BubbleFlow &gt; Foam Seed On Target. Output
        Films (default, what Bubble Flow reads as a network): one polyline
        per film with shared junction points, cell array Regions (bubble on
        the left and on the right of the polyline, -1 outside), point array
        JunctionDegree, field data TargetArea. Output Bubbles: one closed
        polyline per bubble (shared walls repeated) with cell arrays
        BubbleId, Area and TargetArea. Colour by Regions or BubbleId.
        With Dimension 3 the disks are balls: their union split by the power
        diagram into a 3D foam of triangle films (two overlapping balls: two
        spherical caps and a flat disk wall; three a triple bubble; four in a
        tetrahedron the tetrahedral cluster), meshed at EdgeLength; Films
        output each triangle once with the cell array Regions (the normal
        points from the first region into the second), Bubbles one closed
        surface per bubble with BubbleId; point array JunctionDegree (3 on a
        Plateau border), field data TargetVolume and Volume. Bubble Flow runs
        it as a 3D foam.
      </Documentation>
      <IntVectorProperty name="Dimension" command="SetDimension" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Automatic"/>
          <Entry value="2" text="2D"/>
          <Entry value="3" text="3D"/>
        </EnumerationDomain>
        <Documentation>Automatic (default) and 2D: disks in the plane z = 0 (the z of Centers is ignored), a 2D foam of polylines. 3D: balls (z used), a 3D foam of triangle films meeting along Plateau borders; TargetAreas are then target volumes and EdgeLength 0 means the smallest radius / 8.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Centers" command="AddCenter" clean_command="RemoveAllCenters" repeat_command="1" number_of_elements_per_command="3" number_of_elements="6" default_values="100 128 0 156 128 0">
        <Documentation>Disk or ball centres (x, y, z), world units, one triple per bubble (z is ignored in 2D). Default (100, 128, 0) and (156, 128, 0). Two identical centres are an error.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Radii" command="AddRadius" clean_command="RemoveAllRadii" repeat_command="1" number_of_elements_per_command="1" number_of_elements="2" default_values="40 40">
        <Documentation>Disk radii, world units, one per centre, each greater than 0 (a different count, or a zero, negative or NaN radius, is an error). Disks that overlap share a straight wall on their radical axis. A disk lying inside another's power cell (a small disk inside a bigger one) would give no bubble and is an error: move it out, enlarge it or remove it. Default 40 and 40.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="TargetAreas" command="AddTargetArea" clean_command="RemoveAllTargetAreas" repeat_command="1" number_of_elements_per_command="1" number_of_elements="0">
        <Documentation>Optional target area for each disk's bubble, world units squared (with Dimension 3: target volume, world units cubed): none (default: every bubble keeps its initial area or volume), or one value per disk, where 0 keeps that bubble's own; negative values are an error. Bubble Flow holds each bubble at its target.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="EdgeLength" command="SetEdgeLength" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Distance between neighbouring vertices along the films, world units, or 0 (default) for automatic: 0.75 world units, finer on disks too small for 32 points. Negative values are an error.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="OutputMode" command="SetOutputMode" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Films"/>
          <Entry value="1" text="Bubbles"/>
        </EnumerationDomain>
        <Documentation>Films (default): the network, one polyline per film with shared junctions and the Regions cell array; the input Bubble Flow needs to keep the walls shared. Bubbles: one closed polyline per bubble with BubbleId, Area and TargetArea, shared walls repeated (for viewing or for tools that take separate loops).</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="BubbleFlow"/>
      </Hints>
    </SourceProxy>

    <!-- ============================================================ -->
    <SourceProxy name="TextTargetSource" class="vtkTextTargetSource" label="Text Target">
      <Documentation short_help="A target image made of typed text; several words separated by | are shown one after another in time."
                     long_help="Renders text with FreeType into a target image with Target Image Reader's arrays.">
        Renders Text with VTK's FreeType tools (no display needed) in the font
        of FontFile at FontSize pixels to the em, thresholds the anti-aliased
        coverage at 0.5 and gives the same image as Target Image Reader, so
        Image To Driver Field and Bubble Seed take it unchanged: one point per
        pixel, z = 0, origin (0,0,0), spacing PixelSize, y up; point arrays
        TargetMask (unsigned char, 1 inside, the active scalars) and Intensity
        (float, 1 - coverage: TargetMask is exactly Intensity below 0.5); field
        data TargetArea (inside pixels times PixelSize squared), ComponentCount
        (connected parts of the mask; "Hi" has 3), HoleCount (holes the mask
        has), FilledHoleCount (holes filled) and Word (the word shown). The
        image is the text's ink plus Padding pixels on every side. The
        counters of A, B, O, ... stay open by default (FillHoles off): fill
        the word with Foam Seed On Target (SeedScale 0.9) to keep them; one
        bubble per letter (Bubble Seed On Target) cannot keep a hole, so turn
        FillHoles on for it. Several words separated by | ("S|O|N") are shown
        one after another, each for WordDuration time units: time steps 0,
        WordDuration, 2 x WordDuration, ..., every word centred in the same
        image so Bubble Flow can blend them. Every rank of a parallel run makes
        the whole image.
      </Documentation>
      <StringVectorProperty name="Text" command="SetText" number_of_elements="1" default_values="S">
        <Documentation>The text to show (UTF-8). One word, or several words separated by | shown one after another (white space around each word is dropped, spaces inside a word are kept). An empty text or an empty word (two | in a row) is an error. Default S.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="FontFile" command="SetFontFile" number_of_elements="1" default_values="/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf" animateable="0">
        <FileListDomain name="files"/>
        <Documentation>A TrueType (.ttf) or OpenType (.otf) font file. Default /usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf from the Debian package fonts-dejavu-core (the scripts install it). Empty: VTK's built-in Arial Bold. A file that does not exist or is not a scalable font is an error. Bold faces make thicker strokes, which a bubble takes more easily.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="FontSize" command="SetFontSize" number_of_elements="1" default_values="200">
        <IntRangeDomain name="range" min="1" max="10000"/>
        <Documentation>Font size in pixels: the em height (a capital letter is about 0.73 x FontSize tall in DejaVu Sans), from 1 to 10000; other values are an error. The area grows as FontSize squared. Default 200.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="PixelSize" command="SetPixelSize" number_of_elements="1" default_values="1.0">
        <DoubleRangeDomain name="range" min="1e-9"/>
        <Documentation>Size of one pixel in world units (the output spacing in x and y), greater than 0 (at least 1e-9). Default 1: world units are pixels.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Padding" command="SetPadding" number_of_elements="1" default_values="24">
        <IntRangeDomain name="range" min="0" max="100000"/>
        <Documentation>Background pixels around the text's ink on every side, 0 or more. Default 24: room for the driver field's band and blur around the outline.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="WordDuration" command="SetWordDuration" number_of_elements="1" default_values="30.0">
        <DoubleRangeDomain name="range" min="1e-9"/>
        <Documentation>Time units each word is shown when Text holds several words separated by |: word k is shown from k x WordDuration on (a request at time t shows the word at or before t; before 0 the first, after the end the last). Must be greater than 0 then; ignored for a single word. Default 30 (a bubble takes a letter in about 20 time units with Bubble Flow's defaults).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="FillHoles" command="SetFillHoles" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Fill the counters of letters with holes (A, B, D, O, P, Q, R, a, b, d, e, g, o, p, q, ...): they become inside (TargetArea counts them) and a warning names the letters. Turn it on for one bubble per letter (Bubble Seed On Target), which cannot keep a hole open and would cover it. Off (default): the glyphs as drawn, counters open, as a picture of the text read by Target Image Reader; a foam (Foam Seed On Target, SeedScale 0.9) keeps them open.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Depth" command="SetDepth" number_of_elements="1" default_values="0">
        <IntRangeDomain name="range" min="0" max="100000"/>
        <Documentation>Extrusion depth in pixels. 0 (default): the 2D image. Above 0: a 3D target volume of the extruded text, the glyphs on Depth slices along z between Padding empty slices, cubic voxels of PixelSize, with the point array TargetMask and field data TargetVolume as a 3D target (.vti); Image To Driver Field makes its 3D field and Foam Seed On Target fills it with connected 3D bubbles (a letter with a counter gets bubbles around it). The volume counts against MaximumPixels.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="MaximumPixels" command="SetMaximumPixels" number_of_elements="1" default_values="67108864" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1"/>
        <Documentation>Largest accepted image, in pixels (width times height), at least 1; default 67108864 (64 Mpixel), as Target Image Reader. A text that would make a larger image is refused before anything is rendered; lower FontSize or Padding, or raise this if the machine has the memory.</Documentation>
      </IdTypeVectorProperty>
      <DoubleVectorProperty name="TimestepValues" information_only="1" repeatable="1">
        <TimeStepsInformationHelper/>
        <Documentation>The start time of each word (0, WordDuration, 2 x WordDuration, ...); empty for a single word.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="TimeRange" information_only="1">
        <TimeRangeInformationHelper/>
        <Documentation>The words' time range; empty for a single word. The source's pipeline TIME_RANGE runs from 0 to the end of the last word's display (number of words x WordDuration, what Bubble Flow sees), but ParaView fills this property from the time steps, so it shows 0 to (number of words - 1) x WordDuration.</Documentation>
      </DoubleVectorProperty>
      <PropertyGroup label="Text">
        <Property name="Text"/>
        <Property name="FontFile"/>
        <Property name="FontSize"/>
      </PropertyGroup>
      <PropertyGroup label="Image">
        <Property name="PixelSize"/>
        <Property name="Padding"/>
        <Property name="Depth"/>
        <Property name="MaximumPixels"/>
      </PropertyGroup>
      <PropertyGroup label="Time">
        <Property name="WordDuration"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="BubbleFlow"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>

  <ProxyGroup name="filters">
    <!-- ============================================================ -->
    <SourceProxy name="BubbleSeedOnTarget" class="vtkBubbleSeedSource" label="Bubble Seed On Target">
      <Documentation short_help="The starting bubbles placed and sized on a target: its outline inset, one bubble per part."
                     long_help="Creates the starting bubbles for Bubble Flow from a target image or volume (its TargetMask).">
        Closed loops (polygons), counter-clockwise, z = 0, with the cell array
        TargetArea (the area each bubble is meant to reach), placed and sized
        on the Input: the Target Image Reader, Text Target, Target Motion or
        Image To Driver Field output (any image with a TargetMask point
        array). SeedShape decides the shape: Target Inset (default) is the
        target's outline pulled InsetDepth pixels inward, so the bubble
        starts with the target's branches (a comb, a spiral band, a hand)
        and only grows a little; Circle is a circle at the target's centroid
        (or, when that is outside the shape, the inside point farthest from
        the outline) of the target's area where that fits. With
        OneBubblePerComponent on (default), a target of several connected
        parts (a word) gets one bubble per part, left to right, each with its
        part's area. On a 3D target (a volume) Dimension Automatic makes one
        3D bubble per part, a sphere at its deepest inside voxel carrying the
        part's TargetVolume. A target that changes in time (Target Motion, a
        series) is read at its first time, where the animation starts.
        Resolution 0 picks one point per 0.75 pixel along each loop. For a
        circle placed by hand, use Sources &gt; BubbleFlow &gt; Bubble Seed.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <Documentation>The target: an image or volume with a TargetMask point array (&gt; 0.5 inside), e.g. Image To Driver Field's output. In pvpython the active source becomes the Input unless Input= says otherwise.</Documentation>
      </InputProperty>
      <IntVectorProperty name="SeedShape" command="SetSeedShape" number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Circle"/>
          <Entry value="1" text="Target Inset"/>
        </EnumerationDomain>
        <Documentation>How the seed is shaped on a Target. Target Inset (default): the target's outline pulled InsetDepth pixels inward (shallower where the shape is thinner than twice that), strictly inside the shape; elongated and branching shapes are reached without the circle's long growth. Circle: a circle at the target's centroid, or at the deepest inside point when the centroid is outside, of the target's area limited to the room there.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="InsetDepth" command="SetInsetDepth" number_of_elements="1" default_values="2">
        <DoubleRangeDomain name="range" min="0" max="50"/>
        <Documentation>Target Inset: depth of the seed loop below the target's outline, in pixels of the target (&gt;= 0). Default 2. It is halved (down to a quarter pixel) where the shape is thinner than twice the depth, so the seed stays one loop.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="OneBubblePerComponent" command="SetOneBubblePerComponent" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>With a Target of several connected parts (8-connected, e.g. the letters of a Text Target word): one bubble per part, left to right, each placed on its part with TargetArea its part's area; parts under 1 % of the largest are skipped with a warning. Off: one bubble on the largest part with the whole target's area. Default on.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Dimension" command="SetDimension" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Automatic"/>
          <Entry value="2" text="2D"/>
          <Entry value="3" text="3D"/>
        </EnumerationDomain>
        <Documentation>Automatic (default): 3D with a 3D Target (a volume: a .vti mask, an image stack, Surface To Target Volume or Image To Driver Field of one), else 2D. 2D: loops in z = 0 (a circle, or placed on the Target). 3D: a 3D bubble, a geodesic icosphere with about Resolution triangle edges along each great circle (0: 96, about 3200 points); on a 3D Target it sits at the inside voxel farthest from the target's surface with half that distance as radius and, with Resolution 0, edges of about one voxel and carries the target's volume in the cell array TargetVolume; Bubble Flow then runs the 3D flow and grows it to the target's volume. A 2D Target with 3D, or a 3D Target with 2D, is an error that says what to change.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Resolution" command="SetResolution" number_of_elements="1" default_values="0">
        <IntRangeDomain name="range" min="0" max="10000000"/>
        <Documentation>Number of points on each loop (at least 3), or 0 (default) for one point per 0.75 pixel of the target (0.75 world units without a target). The flow remeshes to the resulting edge length unless its EdgeLength is set.</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="BubbleFlow"/>
      </Hints>
    </SourceProxy>

    <!-- ============================================================ -->
    <SourceProxy name="FoamSeedOnTarget" class="vtkFoamSeedSource" label="Foam Seed On Target">
      <Documentation short_help="A starting foam filling a target: NumberOfBubbles bubbles sharing walls, optionally shrunk to grow back."
                     long_help="Fills a target with a centroidal Voronoi foam for Bubble Flow: bubbles with shared walls and junctions.">
        NumberOfBubbles bubbles filling the Input's TargetMask (Target Image
        Reader, Text Target or Image To Driver Field output), placed by a
        centroidal Voronoi tessellation (LloydIterations of Lloyd's method),
        each with its pixels' area, so the bubbles' TargetArea values add up
        to the target's area; SeedScale below 1 starts that foam shrunk
        about the target's centroid, to be grown back by Bubble Flow. Output
        Films (default, what Bubble Flow reads as a network): one polyline
        per film with shared junction points, cell array Regions, point
        array JunctionDegree, field data TargetArea. Output Bubbles: one
        closed polyline per bubble with BubbleId, Area and TargetArea. For
        disks placed by hand, use Sources &gt; BubbleFlow &gt; Foam Seed.
        A 3D target (a volume with TargetMask, Surface To Target Volume or
        its driver field) is filled in 3D the same way: NumberOfBubbles
        Voronoi cells of the inside voxels, each part of the target with at
        least one bubble and three around each of its holes, each bubble's
        TargetVolume its voxels' volume, SeedScale shrinking each part
        about its own centroid; the output is a 3D foam
        (triangles, Regions, JunctionDegree, TargetVolume) that Bubble Flow
        runs with its outer films steered by the 3D field. Voxels must be
        cubes.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <Documentation>The target: an image or a 3D volume with a TargetMask point array (&gt; 0.5 inside); a target that changes in time is read at its first time. In pvpython the active source becomes the Input unless Input= says otherwise.</Documentation>
      </InputProperty>
      <IntVectorProperty name="NumberOfBubbles" command="SetNumberOfBubbles" number_of_elements="1" default_values="12">
        <IntRangeDomain name="range" min="1" max="100000"/>
        <Documentation>Number of bubbles filling the Target, at least 1, at least one per separate part of the target (a word needs one per letter) and at most one per inside pixel; other values are an error. A part with holes (a ring, the counters of B, O, a, ...) gets at least 3 bubbles per hole, as one bubble cannot keep a hole open: where the holes need more than asked the foam has that many (a ring asked for 1 gets 3; the word BUBBLE asked for 12 gets 21). The rest go to the parts in proportion to their areas. More bubbles take thin and branching shapes better. Default 12.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="LloydIterations" command="SetLloydIterations" number_of_elements="1" default_values="50">
        <IntRangeDomain name="range" min="0" max="10000"/>
        <Documentation>Lloyd iterations placing the bubbles in the Target (each site moves to the centroid of its Voronoi cell; it stops early once no site moves more than 0.001 pixel): more gives rounder bubbles of more equal size, 0 keeps the deterministic starting sites. Default 50.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SeedScale" command="SetSeedScale" number_of_elements="1" default_values="1">
        <DoubleRangeDomain name="range" min="0.01" max="1"/>
        <Documentation>Start the filled foam smaller: it is shrunk about the Target's area centroid by this factor, in (0, 1] (other values are an error), while each bubble's TargetArea stays its full cell's area, so Bubble Flow's area ramp grows the foam back into the target and the driver field steers its outer films onto the outline. 1 (default): the foam fills the target from the start. 0.6 starts it at 60 % of the size (36 % of the area). The shrink is about the centroid, so a thin curved shape (a spiral band, an S) moves off itself: keep 0.9 or more for those; compact shapes (a star, a heart, a hand) grow back from 0.6. EdgeLength is the spacing of the shrunk foam.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="EdgeLength" command="SetEdgeLength" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Distance between neighbouring vertices along the films, world units, or 0 (default) for automatic: 0.75 pixel of the target, as Bubble Seed On Target. Negative values are an error.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="OutputMode" command="SetOutputMode" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Films"/>
          <Entry value="1" text="Bubbles"/>
        </EnumerationDomain>
        <Documentation>Films (default): the network, one polyline per film with shared junctions and the Regions cell array; the input Bubble Flow needs to keep the walls shared. Bubbles: one closed polyline per bubble with BubbleId, Area and TargetArea, shared walls repeated (for viewing or for tools that take separate loops).</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="BubbleFlow"/>
      </Hints>
    </SourceProxy>

    <!-- ============================================================ -->
    <SourceProxy name="ImageToDriverField" class="vtkImageToDriverField" label="Image To Driver Field">
      <Documentation short_help="Turns a target mask into the blurred outline band that drives a bubble."
                     long_help="Computes the driver field of a target shape.">
        Input: a vtkImageData with square pixels (cubic voxels) and a
        one-component mask point array (a value above Threshold, default 0.5,
        is inside, or at most Threshold with InvertMask; NaN is outside), so
        any scalar image or volume can be a target: a single slice is a 2D
        target, more slices a 3D volume.
        Output: the same geometry with point arrays DriverField (the band of
        full width BandWidth along the outline, blurred with a Gaussian of
        standard deviation BlurSigma, maximum 1; active scalars),
        DriverGradient (its gradient per world unit, z = 0; active vectors),
        SignedDistance (distance to the outline in world units, negative
        inside, zero half-way between inside and outside pixel centres), the
        mask passed through (and, when it is not a 0/1 TargetMask read at the
        default Threshold, the 0/1 TargetMask the field was made from, so
        Bubble Seed on this output sees the same inside), and field data TargetArea (inside pixels times
        pixel area, world units squared). With CoarseBlurSigma above 0 it
        also has DriverFieldCoarse and DriverGradientCoarse (the band under
        the wider blur, for Bubble Flow's BlurAnnealTime). An image with no
        outside pixel uses the image border as its outline. The whole image is always requested
        and the field computed on it, so any number of MPI ranks give the same
        values (each rank's output is cropped to its requested extent).
        3D volume (a .vti mask, a thresholded scalar, or Target Image Reader
        with ReadAsImageStack): the same arrays computed in 3D (exact
        Euclidean signed distance, band, Gaussian blur), DriverGradient has
        three components (d/dx, d/dy, d/dz), no coarse arrays (CoarseBlurSigma
        is 2D-only: a warning), and field data TargetVolume (inside voxels
        times voxel volume, world units cubed) replaces TargetArea, with
        TargetGenus, the number of handles of the target's surface (inside
        voxels 26-connected, outside 6-connected). A target with handles (a
        torus, genus above 0) gives a warning: a bubble that starts as a
        sphere cannot take it. A volume all inside has its surface along the
        volume's faces. Anisotropic voxels are refused (resample to cubic
        voxels with Resample To Image), and so is a volume over MaximumVoxels,
        before anything is allocated.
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
        <Documentation>A target image (one slice) or volume (several), typically from Target Image Reader or a .vti mask.</Documentation>
      </InputProperty>
      <StringVectorProperty name="MaskArray" command="SetInputArrayToProcess" number_of_elements="5" element_types="0 0 0 0 2" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>One-component point array holding the target mask, any numeric type; a value above Threshold is inside the shape (at most Threshold with InvertMask), anything else (NaN included) outside. Default TargetMask.</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="Threshold" command="SetThreshold" number_of_elements="1" default_values="0.5">
        <DoubleRangeDomain name="range"/>
        <Documentation>Mask values above this are inside the target (at most this with InvertMask). Default 0.5, for a 0/1 TargetMask; set it for any other scalar, e.g. a CT volume's Hounsfield units or a level set.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="InvertMask" command="SetInvertMask" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Off (default): values above Threshold are inside. On: values at most Threshold are inside (a dark shape in a bright volume). NaN is outside either way.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="BandWidth" command="SetBandWidth" number_of_elements="1" default_values="4.0">
        <DoubleRangeDomain name="range" min="1e-6" max="1000"/>
        <Documentation>Full width of the band along the target outline, world units (pixels at PixelSize 1), greater than 0. Default 4. A width under one pixel still keeps the pixels touching the outline; a band wider than the image makes the field flat (1 everywhere, no pull).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="BlurSigma" command="SetBlurSigma" number_of_elements="1" default_values="3.0">
        <DoubleRangeDomain name="range" min="1e-6" max="1000"/>
        <Documentation>Standard deviation of the Gaussian blur of the band, world units, greater than 0 and at most the image's larger side. Default 3. Larger captures a bubble from farther away (about 6 x BlurSigma) but rounds corners by about 0.7 x BlurSigma and fills notches narrower than about 2 x BlurSigma; the cost grows with it.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="CoarseBlurSigma" command="SetCoarseBlurSigma" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1000"/>
        <Documentation>Standard deviation of a second, wider Gaussian blur of the same band, world units, 0 or more and at most the image's larger side. Default 0: off. Above 0 the output also has DriverFieldCoarse (maximum 1) and DriverGradientCoarse, which Bubble Flow's BlurAnnealTime blends into the fine field for the Gradient and Log-gradient models: the wide blur captures the bubble from about 6 x CoarseBlurSigma, the fine one then sharpens the corners. Typically 3 to 5 x BlurSigma. 2D only: ignored with a warning on a 3D volume.</Documentation>
      </DoubleVectorProperty>
      <IdTypeVectorProperty name="MaximumVoxels" command="SetMaximumVoxels" number_of_elements="1" default_values="67108864" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1"/>
        <Documentation>Largest 3D volume accepted, in voxels (width x height x depth), at least 1; default 67108864 (2^26, as Target Image Reader's MaximumPixels). Larger volumes are refused before anything is allocated (the 3D field takes about 35 bytes per voxel at its peak); resample the volume (Resample To Image) or raise this if the machine has the memory. 2D images are not affected.</Documentation>
      </IdTypeVectorProperty>
      <PropertyGroup label="Field">
        <Property name="MaskArray"/>
        <Property name="Threshold"/>
        <Property name="InvertMask"/>
        <Property name="BandWidth"/>
        <Property name="BlurSigma"/>
        <Property name="CoarseBlurSigma"/>
        <Property name="MaximumVoxels"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="BubbleFlow"/>
      </Hints>
    </SourceProxy>

    <!-- ============================================================ -->
    <SourceProxy name="TargetMotion" class="vtkTargetMotion" label="Target Motion">
      <Documentation short_help="Moves a target along keyframed translation, rotation and scale: a target that moves in time."
                     long_help="Keyframed rigid motion with uniform scale of a target image or volume; the output is the moving target at the animation's time.">
        Input: a still target image with a TargetMask point array (Target Image
        Reader), or a 3D target volume (a .vti mask; turned about RotationAxis,
        moved by the x, y, z offsets, its mask moved as the coverage of 27
        samples per voxel, TargetVolume times scale cubed). Output at time t:
        the same lattice with the target moved
        to its pose at t. A point y of the still target goes to
        c + offset(t) + scale(t) R(angle(t)) (y - c): c is the Center (by
        default the target's area centroid), offset, angle (degrees,
        counter-clockwise) and scale are interpolated through the keyframes,
        Linear or Smooth (a C1 monotone cubic spline that eases into and out of
        its holds and never overshoots a keyframe); before the first and after
        the last keyframe the pose holds. TargetMask is moved as a bilinear
        coverage thresholded at 0.5; Intensity and other one-component arrays
        bilinearly. TargetArea is the still target's times scale squared. The
        pose (TargetMotionPose, TargetMotionVelocity, TargetMotionCenter) and
        the keyframes are stamped in the field data. A target moved beyond the
        image is clipped, with a warning. The pose is continuous: the proxy
        publishes a time range (the first to the last keyframe) and no time
        steps, so the animation plays Bubble Flow's frames and computes the
        target for each one. Connect Target Motion -> Image To Driver Field ->
        Bubble Flow (DriverField): Bubble Flow recognises the pose and computes
        the driver field once, then moves it rigidly, with the target's exact
        velocity for its feed-forward (and without the image border's
        clipping). Keyframe times must increase strictly; Offsets, Angles and
        Scales are each empty (no motion of that kind) or one entry per time.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <Documentation>The still target: a single-slice image with a TargetMask point array, typically Target Image Reader.</Documentation>
      </InputProperty>
      <DoubleVectorProperty name="KeyframeTimes" command="SetKeyframeTime" set_number_command="SetNumberOfKeyframeTimes" use_index="1" repeat_command="1" number_of_elements_per_command="1" number_of_elements="2" default_values="0 40">
        <Documentation>Times of the keyframes, simulation time units, strictly increasing. The pose holds before the first and after the last. Default 0 and 40 (with no offsets, angles or scales: no motion yet). KeyframeOffsets, KeyframeAngles and KeyframeScales each give one entry per time, or none. Bubble Flow's frames cover the keyframes (its CoverFieldTimeRange).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="KeyframeOffsets" command="SetKeyframeOffset" set_number_command="SetNumberOfKeyframeOffsets" use_index="1" repeat_command="1" number_of_elements_per_command="3" number_of_elements="0">
        <Documentation>Translation (x, y, z) of the target at each keyframe, world units (pixels at PixelSize 1): one triple per keyframe time, or none (default: no translation); z is ignored for a single-slice image. For example 0 0 0 and 20 0 0 with the default times move the target 20 px to the right over 40 time units.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="KeyframeAngles" command="SetKeyframeAngle" set_number_command="SetNumberOfKeyframeAngles" use_index="1" repeat_command="1" number_of_elements_per_command="1" number_of_elements="0">
        <Documentation>Rotation of the target about Center at each keyframe, degrees, counter-clockwise (360 is a full turn; values are interpolated as numbers, so 0 then 720 turns twice): one per keyframe time, or none (default: no rotation).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="KeyframeScales" command="SetKeyframeScale" set_number_command="SetNumberOfKeyframeScales" use_index="1" repeat_command="1" number_of_elements_per_command="1" number_of_elements="0">
        <Documentation>Uniform scale of the target about Center at each keyframe, greater than 0 (the target's area scales by its square): one per keyframe time, or none (default: scale 1).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Interpolation" command="SetInterpolation" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Linear"/>
          <Entry value="1" text="Smooth"/>
        </EnumerationDomain>
        <Documentation>How the pose moves between keyframes. Linear (default): constant speeds between keyframes, which change at each keyframe. Smooth: a C1 monotone cubic spline through the keyframes, easing into and out of the first and last one (no overshoot: a repeated keyframe value holds).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="CenterMode" command="SetCenterMode" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Target centroid"/>
          <Entry value="1" text="Custom"/>
        </EnumerationDomain>
        <Documentation>Centre of rotation and scale. Target centroid (default): the area centroid of the still target's mask. Custom: the Center property.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Center" command="SetCenter" number_of_elements="3" default_values="0 0 0">
        <DoubleRangeDomain name="range"/>
        <Documentation>Centre of rotation and scale with CenterMode Custom, world units (z is ignored for an image).</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="CenterMode" value="1"/>
        </Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="RotationAxis" command="SetRotationAxis" number_of_elements="3" default_values="0 0 1">
        <Documentation>The axis KeyframeAngles turn about (right-handed), through the centre; any finite nonzero length. Default 0 0 1: counter-clockwise in the XY plane. A single-slice image turns in its plane only (0 0 1 or 0 0 -1); a 3D target volume turns about any axis.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="TimestepValues" information_only="1" repeatable="1">
        <TimeStepsInformationHelper/>
        <Documentation>Empty: the pose is continuous, any time is valid (see TimeRange).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="TimeRange" information_only="1">
        <TimeRangeInformationHelper/>
        <Documentation>The first and the last keyframe time: the time keeper's animation covers them.</Documentation>
      </DoubleVectorProperty>
      <PropertyGroup label="Keyframes">
        <Property name="KeyframeTimes"/>
        <Property name="KeyframeOffsets"/>
        <Property name="KeyframeAngles"/>
        <Property name="KeyframeScales"/>
        <Property name="Interpolation"/>
      </PropertyGroup>
      <PropertyGroup label="Centre of rotation and scale">
        <Property name="CenterMode"/>
        <Property name="Center"/>
        <Property name="RotationAxis"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="BubbleFlow"/>
      </Hints>
    </SourceProxy>

    <!-- ============================================================ -->
    <SourceProxy name="BubbleFlow" class="vtkBubbleFlowFilter" label="Bubble Flow">
      <Documentation short_help="Simulates soap bubbles in time (2D loops, 2D foams, 3D surfaces), steered toward a target shape."
                     long_help="Advances soap bubbles by surface tension with exact area or volume, driven by a target's driver field.">
        Each closed loop of the input (polygons, or polylines whose last point
        repeats the first) is one bubble; several bubbles never cross, and
        where they press together they share a wall (a foam). A film network
        (polylines with a Regions cell array, e.g. from Foam Seed) is a foam
        whose films meet at 120 degree junctions, each bubble's area kept
        exactly. Triangles spread in z (Sphere, an STL, Bubble Seed in 3D) are
        3D bubbles: closed surfaces relaxing by surface tension with their
        volumes kept exactly (no DriverField in 3D). The optional DriverField input (the
        output of Image To Driver Field) steers the bubbles toward the target
        shape; without it they relax by surface tension alone. Frame k is at
        time k x StepsPerFrame x TimeStep: press Play to run the simulation.
        Output: one closed polyline per bubble with point arrays Velocity,
        Curvature and DrivingForce, cell arrays BubbleId, Area and TargetArea,
        and field data SimulationTime and StepCount. Vertices outside the
        driver field feel no driving force. A DriverField that changes in time
        (a file series, Text Target words, Target Motion) is read at each
        step's own time on the same time axis: fields with time steps are
        asked for at exactly those times (each file read once) and held or
        blended (TargetInterpolation); a time range without steps is sampled
        every FieldSampleInterval; Target Motion's pose is recognised and its
        field computed once and moved rigidly (in 3D too: a volume moved by
        Target Motion, or a series of volumes held or blended with ForceModel
        Region, drives single or separate 3D bubbles; scaled volumes and 3D
        foams on a moving target are not followed yet and are refused). The bubble's area follows the
        field's TargetArea, every change reached smoothly over AreaRampTime.
        TargetVelocityFeedForward keeps the bubble up with a moving target. By
        default the frames cover the field's time range (CoverFieldTimeRange).
      </Documentation>
      <InputProperty name="Input" port_index="0" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Documentation>The starting bubbles: closed loops in the z = 0 plane, for example from Bubble Seed.</Documentation>
      </InputProperty>
      <InputProperty name="DriverField" port_index="1" command="SetInputConnection" panel_widget="input_selector">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <Hints>
          <Optional/>
        </Hints>
        <Documentation>Optional: the output of Image To Driver Field for the target shape, still or changing in time (from a file series, Text Target or Target Motion).</Documentation>
      </InputProperty>

      <DoubleVectorProperty name="SurfaceTension" command="SetSurfaceTension" number_of_elements="1" default_values="0.5">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>Surface tension sigma (length^3/time^2 at unit line density), &gt;= 0. Pulls the bubble round; larger values round the target's corners more. Default 0.5.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Attenuation" command="SetAttenuation" number_of_elements="1" default_values="4.0">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>Momentum attenuation gamma in 1/time, &gt;= 0: velocities decay as exp(-gamma t). 0 keeps the film oscillating; about 2 x sqrt(DrivingStrength) (critical damping) stops the up-and-down jitter near the target fastest. Default 4.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Equilibrate" command="SetEquilibrate" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Bring a free foam to rest instead of simulating its motion: for a foam (a film network such as Foam Seed's, or several loops) with no DriverField. Without a field the default Attenuation (4, the drive's critical damping) over-damps a free foam's slow shape modes about a hundredfold: an unequal double bubble is still visibly off 120 degrees after thousands of steps. With Equilibrate on, each step is one iteration of a minimisation of the film length at fixed areas (its own pseudo time step, sized to the bubbles, and momentum; TimeStep and Attenuation do not set the motion), so within a few tens of steps, the first frames, every junction meets at 120 degrees and every film is a circular arc of curvature (pressure difference) / SurfaceTension, each area exact. Once the shape stops changing and the areas have ramped to their targets (AreaRampTime), later frames repeat the rest state; the time still advances by TimeStep per step. Ignored, with a warning, with a DriverField and for a single bubble or 3D surfaces. Default off (the physical flow).</Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="ForceModel" command="SetForceModel" number_of_elements="1" default_values="3">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Gradient (source paper)"/>
          <Entry value="1" text="Log-gradient (Fattal)"/>
          <Entry value="2" text="Signed distance (Shi and Yu)"/>
          <Entry value="3" text="Region"/>
        </EnumerationDomain>
        <Documentation>How the target steers the bubble. Gradient: DrivingStrength x grad(DriverField), the source paper's force (rounds corners, can stall in concavities). Log-gradient: Fattal's grad(DriverField)/(DriverField+eps), stronger far away. Signed distance: -DrivingStrength x phi x grad(phi) toward the outline. Region (default): pushes the curve outward where it lies inside the target and inward where outside, proportional to the signed distance near the outline; keeps corners and fills concavities.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="DrivingStrength" command="SetDrivingStrength" number_of_elements="1" default_values="4.0">
        <DoubleRangeDomain name="range" min="0" max="1000"/>
        <Documentation>Strength of the driving force, &gt;= 0. For Region and Signed distance a stiffness in 1/time^2 (the bubble settles in about 3/sqrt(DrivingStrength) time units; larger holds sharper corners against SurfaceTension); for the gradient models an acceleration scale in length^2/time^2. Default 4.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="RegionWidth" command="SetRegionWidth" number_of_elements="1" default_values="4.0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="1e-6" max="10000"/>
        <Documentation>Region model: distance from the outline, world units, over which the force grows linearly before it saturates at DrivingStrength x RegionWidth. Default 4.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="NormalForceOnly" command="SetNormalForceOnly" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Keep only the component of the driving force normal to the curve (the tangential part does not change the shape and bunches vertices). Default on.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="AreaMode" command="SetAreaMode" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Target"/>
          <Entry value="1" text="Input"/>
        </EnumerationDomain>
        <Documentation>The area each bubble keeps exactly. Target: the driver field's TargetArea (the shape's area), reached by a smooth ramp over AreaRampTime. Input: each bubble's own starting area. Without a driver field the input area is kept.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="AreaRampTime" command="SetAreaRampTime" number_of_elements="1" default_values="20.0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="10000"/>
        <Documentation>Time units over which a bubble's area moves smoothly from its start value to its target. 0 jumps at once. Default 20: the seed starts inside the shape and needs time to grow into thin parts.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="BlurAnnealTime" command="SetBlurAnnealTime" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="10000"/>
        <Documentation>Coarse-to-fine anneal of the band blur for the Gradient and Log-gradient models, time units, 0 or more. The driving field moves from the driver field's coarse blur (set CoarseBlurSigma on Image To Driver Field) to its fine blur along a smoothstep over this time, fine only afterwards: wide capture range first, sharp corners last. 0 (default) is off; without the coarse arrays a warning is given and the fine field is used. Region and Signed distance ignore it.</Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="TimeStep" command="SetTimeStep" number_of_elements="1" default_values="0.1">
        <DoubleRangeDomain name="range" min="1e-9" max="10"/>
        <Documentation>Time step in time units, &gt; 0. Tension is treated semi-implicitly, so any value is stable against the tension; keep TimeStep x sqrt(DrivingStrength) below about 0.5 for an accurate drive. Default 0.1.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="StepsPerFrame" command="SetStepsPerFrame" number_of_elements="1" default_values="10">
        <IntRangeDomain name="range" min="1" max="100000"/>
        <Documentation>Time steps between output frames, &gt;= 1. Default 10.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfFrames" command="SetNumberOfFrames" number_of_elements="1" default_values="60">
        <IntRangeDomain name="range" min="0" max="1000000"/>
        <Documentation>Number of frames after the initial one; the animation runs from 0 to NumberOfFrames x StepsPerFrame x TimeStep. Default 60.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TimestepValues" information_only="1" repeatable="1">
        <TimeStepsInformationHelper/>
        <Documentation>The simulation times of the output frames.</Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="TargetInterpolation" command="SetTargetInterpolation" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Hold"/>
          <Entry value="1" text="Linear"/>
        </EnumerationDomain>
        <Documentation>How a DriverField that changes in time is read between its times. Hold (default): the latest field at or before the step's time (a file series holds each image until the next). Linear: the two bracketing fields blended; blended signed distances morph one shape into the next, and TargetArea is blended too. Linear also gives the target's velocity for TargetVelocityFeedForward. A field moved by Target Motion is exact at every step either way.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="TargetVelocityFeedForward" command="SetTargetVelocityFeedForward" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Damp the bubble's velocity relative to a moving target's own velocity instead of to rest, so a bubble keeps up with its target: without it the bubble lags Attenuation x speed / DrivingStrength behind (1 px at 1 px per time unit with the defaults). The velocity is exact for Target Motion; for other temporal fields with TargetInterpolation Linear it is measured from the field's change in time (the normal velocity of its signed distance); held fields have none. No effect on a still target. Default on (the paper preset turns it off).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="UseTargetMotionPose" command="SetUseTargetMotionPose" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>When the DriverField carries Target Motion's pose (its TargetMotion field data), compute the field once, at the motion's first keyframe, and move it rigidly at every step (exact, nothing recomputed, not clipped by the image border). Off: the field is read like any other temporal field, recomputed at FieldSampleInterval. Default on.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="FieldSampleInterval" command="SetFieldSampleInterval" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="10000"/>
        <Documentation>For a DriverField that publishes a time range but no time steps (and no Target Motion pose): time units between two fields asked of it, 0 or more; each one re-runs the field's pipeline (the driver field computation). 0 (default) asks once per frame (StepsPerFrame x TimeStep); TimeStep asks every step, far slower. Fields between samples follow TargetInterpolation.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="CoverFieldTimeRange" command="SetCoverFieldTimeRange" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>With a DriverField that changes in time, make the frames reach at least its last time: the number of frames becomes the larger of NumberOfFrames and the field's end time divided by StepsPerFrame x TimeStep (rounded up). Off: exactly NumberOfFrames. Default on.</Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="EdgeLength" command="SetEdgeLength" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="10000"/>
        <Documentation>Target edge length of the curve in world units: every step edges longer than 1.5x are split and shorter than 0.5x collapsed. 0 (default) uses the mean edge length of the input loops. Smaller resolves sharper corners at a higher cost.</Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="CurvatureRefinement" command="SetCurvatureRefinement" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1000"/>
        <Documentation>Extra resolution where the curve bends, dimensionless, &gt;= 0: edges aim at EdgeLength / (1 + CurvatureRefinement x EdgeLength x curvature), at least EdgeLength / 8. 0 (default) keeps edges uniform, which already resolves pixel-sharp corners at the default EdgeLength.</Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="OutputMode" command="SetOutputMode" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Bubbles"/>
          <Entry value="1" text="Films"/>
        </EnumerationDomain>
        <Documentation>How 2D bubbles are written. Bubbles (default): one closed polyline per bubble, walls shared by two bubbles repeated in both, cell arrays BubbleId, Area and TargetArea (color by BubbleId to tell bubbles apart). Films: one polyline per film of the foam, junction points shared, cell array Regions (the bubble on the left and on the right of each film, -1 outside) and point array JunctionDegree (films meeting at a point: 3 at a triple junction, 2 inside a film); this is also the form Bubble Flow reads back as a foam. 3D foams (an input with a two-component cell array Regions, from Foam Seed with Dimension 3) the same way in triangles: Bubbles, one closed surface per bubble with its shared films repeated and the cell array BubbleId; Films, each triangle once with the cell array Regions (the normal points from the first region into the second) and the point array JunctionDegree (1 inside a film, 3 on a Plateau border, 6 where four borders meet), the form read back as a 3D foam; both with field data Volume, TargetVolume and Pressure per bubble. Separate 3D bubbles are always triangle surfaces.</Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="SimulateFilm" command="SetSimulateFilm" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Carry a soap film's thickness on 3D bubbles and 3D foams (on a foam one thickness per point, shared by the three films of a Plateau border, the liquid kept per cluster of touching bubbles): each point holds liquid, so where the film stretches it thins; with Gravity it drains downhill, the total liquid (field data LiquidVolume) conserved exactly and no film thinner than a 10 nm black film. Output point arrays FilmThickness (nm) and FilmColor, the film's interference colour (color by FilmColor with Map Scalars off to see a soap film). An input with a FilmThickness point array, such as a previous run's output, continues that film. The shape does not feel the film. Default on (carried without gravity it costs 3 to 6 % of a step; draining about 60 % more); 2D bubbles ignore it.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="InitialThickness" command="SetInitialThickness" number_of_elements="1" default_values="500">
        <DoubleRangeDomain name="range" min="1" max="100000"/>
        <Documentation>Film thickness at the start, nm, &gt; 0. Default 500 (second-order colours); 100 to 1500 nm show interference colours, thicker films wash out to white, below about 30 nm a film is black.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="InitialThicknessGradient" command="SetInitialThicknessGradient" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <Documentation>Change of the starting thickness per world unit of height, nm, measured from each bubble's mid-height (up is against Gravity, +z without gravity): negative for a film that starts thicker at the bottom, as one that has already drained. Never below 10 nm. Default 0.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Gravity" command="SetGravity" number_of_elements="3" default_values="0 0 0">
        <Documentation>Gravity for the film's drainage, world units per time^2. Default 0 0 0 (no drainage: no length scale fits every scene). For a bubble some tens of units across try 0 0 -0.05: the top thins through the colours to black while the bottom thickens.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="DrainageRate" command="SetDrainageRate" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1000000"/>
        <Documentation>How fast the film drains: a 1 um film slides DrainageRate x (gravity along the film) world units per time unit, a thinner one as the square of its thickness (lubrication). 0 or more; default 1.</Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="FilmDiffusion" command="SetFilmDiffusion" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1e12"/>
        <Documentation>How fast the film's thickness evens out along it, world units^2 per time, 0 or more: a diffusion standing in for the Marangoni flow with which a real film draws liquid into where it is stretched thin. On a sphere of radius R a thickness pattern of degree l fades as exp(-FilmDiffusion l (l+1) t / R^2); about 0.05 R^2 evens a bubble out over tens of time units. Default 0 (none).</Documentation>
      </DoubleVectorProperty>

      <PropertyGroup label="Physics">
        <Property name="SurfaceTension"/>
        <Property name="Attenuation"/>
        <Property name="Equilibrate"/>
      </PropertyGroup>
      <PropertyGroup label="Soap film (3D)">
        <Property name="SimulateFilm"/>
        <Property name="InitialThickness"/>
        <Property name="InitialThicknessGradient"/>
        <Property name="Gravity"/>
        <Property name="DrainageRate"/>
        <Property name="FilmDiffusion"/>
      </PropertyGroup>
      <PropertyGroup label="Output">
        <Property name="OutputMode"/>
      </PropertyGroup>
      <PropertyGroup label="Control">
        <Property name="ForceModel"/>
        <Property name="DrivingStrength"/>
        <Property name="RegionWidth"/>
        <Property name="NormalForceOnly"/>
        <Property name="AreaMode"/>
        <Property name="AreaRampTime"/>
        <Property name="BlurAnnealTime"/>
      </PropertyGroup>
      <PropertyGroup label="Time">
        <Property name="TimeStep"/>
        <Property name="StepsPerFrame"/>
        <Property name="NumberOfFrames"/>
        <Property name="CoverFieldTimeRange"/>
      </PropertyGroup>
      <PropertyGroup label="Moving target">
        <Property name="TargetInterpolation"/>
        <Property name="TargetVelocityFeedForward"/>
        <Property name="UseTargetMotionPose"/>
        <Property name="FieldSampleInterval"/>
      </PropertyGroup>
      <PropertyGroup label="Remeshing">
        <Property name="EdgeLength"/>
        <Property name="CurvatureRefinement"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="BubbleFlow"/>
      </Hints>
    </SourceProxy>

    <!-- ============================================================ -->
    <SourceProxy name="SurfaceToTargetVolume" class="vtkSurfaceToTargetVolume" label="Surface To Target Volume">
      <Documentation short_help="Turns a closed triangle mesh (STL, OBJ, PLY) into a 3D target mask."
                     long_help="Voxelises the inside of a closed surface mesh as a 3D target volume.">
        Input: a closed triangle surface (polygons and strips are triangulated,
        exactly coincident points merged, as an STL needs). Output: an image
        with cubic voxels around the mesh's bounds and the unsigned char point
        array TargetMask (1 where the voxel centre is inside the mesh, by an
        exact winding-number test; active scalars), ready for Image To Driver
        Field and Bubble Seed; field data TargetGenus (0 for a sphere-like
        shape, 1 for a torus) and MeshVolume. An open mesh (holes: the number
        of boundary edges is reported; close them with Fill Holes), a
        non-manifold one, flipped triangles or a volume over MaximumVoxels are
        refused with a message. The whole mesh is used on every MPI rank.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Documentation>A closed triangle surface, e.g. an STL, OBJ or PLY file or a Sphere source.</Documentation>
      </InputProperty>
      <DoubleVectorProperty name="Spacing" command="SetSpacing" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1e30"/>
        <Documentation>Voxel size in world units. 0 (default): chosen from Dimensions.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Dimensions" command="SetDimensions" number_of_elements="1" default_values="96">
        <IntRangeDomain name="range" min="3" max="1024"/>
        <Documentation>Voxels along the largest side of the volume, padding included, when Spacing is 0. Default 96. The other sides get as many voxels as the mesh's extent needs at the same voxel size.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Padding" command="SetPadding" number_of_elements="1" default_values="4">
        <IntRangeDomain name="range" min="0" max="256"/>
        <Documentation>Voxels of empty room around the mesh's bounds on every side. Default 4 (the driver field's band and blur need some room outside the target).</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="MaximumVoxels" command="SetMaximumVoxels" number_of_elements="1" default_values="67108864" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1"/>
        <Documentation>Largest accepted number of voxels (default 2^26 = 67108864), checked before anything is allocated; a finer volume is refused with a message.</Documentation>
      </IdTypeVectorProperty>
      <PropertyGroup label="Volume">
        <Property name="Spacing"/>
        <Property name="Dimensions"/>
        <Property name="Padding"/>
        <Property name="MaximumVoxels"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="BubbleFlow"/>
      </Hints>
    </SourceProxy>

    <!-- ============================================================ -->
    <SourceProxy name="BubbleShapeMetrics" class="vtkBubbleShapeMetrics" label="Bubble Shape Metrics">
      <Documentation short_help="Measures how well a bubble matches its target shape: one table row."
                     long_help="Compares bubble loops with a target mask: overlap, distances, area and corner gaps.">
        Input: the bubble (closed loops in z = 0: polygons or polylines, e.g.
        the output of Bubble Flow). Target: a 2D image with a mask point
        array (a value above 0.5 is inside), e.g. Target Image Reader or
        Image To Driver Field. Output: a table with one row: IoU
        (intersection over union of the bubble interior and the mask, by
        pixel centres), HausdorffDistance and MeanDistance (symmetric, between
        the bubble curve and the target outline, in pixels), AreaError
        (|A - A_target| / A_target), MaxCornerGap (largest distance from a
        convex target corner to the curve, pixels), CornerCount (convex target
        corners) and SimulationTime when the bubble carries it. Apply it to
        Bubble Flow and play the animation to follow convergence; Plot Data
        Over Time charts the metrics against time. In 3D (a closed bubble
        surface against a target volume with cubic voxels) the same columns
        are in voxels, with VolumeError in place of AreaError and the corners
        being the target's convex edge and corner voxels; a 2D bubble with a
        3D target, or the reverse, is refused with a message.
      </Documentation>
      <InputProperty name="Input" port_index="0" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Documentation>The bubble: closed loops in the z = 0 plane, for example the output of Bubble Flow.</Documentation>
      </InputProperty>
      <InputProperty name="Target" port_index="1" command="SetInputConnection" panel_widget="input_selector">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1"/>
        <Documentation>The target: a 2D image with a mask point array, for example Target Image Reader or Image To Driver Field.</Documentation>
      </InputProperty>
      <DoubleVectorProperty name="CornerAngle" command="SetCornerAngle" number_of_elements="1" default_values="45.0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="1" max="179"/>
        <Documentation>Degrees the target outline must turn within about 4 pixels on either side of a point for it to count as a corner (CornerCount, MaxCornerGap). Default 45: round parts with a radius above about 5 pixels are not corners.</Documentation>
      </DoubleVectorProperty>
      <Hints>
        <ShowInMenu category="BubbleFlow"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
