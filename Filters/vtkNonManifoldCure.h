// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkNonManifoldCure
 * @brief   Relabel voxels until every label's voxel surface is a 2-manifold.
 *
 * The paper's section 4.2. For every label L, the background included and the image's outside
 * counting as background, an edge of the voxel lattice is non-manifold for L when exactly two of
 * its 4 voxels are L and they are diagonal; a vertex is non-manifold for L when its 8 voxels hold
 * both L and non-L voxels and the L voxels, or the non-L voxels, are not one face-connected group
 * within the 8. This covers the paper's four cases of Fig. 3, their complements and their
 * multi-label variants.
 *
 * Cure: each non-manifold configuration gets one voxel relabelled. For JoinLoops loops the
 * voxel and label are those that best join the disconnected pair (the paper's rule) while
 * creating the fewest new problems nearby; ties are broken by a hash of Seed (the paper picks at
 * random). After that, a monotone rule only moves voxels to labels of higher priority (the
 * background first, then by voxel count), which bounds the number of changes per voxel and so
 * guarantees termination. Reaching MaximumLoops anyway is reported as an error.
 *
 * When MinimumRegionSize > 1, the filter alternates with the tiny-region cure of
 * vtkTinyRegionCure (same parameters) until both hold, as the paper does: the result has no
 * region below the size (but the kept largest region of each label, see KeepLargestRegion) and
 * no non-manifold element.
 *
 * Labels: as vtkTinyRegionCure (SetInputArrayToProcess(0, ...), point or cell data, integral).
 *
 * Output: the input with the label array replaced. Field data "NonManifold*" arrays (Iteration,
 * Loop, NonManifoldVertices, NonManifoldEdges, VoxelsRelabelled) and, when alternating,
 * "TinyRegion*" arrays, one row per loop: the paper's Table 1.
 *
 * @sa vtkTinyRegionCure vtkMultiMaterialPartition
 */
#ifndef vtkNonManifoldCure_h
#define vtkNonManifoldCure_h

#include "MultiMaterialFiltersModule.h" // For export macro
#include "vtkImageAlgorithm.h"
#include "vtkNew.h" // For vtkNew

class vtkTable;

class MULTIMATERIALFILTERS_EXPORT vtkNonManifoldCure : public vtkImageAlgorithm
{
public:
  static vtkNonManifoldCure* New();
  vtkTypeMacro(vtkNonManifoldCure, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Seed of the deterministic choice among equally good relabellings. Default 0.
  vtkSetMacro(Seed, unsigned int);
  vtkGetMacro(Seed, unsigned int);
  ///@}

  ///@{
  /// Loops of the paper's joining rule before the monotone rule. Default 16; range [0, 1000].
  vtkSetClampMacro(JoinLoops, int, 0, 1000);
  vtkGetMacro(JoinLoops, int);
  ///@}

  ///@{
  /// Cap on cure loops; reaching it is an error. Default 100000; range [1, VTK_INT_MAX].
  vtkSetClampMacro(MaximumLoops, int, 1, VTK_INT_MAX);
  vtkGetMacro(MaximumLoops, int);
  ///@}

  ///@{
  /**
   * Alternate with the tiny-region cure for this size (voxels) until both hold. Default 1: no
   * tiny-region cure. Range [1, 2^62].
   */
  vtkSetClampMacro(MinimumRegionSize, vtkIdType, 1, VTK_ID_MAX);
  vtkGetMacro(MinimumRegionSize, vtkIdType);
  ///@}

  ///@{
  /// When alternating: keep the largest region of every label. Default on.
  vtkSetMacro(KeepLargestRegion, bool);
  vtkGetMacro(KeepLargestRegion, bool);
  vtkBooleanMacro(KeepLargestRegion, bool);
  ///@}

  ///@{
  /// The background label (also the label of the image's outside). Default 0.
  vtkSetMacro(BackgroundLabel, vtkTypeInt64);
  vtkGetMacro(BackgroundLabel, vtkTypeInt64);
  ///@}

  /// Non-manifold loops of the last execution (Iteration, Loop, vertices, edges, relabelled).
  vtkTable* GetNonManifoldStatistics();
  /// Tiny-region loops of the last execution (empty unless alternating).
  vtkTable* GetTinyRegionStatistics();
  /// Outer iterations (tiny + non-manifold) of the last execution.
  vtkGetMacro(NumberOfIterations, int);
  /// Voxels whose label differs from the input's after the last execution.
  vtkGetMacro(NumberOfVoxelsRelabelled, vtkIdType);
  /// Non-manifold vertices / edges found in the input.
  vtkGetMacro(InitialNonManifoldVertices, vtkIdType);
  vtkGetMacro(InitialNonManifoldEdges, vtkIdType);

protected:
  vtkNonManifoldCure();
  ~vtkNonManifoldCure() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  /// The cure is global: the whole input extent, whatever piece or extent is asked for.
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  unsigned int Seed = 0;
  int JoinLoops = 16;
  int MaximumLoops = 100000;
  vtkIdType MinimumRegionSize = 1;
  bool KeepLargestRegion = true;
  vtkTypeInt64 BackgroundLabel = 0;

  int NumberOfIterations = 0;
  vtkIdType NumberOfVoxelsRelabelled = 0;
  vtkIdType InitialNonManifoldVertices = 0;
  vtkIdType InitialNonManifoldEdges = 0;
  vtkNew<vtkTable> NonManifoldStatistics;
  vtkNew<vtkTable> TinyRegionStatistics;

private:
  vtkNonManifoldCure(const vtkNonManifoldCure&) = delete;
  void operator=(const vtkNonManifoldCure&) = delete;
};

#endif
