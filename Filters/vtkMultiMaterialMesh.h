// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkMultiMaterialMesh
 * @brief   The whole pipeline in one filter: label image -> smoothed shared per-material meshes.
 *
 * Runs its own stage filters in order, on the label array chosen with
 * SetInputArrayToProcess(0, ...): vtkNonManifoldCure (alternating with the tiny-region cure,
 * MinimumRegionSize 64 here), vtkMultiMaterialPartition (without interface patches),
 * vtkConstrainedGeometricFlow and vtkMultiMaterialMeshQuality. This is the pipeline mmmesh and
 * the fuzz target run; its output is bit-identical to that of the same stage filters chained by
 * hand with the same parameters.
 *
 * Every stage parameter is the stage filter's own, by composition: set it on GetCureFilter(),
 * GetPartitionFilter(), GetFlowFilter() (e.g. `mesh->GetFlowFilter()->SetTimeStep(0.01)`), so
 * a parameter added to a stage is available here at once. The filter sets the stages' inputs,
 * label selection and BackgroundLabel itself; a change to any stage re-executes it. The
 * setters below are shortcuts to the stages' most used parameters (ParaView's properties).
 *
 * Output ports:
 * - 0: the material multiblock of vtkMultiMaterialPartition with smoothed positions (same
 *   blocks, names and arrays), field data as vtkConstrainedGeometricFlow's output;
 * - 1: the cured label image (vtkNonManifoldCure's output: its field data holds the cure
 *   loops); the input's labels when Cure is off;
 * - 2: the quality table of vtkMultiMaterialMeshQuality (empty when ComputeQuality is off).
 *
 * With RemeshEdgeLength > 0 (and Smooth on) the flow's output is then remeshed by
 * vtkMultiMaterialRemesh (GetRemeshFilter()) and port 0 holds its output (rebuilt blocks, same
 * structure), port 2 its quality; RemeshAdaptive turns on its adaptive edge length.
 *
 * A stage's error is reported as this filter's error with the stage's message; abort and
 * progress are passed through (the cures 0-30 %, partition 30-45 %, flow 45-95 %; with the
 * remesh: flow 45-70 %, remesh 70-95 %).
 *
 * Pieces (MPI, streaming): the filter is global. It asks its input for the whole extent, piece
 * 0 of 1, no ghost levels, whatever it is asked for. Piece 0 (and a request for 1 piece) runs
 * every stage on the whole volume: ports 0 and 2 hold all the meshes and rows. Every other
 * piece p > 0 of N runs the cures (their result gives the block structure) and the stages for
 * piece p, which skip their work: port 0 gets the same blocks (names, arrays, the partition's
 * field data) with no points and no cells, port 2 the same columns with no rows. So the pieces
 * together are exactly the serial output. Port 1, the cured label image, is the whole image on
 * every piece (as vtkNonManifoldCure's output).
 *
 * @warning Every rank reads the whole image and runs the cures; the meshing and the flow are not
 * distributed yet (piece 0 does all of them).
 *
 * @sa vtkTinyRegionCure vtkNonManifoldCure vtkMultiMaterialPartition vtkConstrainedGeometricFlow
 * vtkMultiMaterialMeshQuality
 */
#ifndef vtkMultiMaterialMesh_h
#define vtkMultiMaterialMesh_h

#include "MultiMaterialFiltersModule.h" // For export macro
#include "vtkMultiBlockDataSetAlgorithm.h"
#include "vtkNew.h" // For vtkNew

class vtkConstrainedGeometricFlow;
class vtkImageData;
class vtkMultiMaterialMeshQuality;
class vtkMultiMaterialPartition;
class vtkMultiMaterialRemesh;
class vtkNonManifoldCure;
class vtkTable;

class MULTIMATERIALFILTERS_EXPORT vtkMultiMaterialMesh : public vtkMultiBlockDataSetAlgorithm
{
public:
  static vtkMultiMaterialMesh* New();
  vtkTypeMacro(vtkMultiMaterialMesh, vtkMultiBlockDataSetAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The stage filters this filter runs; set their parameters here. Never null.
  vtkNonManifoldCure* GetCureFilter();
  vtkMultiMaterialPartition* GetPartitionFilter();
  vtkConstrainedGeometricFlow* GetFlowFilter();
  vtkMultiMaterialMeshQuality* GetQualityFilter();
  vtkMultiMaterialRemesh* GetRemeshFilter();
  ///@}

  ///@{
  /// Run the cures. Default on; off meshes the labels as they are.
  vtkSetMacro(Cure, bool);
  vtkGetMacro(Cure, bool);
  vtkBooleanMacro(Cure, bool);
  ///@}

  ///@{
  /// Run the flow. Default on; off outputs the partition's voxel-face meshes.
  vtkSetMacro(Smooth, bool);
  vtkGetMacro(Smooth, bool);
  vtkBooleanMacro(Smooth, bool);
  ///@}

  ///@{
  /// Remesh the flow's output with vtkMultiMaterialRemesh at this target edge length, in voxels
  /// (0: no remeshing; values in (0, 0.5) count as 0.5). Needs Smooth on. Default 0 (off);
  /// range [0, 100].
  vtkSetClampMacro(RemeshEdgeLength, double, 0.0, 100.0);
  vtkGetMacro(RemeshEdgeLength, double);
  ///@}

  ///@{
  /// With RemeshEdgeLength > 0: the remesh's adaptive edge length (vtkMultiMaterialRemesh's
  /// Adaptive: RemeshEdgeLength is the longest, the local length follows curvature and local
  /// feature size; `mmmesh --edge-length L --adaptive`). Ignored when RemeshEdgeLength is 0.
  /// Default off. Like RemeshEdgeLength, it is set on GetRemeshFilter() at every execution,
  /// which overrides that filter's own Adaptive.
  vtkSetMacro(RemeshAdaptive, bool);
  vtkGetMacro(RemeshAdaptive, bool);
  vtkBooleanMacro(RemeshAdaptive, bool);
  ///@}

  ///@{
  /// Fill output port 2 with the quality table. Default on.
  vtkSetMacro(ComputeQuality, bool);
  vtkGetMacro(ComputeQuality, bool);
  vtkBooleanMacro(ComputeQuality, bool);
  ///@}

  ///@{
  /// The background label of every stage. Default 0.
  vtkSetMacro(BackgroundLabel, vtkTypeInt64);
  vtkGetMacro(BackgroundLabel, vtkTypeInt64);
  ///@}

  ///@{
  /// Shortcut: the cure filter's MinimumRegionSize (64 here; 1 disables the tiny-region cure).
  void SetMinimumRegionSize(vtkIdType size);
  vtkIdType GetMinimumRegionSize();
  ///@}

  ///@{
  /// Shortcut: the flow filter's NumberOfIterations. Default 8; range [0, 10000].
  void SetNumberOfIterations(int n);
  int GetNumberOfIterations();
  ///@}

  ///@{
  /// Shortcut: the partition filter's IncludeBackground. Default off.
  void SetIncludeBackground(bool include);
  bool GetIncludeBackground();
  void IncludeBackgroundOn() { this->SetIncludeBackground(true); }
  void IncludeBackgroundOff() { this->SetIncludeBackground(false); }
  ///@}

  ///@{
  /// Shortcut: the partition filter's LabelTableFileName (names and colours of the materials:
  /// a label table file, or several separated by ';'). Default empty: no table.
  void SetLabelTableFileName(const char* files);
  const char* GetLabelTableFileName();
  ///@}

  /// Output port 1: the cured label image.
  vtkImageData* GetCuredLabels();
  /// Output port 2: the quality table.
  vtkTable* GetQuality();

  ///@{
  /// Wall time of each stage in the last execution, seconds (0 for a stage that did not run).
  vtkGetMacro(CureTime, double);
  vtkGetMacro(PartitionTime, double);
  vtkGetMacro(FlowTime, double);
  vtkGetMacro(RemeshTime, double);
  vtkGetMacro(QualityTime, double);
  ///@}

  /// Also the stages' modification times (but not this filter's own setting of their inputs).
  vtkMTimeType GetMTime() override;

protected:
  vtkMultiMaterialMesh();
  ~vtkMultiMaterialMesh() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  /// The pipeline is global: the whole input extent, whatever piece or extent is asked for.
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  bool Cure = true;
  bool Smooth = true;
  bool ComputeQuality = true;
  double RemeshEdgeLength = 0;
  bool RemeshAdaptive = false;
  vtkTypeInt64 BackgroundLabel = 0;
  double CureTime = 0;
  double PartitionTime = 0;
  double FlowTime = 0;
  double RemeshTime = 0;
  double QualityTime = 0;

private:
  vtkMultiMaterialMesh(const vtkMultiMaterialMesh&) = delete;
  void operator=(const vtkMultiMaterialMesh&) = delete;
  /// Run one stage: progress mapped to [lo, hi], abort passed on, errors reported as ours;
  /// updated for piece `piece` of `pieces` when pieces > 1, else whole.
  bool RunStage(
    vtkAlgorithm* stage, double lo, double hi, double& seconds, int piece = 0, int pieces = 1);
  vtkMTimeType StagesMTime();

  vtkNew<vtkNonManifoldCure> CureFilter;
  vtkNew<vtkMultiMaterialPartition> PartitionFilter;
  vtkNew<vtkConstrainedGeometricFlow> FlowFilter;
  vtkNew<vtkMultiMaterialMeshQuality> QualityFilter;
  vtkNew<vtkMultiMaterialRemesh> RemeshFilter;
  /// The stages' latest modification time once RequestData had set them up: later changes are
  /// the user's.
  vtkMTimeType StageSetUpTime = 0;
};

#endif
