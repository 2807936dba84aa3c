<ServerManagerConfiguration>
  <!-- Edit > Settings > Sparse Grid (created by ParaView when the plugin loads; saved with the
       user's other settings). Read by the GUI only (pqSparseGridRefinement). -->
  <ProxyGroup name="settings">
    <SettingsProxy name="SparseGridSettings" label="Sparse Grid" processes="client">
      <Documentation>Settings of the SparseGridVis plugin in the ParaView GUI.</Documentation>
      <IntVectorProperty name="RefinementDelay"
        label="Refinement Delay"
        number_of_elements="1"
        default_values="0">
        <IntRangeDomain name="range" min="0" max="10000" />
        <Documentation>
          Milliseconds to wait after an interaction (a mouse drag) ends before Sparse Grid
          Volumes resume refining the image pass by pass; an interaction that starts within the
          delay cancels the passes. Like the render view's Non-Interactive Render Delay, which
          still decides when the view's own full render after the interaction comes.
        </Documentation>
      </IntVectorProperty>
    </SettingsProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
