<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="TinyRegionCure" class="vtkTinyRegionCure" label="Tiny Region Cure">
      <Documentation short_help="Remove every 6-connected label region smaller than a size by voxel cluster growing (paper 4.1).">Remove every 6-connected label region smaller than a size by voxel cluster growing (paper 4.1).</Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups"><Group name="sources" /><Group name="filters" /></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkImageData" /></DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="any" number_of_components="1" />
        <Documentation>Labelled image.</Documentation>
      </InputProperty>
      <StringVectorProperty name="SelectInputScalars" label="Labels" command="SetInputArrayToProcess" number_of_elements="5" element_types="0 0 0 0 2" animateable="0">
        <!-- data_type: the integral types (9 is VTK_UNSIGNED_LONG, which ParaView 5.11 does not know by name) -->
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array" data_type="VTK_CHAR VTK_SIGNED_CHAR VTK_UNSIGNED_CHAR VTK_SHORT VTK_UNSIGNED_SHORT VTK_INT VTK_UNSIGNED_INT VTK_LONG 9 VTK_LONG_LONG VTK_UNSIGNED_LONG_LONG VTK_ID_TYPE">
          <RequiredProperties><Property name="Input" function="Input" /></RequiredProperties>
        </ArrayListDomain>
        <Documentation>The label array (point data: each grid point is a voxel centre; cell data: each cell is a voxel). Integral type, one component.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="MinimumRegionSize" label="Minimum Region Size" command="SetMinimumRegionSize" number_of_elements="1" default_values="64">
        <IntRangeDomain name="range" min="1" max="1000000" />
        <Documentation>Regions with fewer voxels are absorbed into their neighbours (thresholds 2, 4, 8, ... up to this). Default 64; 1 disables.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="KeepLargestRegion" label="Keep Largest Region" command="SetKeepLargestRegion" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>Keep the largest region of every label even when small, so no material disappears. Default on.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="BackgroundLabel" label="Background Label" command="SetBackgroundLabel" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <Documentation>The background label; the image's outside counts as background. Default 0.</Documentation>
      </IdTypeVectorProperty>
      <Hints><ShowInMenu category="Multi-Material Meshing" /></Hints>
    </SourceProxy>
    <SourceProxy name="NonManifoldCure" class="vtkNonManifoldCure" label="Non-Manifold Cure">
      <Documentation short_help="Relabel voxels until every label's voxel surface is a 2-manifold (paper 4.2), alternating with the tiny-region cure when Minimum Region Size > 1.">Relabel voxels until every label's voxel surface is a 2-manifold (paper 4.2), alternating with the tiny-region cure when Minimum Region Size > 1.</Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups"><Group name="sources" /><Group name="filters" /></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkImageData" /></DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="any" number_of_components="1" />
        <Documentation>Labelled image.</Documentation>
      </InputProperty>
      <StringVectorProperty name="SelectInputScalars" label="Labels" command="SetInputArrayToProcess" number_of_elements="5" element_types="0 0 0 0 2" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array" data_type="VTK_CHAR VTK_SIGNED_CHAR VTK_UNSIGNED_CHAR VTK_SHORT VTK_UNSIGNED_SHORT VTK_INT VTK_UNSIGNED_INT VTK_LONG 9 VTK_LONG_LONG VTK_UNSIGNED_LONG_LONG VTK_ID_TYPE">
          <RequiredProperties><Property name="Input" function="Input" /></RequiredProperties>
        </ArrayListDomain>
        <Documentation>The label array (point data: each grid point is a voxel centre; cell data: each cell is a voxel). Integral type, one component.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="MinimumRegionSize" label="Minimum Region Size" command="SetMinimumRegionSize" number_of_elements="1" default_values="64">
        <IntRangeDomain name="range" min="1" max="1000000" />
        <Documentation>Alternate with the tiny-region cure for this size until both hold. Default 64 here (the class default is 1: no alternation).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="KeepLargestRegion" label="Keep Largest Region" command="SetKeepLargestRegion" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>When alternating: keep the largest region of every label. Default on.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Seed" label="Seed" command="SetSeed" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="1000000" />
        <Documentation>Seed of the deterministic choice among equally good relabellings. Default 0.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="JoinLoops" label="Join Loops" command="SetJoinLoops" number_of_elements="1" default_values="16" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="1000" />
        <Documentation>Loops of the paper's joining rule before the monotone rule that guarantees termination. Default 16.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="MaximumLoops" label="Maximum Loops" command="SetMaximumLoops" number_of_elements="1" default_values="100000" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="100000000" />
        <Documentation>Cap on cure loops; reaching it is an error. Default 100000.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="BackgroundLabel" label="Background Label" command="SetBackgroundLabel" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <Documentation>The background label; the image's outside counts as background. Default 0.</Documentation>
      </IdTypeVectorProperty>
      <Hints><ShowInMenu category="Multi-Material Meshing" /></Hints>
    </SourceProxy>
    <SourceProxy name="MultiMaterialPartition" class="vtkMultiMaterialPartition" label="Multi-Material Partition">
      <Documentation short_help="Shared interface complex of a label image: one closed triangle mesh per material, interfaces shared exactly (paper 4.3).">Shared interface complex of a label image: one closed triangle mesh per material, interfaces shared exactly (paper 4.3).</Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups"><Group name="sources" /><Group name="filters" /></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkImageData" /></DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="any" number_of_components="1" />
        <Documentation>Labelled image, ideally cured.</Documentation>
      </InputProperty>
      <StringVectorProperty name="SelectInputScalars" label="Labels" command="SetInputArrayToProcess" number_of_elements="5" element_types="0 0 0 0 2" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array" data_type="VTK_CHAR VTK_SIGNED_CHAR VTK_UNSIGNED_CHAR VTK_SHORT VTK_UNSIGNED_SHORT VTK_INT VTK_UNSIGNED_INT VTK_LONG 9 VTK_LONG_LONG VTK_UNSIGNED_LONG_LONG VTK_ID_TYPE">
          <RequiredProperties><Property name="Input" function="Input" /></RequiredProperties>
        </ArrayListDomain>
        <Documentation>The label array (point data: each grid point is a voxel centre; cell data: each cell is a voxel). Integral type, one component.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="LabelTableFileName" label="Label Table File Name" command="SetLabelTableFileName" number_of_elements="1" default_values="">
        <FileListDomain name="files" />
        <Documentation>Optional label table naming and colouring the materials: MRIcron names (ID NAME ...), MRIcron .lut (768 bytes), ITK-SNAP label descriptions, FreeSurfer or 3D Slicer colour tables (ID NAME R G B A); several files separated by ';' (e.g. aal.nii.txt;aal.nii.lut). Blocks are named after the labels and get field data LabelName and Color (RGB 0-255). A bad table warns and never stops the meshing. Empty: none.</Documentation>
        <Hints><FileChooser extensions="txt lut ctbl" file_description="Label tables" /></Hints>
      </StringVectorProperty>
      <IntVectorProperty name="IncludeBackground" label="Include Background" command="SetIncludeBackground" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>Output a block for the background too. Default off.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="GenerateInterfacePatches" label="Generate Interface Patches" command="SetGenerateInterfacePatches" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>Second output: each interface patch (A, B) once. Default on.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="BackgroundLabel" label="Background Label" command="SetBackgroundLabel" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <Documentation>The background label; the image's outside counts as background. Default 0.</Documentation>
      </IdTypeVectorProperty>
      <OutputPort name="Materials" index="0" id="port0" />
      <OutputPort name="Interfaces" index="1" id="port1" />
      <Hints><ShowInMenu category="Multi-Material Meshing" /></Hints>
    </SourceProxy>
    <SourceProxy name="ConstrainedGeometricFlow" class="vtkConstrainedGeometricFlow" label="Constrained Geometric Flow">
      <Documentation short_help="Volume-preserving, self-intersection-free smoothing of shared per-material meshes (paper 4.4).">Volume-preserving, self-intersection-free smoothing of shared per-material meshes (paper 4.4).</Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups"><Group name="sources" /><Group name="filters" /></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkMultiBlockDataSet" /></DataTypeDomain>
        <Documentation>Per-material triangle meshes, e.g. the Multi-Material Partition's Materials output.</Documentation>
      </InputProperty>
      <IntVectorProperty name="NumberOfIterations" label="Number Of Iterations" command="SetNumberOfIterations" number_of_elements="1" default_values="8">
        <IntRangeDomain name="range" min="0" max="200" />
        <Documentation>Implicit (backward Euler) steps of the fourth-order flow. Default 8.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TimeStep" label="Time Step" command="SetTimeStep" number_of_elements="1" default_values="0.7" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.0" max="100.0" />
        <Documentation>tau of each implicit step in units of h^4 (h: voxel size): a wavelength of w voxels is damped by 1 / (1 + tau (2 pi / w)^4) per step; any value is stable. Default 0.7.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="TangentialWeight" label="Tangential Weight" command="SetTangentialWeight" number_of_elements="1" default_values="0.2" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.0" max="1.0" />
        <Documentation>Tangential regularisation: share of the tangential offset to the ring centroid added per step. Default 0.2.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="CurveSmoothing" label="Curve Smoothing" command="SetCurveSmoothing" number_of_elements="1" default_values="1.0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.0" max="1.0" />
        <Documentation>The junction curves' step as a fraction of the patches' (their operator's explicit step is the paper's 0.2/0.6/0.2 average; at 1 a wavelength is damped on the curves as on the patches); 0 fixes the curves. Default 1.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="BandHalfWidth" label="Voxel Band" command="SetBandHalfWidth" number_of_elements="1" default_values="0.49" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.0" max="0.499" />
        <Documentation>The box of this half-width (voxels, lattice axes) around each vertex's start corner, where no triangle can reach a voxel centre: every voxel centre stays inside its own material. Default 0.49; 0 disables.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ExactVoxelCentres" label="Exact Voxel Centres" command="SetExactVoxelCentres" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>On the partition's output (field data LatticeToWorld): a vertex may leave its voxel band, up to Maximum Displacement, wherever an exact test shows no voxel centre changes side, so the surfaces can reach what the voxels sample. Off: every vertex stays in its band. Default on.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FlipDiagonals" label="Flip Diagonals" command="SetFlipDiagonals" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>On the partition's output: after each step, the two triangles of a voxel face take the face's other diagonal when that raises their smallest angle (to at least Minimum Angle) and the step control's tests pass; both new triangles lie on the face at the start, so every guarantee holds as without. Cells keep their order and cell data. Off: the partition's connectivity is kept. Default on.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="PreserveVolume" label="Preserve Volume" command="SetPreserveVolume" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>Keep every material's enclosed volume. Default on.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MaximumDisplacement" label="Maximum Displacement" command="SetMaximumDisplacement" number_of_elements="1" default_values="1.0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.01" max="10.0" />
        <Documentation>No vertex ends farther than this from its start, in voxels. Default 1.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ConvergenceTolerance" label="Convergence Tolerance" command="SetConvergenceTolerance" number_of_elements="1" default_values="0.0001" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.0" max="1.0" />
        <Documentation>Stop when no vertex moved more than this in an iteration, in voxels. Default 1e-4.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MinimumAngle" label="Minimum Angle" command="SetMinimumAngle" number_of_elements="1" default_values="25" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="40" />
        <Documentation>Quality guard in degrees: moves that would take a triangle's smallest angle below this (a triangle below it at its start: below its start value) are halved, then rejected, and the end phase pulls back what its repairs broke: no triangle ends below it. Default 25; 0 disables.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="PreventIntersections" label="Prevent Intersections" command="SetPreventIntersections" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>Repair self-intersections at the end. Default on.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="BackgroundLabel" label="Background Label" command="SetBackgroundLabel" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <Documentation>The background label; the image's outside counts as background. Default 0.</Documentation>
      </IdTypeVectorProperty>
      <Hints><ShowInMenu category="Multi-Material Meshing" /></Hints>
    </SourceProxy>
    <SourceProxy name="MultiMaterialRemesh" class="vtkMultiMaterialRemesh" label="Multi-Material Remesh">
      <Documentation short_help="Conforming isotropic remeshing of shared per-material meshes: fewer, well-shaped triangles, interfaces still shared.">Conforming isotropic remeshing of the shared interface complex as one object (split, collapse, flip, tangential relaxation, projection back onto the input): patches are remeshed within themselves, junction curves as curves, junction points never move. Checked at the end: closed, 2-manifold, oriented, same components and genus, no intersecting triangles, volumes within 0.5 %, every vertex within the maximum distance of the input. A failed check is an error and the input is passed through.</Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups"><Group name="sources" /><Group name="filters" /></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkMultiBlockDataSet" /></DataTypeDomain>
        <Documentation>Per-material closed triangle meshes sharing their interfaces, e.g. the Constrained Geometric Flow's output.</Documentation>
      </InputProperty>
      <DoubleVectorProperty name="TargetEdgeLength" label="Target Edge Length" command="SetTargetEdgeLength" number_of_elements="1" default_values="2.0">
        <DoubleRangeDomain name="range" min="0.5" max="100.0" />
        <Documentation>Target edge length in voxels (edges above 4/3 of it are split, below 4/5 collapsed). Default 2.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Adaptive" label="Adaptive" command="SetAdaptive" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>Local edge lengths follow curvature: Target Edge Length is the longest; where the radius of curvature is below 4 times it the length shrinks as its square root, down to 0.4 times it; and at most half the local thickness (thin sheets, narrow gyri, gaps: the distance to the material's opposite wall), down to the smaller of 0.4 times it and one voxel.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfIterations" label="Number Of Iterations" command="SetNumberOfIterations" number_of_elements="1" default_values="5" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="100" />
        <Documentation>Rounds of split, collapse, flip and relaxation. Default 5.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MinimumAngle" label="Minimum Angle" command="SetMinimumAngle" number_of_elements="1" default_values="20" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="40" />
        <Documentation>Quality guard in degrees: no operation takes a triangle's smallest angle below this unless the triangles it replaces were already worse. Above it every operation also holds a soft 30-degree target, but for the collapses along junction curves in all rounds but the last two (which then repair around them). Default 20.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaximumDistance" label="Maximum Distance" command="SetMaximumDistance" number_of_elements="1" default_values="0.5" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.01" max="2.0" />
        <Documentation>Largest distance of a vertex to the input surface, in voxels, checked at the end. Default 0.5.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="PreserveVolume" label="Preserve Volume" command="SetPreserveVolume" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>Correct every material's volume back to the input's (not the background's). Default on.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FallBackToInput" label="Fall Back To Input" command="SetFallBackToInput" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>When a final check fails, pass the input through (with an error) instead of an empty output. Default on.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="BackgroundLabel" label="Background Label" command="SetBackgroundLabel" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <Documentation>The background label: its block has no volume constraint. Default 0.</Documentation>
      </IdTypeVectorProperty>
      <Hints><ShowInMenu category="Multi-Material Meshing" /></Hints>
    </SourceProxy>
    <SourceProxy name="MultiMaterialMesh" class="vtkMultiMaterialMesh" label="Multi-Material Mesh">
      <Documentation short_help="One click from a label image to smoothed, shared, closed per-material meshes: cures, partition and flow.">One click from a label image to smoothed, shared, closed per-material meshes: cures, partition and flow.</Documentation>
      <OutputPort name="Meshes" index="0" />
      <OutputPort name="Cured Labels" index="1" />
      <OutputPort name="Quality" index="2" />
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups"><Group name="sources" /><Group name="filters" /></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkImageData" /></DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="any" number_of_components="1" />
        <Documentation>Labelled image.</Documentation>
      </InputProperty>
      <StringVectorProperty name="SelectInputScalars" label="Labels" command="SetInputArrayToProcess" number_of_elements="5" element_types="0 0 0 0 2" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array" data_type="VTK_CHAR VTK_SIGNED_CHAR VTK_UNSIGNED_CHAR VTK_SHORT VTK_UNSIGNED_SHORT VTK_INT VTK_UNSIGNED_INT VTK_LONG 9 VTK_LONG_LONG VTK_UNSIGNED_LONG_LONG VTK_ID_TYPE">
          <RequiredProperties><Property name="Input" function="Input" /></RequiredProperties>
        </ArrayListDomain>
        <Documentation>The label array (point data: each grid point is a voxel centre; cell data: each cell is a voxel). Integral type, one component.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="MinimumRegionSize" label="Minimum Region Size" command="SetMinimumRegionSize" number_of_elements="1" default_values="64">
        <IntRangeDomain name="range" min="1" max="1000000" />
        <Documentation>Tiny-region threshold in voxels. Default 64; 1 disables.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Cure" label="Cure" command="SetCure" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>Run the tiny-region and non-manifold cures. Default on.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfIterations" label="Number Of Iterations" command="SetNumberOfIterations" number_of_elements="1" default_values="8">
        <IntRangeDomain name="range" min="0" max="200" />
        <Documentation>Flow iterations (implicit steps). Default 8.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Smooth" label="Smooth" command="SetSmooth" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>Run the constrained geometric flow. Default on; off outputs the voxel-face meshes.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="RemeshEdgeLength" label="Remesh Edge Length" command="SetRemeshEdgeLength" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0.0" max="100.0" />
        <Documentation>Remesh the smoothed meshes (Multi-Material Remesh) toward this edge length in voxels: fewer, well-shaped triangles, interfaces still shared. 0 (default): no remeshing. Needs Smooth.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="RemeshAdaptive" label="Remesh Adaptive" command="SetRemeshAdaptive" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>With Remesh Edge Length above 0: the remesh's adaptive edge length (Multi-Material Remesh's Adaptive): Remesh Edge Length is the longest, the local length follows curvature (shorter where the radius of curvature is below 4 times it, down to 0.4 times it) and local feature size (at most half the local thickness, down to the smaller of 0.4 times it and one voxel). Default off; ignored without remeshing.</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="LabelTableFileName" label="Label Table File Name" command="SetLabelTableFileName" number_of_elements="1" default_values="">
        <FileListDomain name="files" />
        <Documentation>Optional label table naming and colouring the materials: MRIcron names (ID NAME ...), MRIcron .lut (768 bytes), ITK-SNAP label descriptions, FreeSurfer or 3D Slicer colour tables (ID NAME R G B A); several files separated by ';' (e.g. aal.nii.txt;aal.nii.lut). Blocks are named after the labels and get field data LabelName and Color (RGB 0-255). A bad table warns and never stops the meshing. Empty: none.</Documentation>
        <Hints><FileChooser extensions="txt lut ctbl" file_description="Label tables" /></Hints>
      </StringVectorProperty>
      <IntVectorProperty name="IncludeBackground" label="Include Background" command="SetIncludeBackground" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>Output a block for the background too. Default off.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="BackgroundLabel" label="Background Label" command="SetBackgroundLabel" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <Documentation>The background label; the image's outside counts as background. Default 0.</Documentation>
      </IdTypeVectorProperty>
      <Hints><ShowInMenu category="Multi-Material Meshing" /></Hints>
    </SourceProxy>
    <SourceProxy name="MultiMaterialMeshQuality" class="vtkMultiMaterialMeshQuality" label="Multi-Material Mesh Quality">
      <Documentation short_help="Quality report: one table row per material (closedness, manifoldness, genus, volume error, angles, neighbours).">Quality report: one table row per material (closedness, manifoldness, genus, volume error, angles, neighbours).</Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups"><Group name="sources" /><Group name="filters" /></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkMultiBlockDataSet" /></DataTypeDomain>
        <Documentation>Per-material triangle meshes.</Documentation>
      </InputProperty>
      <Hints><ShowInMenu category="Multi-Material Meshing" /></Hints>
    </SourceProxy>
  </ProxyGroup>
  <ProxyGroup name="sources">
    <SourceProxy name="MultiMaterialLabelReader" class="vtkMultiMaterialLabelReader" label="Label Volume (Multi-Material Meshing)">
      <Documentation short_help="Read a label volume and its label table (names, colours).">A label volume (NIfTI .nii/.nii.gz, .mha/.mhd, .nrrd), read with mmmesh's checks, and its label table (the given files, or X.nii.txt / X.txt and X.nii.lut / X.lut beside it) as field data; Multi-Material Mesh names and colours the blocks from it.</Documentation>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1" panel_visibility="never">
        <FileListDomain name="files" />
        <Documentation>The label volume.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="LabelTableFileName" label="Label Table" command="SetLabelTableFileName" number_of_elements="1" default_values="">
        <FileListDomain name="files" />
        <Documentation>Label table file(s), several separated by ';'. Empty (default): the tables beside the volume when Auto Detect Label Table is on.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="AutoDetectLabelTable" label="Auto Detect Label Table" command="SetAutoDetectLabelTable" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>Look for the label tables beside the volume. Default on.</Documentation>
      </IntVectorProperty>
      <Hints><ReaderFactory extensions="nii nii.gz mha mhd nrrd" file_description="Label Volume (Multi-Material Meshing)" /></Hints>
    </SourceProxy>
  </ProxyGroup>
  <ProxyGroup name="writers">
    <WriterProxy name="MultiMaterialComplexWriter" class="vtkMultiMaterialComplexWriter" label="Multi-Material Complex (TetGen, Gmsh, MEDIT)">
      <Documentation short_help="The whole conforming complex in one file for tetrahedral meshers.">The whole conforming complex once: patches tagged by their two labels, one region per material component. .smesh/.poly (TetGen), .msh (Gmsh 4.1), .mesh (MEDIT); the format follows the extension.</Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <DataTypeDomain name="input_type"><DataType value="vtkMultiBlockDataSet" /></DataTypeDomain>
      </InputProperty>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1">
        <Documentation>The file to write (.smesh, .poly, .msh or .mesh).</Documentation>
      </StringVectorProperty>
      <Hints><WriterFactory extensions="smesh poly msh geo mesh" file_description="Multi-Material Complex" /></Hints>
    </WriterProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
