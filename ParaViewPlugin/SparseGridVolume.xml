<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <RepresentationProxy name="SparseGridVolumeRepresentation" class="vtkSparseGridVolumeRepresentation"
      processes="client|renderserver|dataserver">
      <Documentation short_help="Ray casts a sparse grid image on the server ranks."/>
      <InputProperty name="Input" command="SetInputConnection">
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
      </InputProperty>
      <IntVectorProperty name="Visibility" command="SetVisibility" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
      </IntVectorProperty>
      <ProxyProperty name="LookupTable" command="SetLookupTable">
        <ProxyGroupDomain name="groups">
          <Group name="lookup_tables"/>
        </ProxyGroupDomain>
        <Documentation>Colour map (ParaView's colour map editor).</Documentation>
      </ProxyProperty>
      <ProxyProperty name="ScalarOpacityFunction" command="SetScalarOpacityFunction">
        <ProxyGroupDomain name="groups">
          <Group name="piecewise_functions"/>
        </ProxyGroupDomain>
        <Documentation>Opacity (ParaView's opacity editor).</Documentation>
      </ProxyProperty>
      <DoubleVectorProperty name="ScalarOpacityUnitDistance" command="SetScalarOpacityUnitDistance"
        number_of_elements="1" default_values="0.05">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Ray length over which the opacity value applies.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Shade" command="SetShade" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
      </IntVectorProperty>
      <DoubleVectorProperty name="Ambient" command="SetAmbient" number_of_elements="1" default_values="0.2"/>
      <DoubleVectorProperty name="Diffuse" command="SetDiffuse" number_of_elements="1" default_values="0.7"/>
      <DoubleVectorProperty name="Specular" command="SetSpecular" number_of_elements="1" default_values="0.3"/>
      <DoubleVectorProperty name="SpecularPower" command="SetSpecularPower" number_of_elements="1" default_values="20"/>
      <IntVectorProperty name="SparseGridRenderMode" command="SetRenderMode" number_of_elements="1" default_values="0">
        <!-- sparsegrid::RenderModeTable (Rendering/Core/sgRayCaster.h), entry for entry: value = index, text = label
             (ParaViewPlugin/Testing/Python/test_plugin_xml.py checks it; state files keep the values). -->
        <EnumerationDomain name="enum">
          <Entry value="0" text="Emission-Absorption"/>
          <Entry value="1" text="X-Ray"/>
          <Entry value="2" text="Maximum Intensity"/>
          <Entry value="3" text="Iso-Surfaces"/>
          <Entry value="4" text="Slice"/>
        </EnumerationDomain>
        <Documentation>How rays combine samples. Slice shows the plane of Slice Type instead, opaque and in the colour map's colours: one evaluation per pixel where its ray meets the plane, so the plane is sampled at the view's resolution whatever the zoom.</Documentation>
      </IntVectorProperty>
      <ProxyProperty name="SparseGridSliceFunction" command="SetSliceFunction" label="Slice Type">
        <ProxyListDomain name="proxy_list">
          <Proxy group="implicit_functions" name="Plane"/>
        </ProxyListDomain>
        <Documentation>The plane the Slice render mode shows (the plane widget moves it).</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="SparseGridRenderMode" value="4"/>
        </Hints>
      </ProxyProperty>
      <DoubleVectorProperty name="SparseGridIsoSurfaces" command="AddIsoSurface" clean_command="RemoveAllIsoSurfaces"
        repeat_command="1" number_of_elements_per_command="5" number_of_elements="0" default_values="">
        <Documentation>Iso-surfaces: value, red, green, blue, opacity for each.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SparseGridSampleDistance" command="SetSampleDistance" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Sample spacing in world units (0: 1/256 of the smallest box side).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SparseGridEpsilon" command="SetEpsilon" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Level-of-detail tolerance in data units.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="SparseGridEvaluation" command="SetEvaluation" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Automatic"/>
          <Entry value="1" text="Direct"/>
          <Entry value="2" text="Incremental"/>
        </EnumerationDomain>
        <Documentation>Direct: every sample evaluates the grid. Incremental: exact cubic pieces between the grid's planes. Automatic: incremental unless emission-absorption samples more than two finest cells apart.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SparseGridLevelOfDetail" command="SetLevelOfDetail" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Blockwise"/>
          <Entry value="1" text="Global"/>
        </EnumerationDomain>
        <Documentation>How the tolerance drops subspaces on the incremental path: per block or for the whole grid.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SparseGridSkipEmptySpace" command="SetSkipEmptySpace" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Jump over blocks that cannot contribute (never changes the image).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SparseGridNumberOfThreads" command="SetNumberOfThreads" number_of_elements="1" default_values="0">
        <IntRangeDomain name="range" min="0" max="1024"/>
        <Documentation>Threads per server rank (0: all cores of the rank's machine).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SparseGridXRayScale" command="SetXRayScale" number_of_elements="1" default_values="1">
        <Documentation>X-ray intensity is 1 - exp(-scale * line integral).</Documentation>
      </DoubleVectorProperty>
      <IdTypeVectorProperty name="SparseGridRaysPerPass" command="SetRaysPerPass" number_of_elements="1" default_values="0">
        <Documentation>Rays each server rank renders per render, exactly (0: as many as Pass Time allows). In the GUI the view keeps rendering passes until the image is complete; interaction restarts the sequence.</Documentation>
      </IdTypeVectorProperty>
      <DoubleVectorProperty name="SparseGridPassTime" command="SetPassTime" number_of_elements="1" default_values="0">
        <Documentation>Seconds each render may take when Rays Per Pass is 0; the server ranks agree on the rays. 0 follows ParaView: an interactive render gets the interactive share of a second (a preview while you drag), a still render the whole image. A time above 0 makes still renders progressive too: the GUI keeps rendering passes of that length. Below 0: the whole image in every render. Previews and the final image do not depend on it.</Documentation>
      </DoubleVectorProperty>
      <IdTypeVectorProperty name="SparseGridRaysLimit" command="SetRaysLimit" number_of_elements="1" default_values="0">
        <Documentation>Stop refining after this many rays per rank (0: no limit).</Documentation>
      </IdTypeVectorProperty>
      <IntVectorProperty name="SparseGridShowPreview" command="SetShowPreview" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Fill not-yet-rendered pixels from the rays rendered so far.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SparseGridInteractiveProxy" command="SetInteractiveProxy" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Interactive renders (a camera drag) begin with rays through a coarse full grid of the interpolant's values (257^3 at most, built once per data set): a preview close to the final image, which stays exact.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SparseGridColorByRank" command="SetColorByRank" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Debug: colour each pixel by the server rank that rendered it.</Documentation>
      </IntVectorProperty>
    </RepresentationProxy>

    <Extension name="UniformGridRepresentation">
      <Documentation>Adds the Sparse Grid Volume representation for sparse grid images.</Documentation>
      <RepresentationType subproxy="SparseGridVolume" text="Sparse Grid Volume"/>
      <SubProxy>
        <Proxy name="SparseGridVolume" proxygroup="representations" proxyname="SparseGridVolumeRepresentation"/>
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input"/>
          <Exception name="Visibility"/>
        </ShareProperties>
        <ExposedProperties>
          <Property name="SparseGridRenderMode"/>
          <Property name="SparseGridIsoSurfaces"/>
          <Property name="SparseGridSliceFunction"/>
          <Property name="SparseGridSampleDistance"/>
          <Property name="SparseGridEpsilon"/>
          <Property name="SparseGridEvaluation"/>
          <Property name="SparseGridLevelOfDetail"/>
          <Property name="SparseGridSkipEmptySpace"/>
          <Property name="SparseGridNumberOfThreads"/>
          <Property name="SparseGridXRayScale"/>
          <Property name="SparseGridRaysPerPass"/>
          <Property name="SparseGridPassTime"/>
          <Property name="SparseGridRaysLimit"/>
          <Property name="SparseGridShowPreview"/>
          <Property name="SparseGridInteractiveProxy"/>
          <Property name="SparseGridColorByRank"/>
        </ExposedProperties>
      </SubProxy>
    </Extension>
    <SparseGridImageRepresentationProxy name="SparseGridImageRepresentation" class="vtkSparseGridImageRepresentation"
      base_proxygroup="representations" base_proxyname="UniformGridRepresentation"
      processes="client|renderserver|dataserver">
      <Documentation short_help="A sparse grid image in a render view: Outline or Sparse Grid Volume only.">
        The image representation with the types that would expand the grid (Surface, Points,
        Wireframe, Slice, Volume, ...) refused with an error. The Sparse Grid Volume colours by the
        grid's value (vtkSMSparseGridImageRepresentationProxy).
      </Documentation>
    </SparseGridImageRepresentationProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
