<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <SourceProxy name="SparseGridSource" class="vtkSparseGridSource" label="Sparse Grid Source">
      <Documentation short_help="A built-in scene as a level-n sparse grid."
        long_help="A built-in analytic scene on [-1, 1]^3 as a regular sparse grid of level n (finest mesh 2^-n; SG++ regular(n), Tasmanian depth n-1), or, with Adaptive, that grid refined where its surpluses are large. The output is a sparse grid image: an image whose extent is the equivalent full grid and which carries the sparse grid in field data. It is never expanded.">
        Scenes: marschner-lobb (fM, alpha), galaxy (seed, blobs), orbital (scale), step-sphere
        (radius), hdr (decades), point-source (width; a Gaussian only an adaptive grid resolves).
        The whole grid is produced on every rank.
      </Documentation>
      <IntVectorProperty name="Scene" command="SetScene" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="marschner-lobb"/>
          <Entry value="1" text="galaxy"/>
          <Entry value="2" text="orbital"/>
          <Entry value="3" text="step-sphere"/>
          <Entry value="4" text="hdr"/>
          <Entry value="5" text="point-source"/>
        </EnumerationDomain>
        <Documentation>Which built-in scene.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Level" command="SetLevel" number_of_elements="1" default_values="8">
        <IntRangeDomain name="range" min="1" max="30"/>
        <Documentation>Sparse grid level n: finest mesh width 2^-n of the box.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Boundary" command="SetBoundary" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Add boundary hats (level 0): the scenes do not vanish on the box.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Frequency" command="SetFrequency" number_of_elements="1" default_values="6">
        <Documentation>marschner-lobb: the frequency fM.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Alpha" command="SetAlpha" number_of_elements="1" default_values="0.25">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>marschner-lobb: alpha.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Seed" command="SetSeed" number_of_elements="1" default_values="1">
        <Documentation>galaxy: random seed.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfBlobs" command="SetNumberOfBlobs" number_of_elements="1" default_values="64">
        <IntRangeDomain name="range" min="1" max="100000"/>
        <Documentation>galaxy: number of anisotropic Gaussians.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="OrbitalScale" command="SetOrbitalScale" number_of_elements="1" default_values="20">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>orbital: half the box width in Bohr radii.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Radius" command="SetRadius" number_of_elements="1" default_values="0.6">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>step-sphere: radius.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Decades" command="SetDecades" number_of_elements="1" default_values="6">
        <DoubleRangeDomain name="range" min="0" max="300"/>
        <Documentation>hdr: values span 10^-Decades .. 10^Decades.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Width" command="SetWidth" number_of_elements="1" default_values="0.001">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>point-source: the Gaussian's standard deviation.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Adaptive" command="SetAdaptive" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Refine the level-n grid round after round (surplus refinement, as SG++ does) until no surplus exceeds the Refinement Threshold or the next round would pass the Maximum Number Of Points: an adaptive grid.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="RefinementThreshold" command="SetRefinementThreshold" number_of_elements="1" default_values="0.001">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Adaptive: hats whose surplus exceeds this (in the scene's units) get children.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Adaptive" value="1"/>
        </Hints>
      </DoubleVectorProperty>
      <IdTypeVectorProperty name="MaximumNumberOfPoints" command="SetMaximumNumberOfPoints" number_of_elements="1" default_values="200000">
        <IntRangeDomain name="range" min="1"/>
        <Documentation>Adaptive: the most points the refined grid may have.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Adaptive" value="1"/>
        </Hints>
      </IdTypeVectorProperty>
      <Hints>
        <!-- Shown as a volume straight from the coefficients, never as the 2^n-cell image. -->
        <Representation view="RenderView" type="SparseGridImageRepresentation"/>
        <RepresentationType view="RenderView" type="Sparse Grid Volume"/>
      </Hints>
    </SourceProxy>

    <SourceProxy name="SparseGridReader" class="vtkSparseGridReader" label="Sparse Grid Reader">
      <Documentation short_help="Reads a .sgrid sparse grid file."
        long_help="Reads a .sgrid file (docs/FORMAT.md) into a sparse grid image on every rank. Malformed files fail with an error naming the defect.">
      </Documentation>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1" animateable="0"
        panel_visibility="never">
        <FileListDomain name="files"/>
        <Documentation>The .sgrid file.</Documentation>
      </StringVectorProperty>
      <Hints>
        <ReaderFactory extensions="sgrid" file_description="Sparse Grid Files"/>
        <Representation view="RenderView" type="SparseGridImageRepresentation"/>
        <RepresentationType view="RenderView" type="Sparse Grid Volume"/>
      </Hints>
    </SourceProxy>

    <SourceProxy name="SGppReader" class="vtkSGppReader" label="SGpp Grid Reader">
      <Documentation short_help="Reads an SG++ grid and its surpluses."
        long_help="Reads what SG++ writes with Grid.serialize() (linear or linearBoundary, 3D, with a bounding box, regular or adaptive) and its surplus vector (DataVector.toFile, or one number per line) into a sparse grid image. An adaptive grid loads as exactly its points. Other grid types and malformed files fail with an error naming the problem.">
      </Documentation>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1" animateable="0"
        panel_visibility="never">
        <FileListDomain name="files"/>
        <Documentation>The grid file (Grid.serialize()).</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="SurplusFileName" command="SetSurplusFileName" number_of_elements="1"
        animateable="0">
        <FileListDomain name="files"/>
        <Documentation>The surplus vector file; empty: the grid file's name with the extension .alpha.</Documentation>
      </StringVectorProperty>
      <Hints>
        <ReaderFactory extensions="sgpp grid" file_description="SG++ Grid Files"/>
        <Representation view="RenderView" type="SparseGridImageRepresentation"/>
        <RepresentationType view="RenderView" type="Sparse Grid Volume"/>
      </Hints>
    </SourceProxy>

    <SourceProxy name="TasmanianReader" class="vtkTasmanianReader" label="Tasmanian Grid Reader">
      <Documentation short_help="Reads a Tasmanian local polynomial grid."
        long_help="Reads what TasmanianSparseGrid::write writes (ASCII or binary): a 3D local polynomial grid of order 1 with one output, rule localp, localp-zero or localp-boundary, with or without a domain transform, regular or adaptive. An adaptive grid loads as exactly its points. Anything else fails with an error naming what is unsupported.">
      </Documentation>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1" animateable="0"
        panel_visibility="never">
        <FileListDomain name="files"/>
        <Documentation>The Tasmanian grid file.</Documentation>
      </StringVectorProperty>
      <Hints>
        <ReaderFactory extensions="tsg grid" file_description="Tasmanian Grid Files"/>
        <Representation view="RenderView" type="SparseGridImageRepresentation"/>
        <RepresentationType view="RenderView" type="Sparse Grid Volume"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>

  <ProxyGroup name="filters">
    <SourceProxy name="SparseGridProbe" class="vtkSparseGridProbe" label="Sparse Grid Probe">
      <Documentation short_help="Evaluates a sparse grid at the points of a data set."
        long_help="Evaluates the sparse grid of the Source at the points of the Input (a plane, a line, a small image), adding the values and vtkValidPointMask. Nothing is expanded.">
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" port_index="0">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkDataSet"/>
        </DataTypeDomain>
        <Documentation>Where to evaluate.</Documentation>
      </InputProperty>
      <InputProperty name="Source" command="SetInputConnection" port_index="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <Documentation>The sparse grid image.</Documentation>
      </InputProperty>
      <DoubleVectorProperty name="MemoryLimit" command="SetMemoryLimit" number_of_elements="1" default_values="4096">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Largest size of the new arrays, in MB; larger requests fail.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Epsilon" command="SetEpsilon" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Level-of-detail tolerance (data units): values within Epsilon of the full grid.</Documentation>
      </DoubleVectorProperty>
      <Hints>
        <ShowInMenu category="Sparse Grid"/>
      </Hints>
    </SourceProxy>

    <SourceProxy name="SparseGridSlice" class="vtkSparseGridSlice" label="Sparse Grid Slice">
      <Documentation short_help="A plane through a sparse grid, evaluated straight from the grid."
        long_help="The part of a plane (Origin, Normal) inside the sparse grid's box as a quad mesh clipped to the box, with the grid's value at every point (named after it), ready to colour as any slice. Resolution points along the longer side; only those points are evaluated, never the full grid.">
        Resolution is a property rather than taken from the view: the filter runs on the data
        server, which does not know the views. 512 points resolve the slice about as finely as a
        typical view shows it; raise it for large views or close-ups (at most 4096).
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <Documentation>A sparse grid image (Sparse Grid Source, the readers, Volume To Sparse Grid).</Documentation>
      </InputProperty>
      <DoubleVectorProperty name="Origin" command="SetOrigin" number_of_elements="3" default_values="0 0 0">
        <BoundsDomain name="range" mode="normal" default_mode="mid">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </BoundsDomain>
        <Documentation>A point of the plane (default: the centre of the box).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Normal" command="SetNormal" number_of_elements="3" default_values="0 0 1">
        <DoubleRangeDomain name="range"/>
        <Documentation>The plane's normal; along an axis the slice is axis-aligned.</Documentation>
      </DoubleVectorProperty>
      <PropertyGroup label="Plane Parameters" panel_widget="InteractivePlane">
        <Property function="Origin" name="Origin"/>
        <Property function="Normal" name="Normal"/>
        <Property function="Input" name="Input"/>
      </PropertyGroup>
      <IntVectorProperty name="Resolution" command="SetResolution" number_of_elements="1" default_values="512">
        <IntRangeDomain name="range" min="2" max="4096"/>
        <Documentation>Points along the longer side of the plane inside the box (2..4096).</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="Sparse Grid"/>
      </Hints>
    </SourceProxy>

    <SourceProxy name="ImageDataToSparseGrid" class="vtkImageDataToSparseGrid" label="Volume To Sparse Grid">
      <Documentation short_help="Builds a level-n sparse grid from a uniform volume."
        long_help="Samples a point array of a uniform volume trilinearly at the nodes of a level-n sparse grid spanning its bounds and hierarchizes it. Boundary hats keep data that does not vanish on the box.">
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
        <Documentation>A uniform volume with a point array.</Documentation>
      </InputProperty>
      <StringVectorProperty name="SelectInputScalars" command="SetInputArrayToProcess"
        number_of_elements="5" element_types="0 0 0 0 2" label="Scalars">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point array to sample.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="Level" command="SetLevel" number_of_elements="1" default_values="8">
        <IntRangeDomain name="range" min="1" max="30"/>
        <Documentation>Sparse grid level n.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Boundary" command="SetBoundary" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Add boundary hats (recommended for real volumes).</Documentation>
      </IntVectorProperty>
      <Hints>
        <Representation view="RenderView" type="SparseGridImageRepresentation"/>
        <RepresentationType view="RenderView" type="Sparse Grid Volume"/>
        <ShowInMenu category="Sparse Grid"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>

  <ProxyGroup name="writers">
    <WriterProxy name="SparseGridWriter" class="vtkSparseGridWriter" label="Sparse Grid Writer"
      supports_parallel="1">
      <Documentation short_help="Writes a sparse grid image as a .sgrid file."/>
      <InputProperty name="Input" command="SetInputConnection">
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
      </InputProperty>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1">
        <Documentation>The file to write (atomically).</Documentation>
      </StringVectorProperty>
      <Hints>
        <WriterFactory extensions="sgrid" file_description="Sparse Grid File"/>
      </Hints>
    </WriterProxy>

    <WriterProxy name="SGppWriter" class="vtkSGppWriter" label="SGpp Grid Writer"
      supports_parallel="1">
      <Documentation short_help="Writes a sparse grid image as an SG++ grid and surplus file."/>
      <InputProperty name="Input" command="SetInputConnection">
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
      </InputProperty>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1">
        <Documentation>The grid file (read by pysgpp.Grid.unserialize).</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="SurplusFileName" command="SetSurplusFileName" number_of_elements="1">
        <Documentation>The surplus file (DataVector.fromFile); empty: the grid file's name with the extension .alpha.</Documentation>
      </StringVectorProperty>
      <Hints>
        <WriterFactory extensions="sgpp" file_description="SG++ Grid File"/>
      </Hints>
    </WriterProxy>

    <WriterProxy name="TasmanianWriter" class="vtkTasmanianWriter" label="Tasmanian Grid Writer"
      supports_parallel="1">
      <Documentation short_help="Writes a sparse grid image as a Tasmanian local polynomial grid."/>
      <InputProperty name="Input" command="SetInputConnection">
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
      </InputProperty>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1">
        <Documentation>The file to write (read by TasmanianSparseGrid::read).</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="Binary" command="SetBinary" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Tasmanian's binary format instead of ASCII.</Documentation>
      </IntVectorProperty>
      <Hints>
        <WriterFactory extensions="tsg" file_description="Tasmanian Grid File"/>
      </Hints>
    </WriterProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
