<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="IsomorphicMeshes" class="vtkIsomorphicMeshFilter" label="Isomorphic Meshes">
      <Documentation
        long_help="Two triangle meshes with identical connectivity over two shapes."
        short_help="Mesh two shapes alike.">
        Meshes a source shape and a target shape (polygons or closed polylines, in pieces in any
        order, as Contour gives them, or a mesh of the shape, whose boundary is taken: one outer
        loop and holes) with the same triangles, so that Strain Interpolation Morph can morph one into
        the other. Boundary points keep their exact positions; an integer point array AnchorId
        marks corresponding points (without it the correspondence is found automatically).
        Output port 0 is the source mesh, port 1 the target mesh.
      </Documentation>
      <InputProperty name="Source" port_index="0" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
          <DataType value="vtkUnstructuredGrid"/>
        </DataTypeDomain>
        <Documentation>The source shape: polydata whose polygons or closed polylines (or line pieces that chain into them) are its boundary loops, or a mesh of polygons whose boundary is.</Documentation>
      </InputProperty>
      <InputProperty name="Target" port_index="1" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
          <DataType value="vtkUnstructuredGrid"/>
        </DataTypeDomain>
        <Documentation>The target shape: polydata like the source; a hole of one shape only opens from a zero-width slit in the other.</Documentation>
      </InputProperty>
      <DoubleVectorProperty name="TargetEdgeLength" command="SetTargetEdgeLength"
        number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Spacing of the interior points; 0 chooses it from the boundary (at most twice as many mesh points as boundary points). At a requested spacing finer than the automatic one, the automatic meshes with every triangle split into four until as fine; at a coarser one, meshes made directly at it (longer boundary edges split in both shapes alike) unless clearly sharper than the automatic meshes.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MergeThreshold" command="SetMergeThreshold"
        number_of_elements="1" default_values="0.5">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Interior points of the two shapes closer in the common n-gon than this fraction of the local spacing become one.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Optimize" command="SetOptimize" number_of_elements="1"
        default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Improve both meshes together by edge flips and interior vertex moves.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfThreads" command="SetNumberOfThreads"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>Threads to mesh with; 0 (the default) = one per core (at most two are used). Two mesh the candidate correspondences (slit places, matched corners, the least distorted shift) two at a time, or, for a single candidate, run the independent steps of the two shapes (lattices, triangulations, paths, parameterizations) and two trial optimizations at once; the meshes are the same whatever the threads.</Documentation>
      </IntVectorProperty>
      <OutputPort name="Source Mesh" index="0"/>
      <OutputPort name="Target Mesh" index="1"/>
      <Hints>
        <ShowInMenu category="StrainMorph"/>
      </Hints>
    </SourceProxy>

    <SourceProxy name="StrainInterpolationMorph" class="vtkStrainInterpolationMorph"
      label="Strain Interpolation Morph">
      <Documentation
        long_help="Morph one 2D mesh into another by strain-field interpolation."
        short_help="Morph two meshes.">
        The in-between shapes of a source and a target mesh with identical connectivity: the
        Green-Lagrange strain is interpolated in time and each frame is the valid shape whose
        strain is closest to it, with the rigid motion interpolated separately. The output is
        temporal: play it with the animation toolbar. Cell arrays epsilon_x, epsilon_y, gamma_xy
        (in the axes where A -> B runs along +x), strain_mismatch (how far that strain is from the
        interpolated one, as a strain: where the strain field is incompatible) and area_ratio (the
        cell's area over its source area), point array Displacement; arrays that both inputs
        have go from the source's values to the target's (integers switch half-way), the
        source's others are passed through.
      </Documentation>
      <InputProperty name="Source" port_index="0" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet"/>
        </DataTypeDomain>
        <Documentation>The source mesh of triangles and/or quadrilaterals (time 0).</Documentation>
      </InputProperty>
      <InputProperty name="Target" port_index="1" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet"/>
        </DataTypeDomain>
        <Documentation>The target mesh (time 1), with the same points and cells as the source.</Documentation>
      </InputProperty>
      <IntVectorProperty name="NumberOfTimeSteps" command="SetNumberOfTimeSteps"
        number_of_elements="1" default_values="31">
        <IntRangeDomain name="range" min="2"/>
        <Documentation>Frames published, source and target included.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Interpolation" command="SetInterpolation" number_of_elements="1"
        default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Linear"/>
          <Entry value="1" text="Modified"/>
          <Entry value="2" text="PrincipalStretch"/>
        </EnumerationDomain>
        <Documentation>Strain interpolation: Linear (Eq. 2), Modified (Eq. 3, depends on the A -> B axis; its frames often fail to converge on strongly different shapes), PrincipalStretch (default: frame-invariant).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Method" command="SetMethod" number_of_elements="1"
        default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="StrainField"/>
          <Entry value="1" text="LinearVertex"/>
        </EnumerationDomain>
        <Documentation>StrainField (the paper's morph) or LinearVertex (straight-line vertex paths, for comparison).</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="ReferencePointIds" command="SetReferencePointIds"
        number_of_elements="2" default_values="-1 -1">
        <Documentation>Point ids of the translation reference A and the rotation reference B; -1 chooses automatically.</Documentation>
      </IdTypeVectorProperty>
      <DoubleVectorProperty name="Tolerance" command="SetTolerance" number_of_elements="1"
        default_values="1e-6">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Newton stops when its step, or the error it predicts a step leaves (from the quadratic convergence seen so far), is below this times the larger of the source's and the target's bounding-box diagonals.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="MaximumNumberOfIterations" command="SetMaximumNumberOfIterations"
        number_of_elements="1" default_values="3000">
        <IntRangeDomain name="range" min="1"/>
        <Documentation>Newton steps per solve before the time step is halved (up to 6 halvings).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ContinuationSteps" command="SetContinuationSteps"
        number_of_elements="1" default_values="1">
        <IntRangeDomain name="range" min="1"/>
        <Documentation>Sub-steps each frame interval is split into before solving.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="BlockStartStep" command="SetBlockStartStep"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>For time-parallel runs: the first time step of a block solved without the steps before it (straight from the source by continuation). 0 = none.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfThreads" command="SetNumberOfThreads"
        number_of_elements="1" default_values="1">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>Threads that solve the frames; 0 = one per core. With more than one, meshes of 4,000 vertices or more with fewer than 70 frames per thread have each factorization and its solves split over two threads (frames solved in order, as sequentially). Otherwise, and with the threads left, the first frame requested that is not yet solved has every frame from there to the target solved at once, in contiguous blocks of time steps (each after the first started straight from the source, as a time-parallel block): the frames agree with a sequential run to the tolerance, and each block needs memory for a factorization of its own.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TimestepValues" information_only="1" repeatable="1">
        <TimeStepsInformationHelper/>
        <Documentation>The frame times the morph publishes.</Documentation>
      </DoubleVectorProperty>
      <Hints>
        <ShowInMenu category="StrainMorph"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
