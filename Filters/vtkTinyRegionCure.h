// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkTinyRegionCure
 * @brief   Remove every 6-connected label region smaller than a size (voxel cluster growing).
 *
 * The paper's section 4.1 ("Quality partitioned meshing of multi-material objects"): the
 * 6-connected regions of every label, the background included, are computed; a region smaller
 * than the current threshold is absorbed voxel by voxel: each of its voxels takes the label most
 * frequent among its 6 neighbours outside the region (ties: the smallest label), layer by layer
 * until the region is gone. Thresholds grow geometrically, 2, 4, 8, ... up to
 * MinimumRegionSize. Absorbed voxels always join an adjacent region, so no hole or void appears.
 *
 * Labels: the array chosen with SetInputArrayToProcess(0, 0, 0, association, name), point data
 * (each grid point is the centre of its voxel) or cell data (each cell is a voxel); any integral
 * type, one component. Without a selection the active point scalars, then cell scalars, are used.
 * Float or multi-component arrays are an error.
 *
 * Output: the input's structure and every other array unchanged; the label array replaced by
 * the cured one (same name, same type). Field data "TinyRegion*" arrays hold one row per loop
 * (Iteration, Loop, Threshold, Regions, RegionsRemoved, VoxelsRelabelled); the same table is
 * returned by GetLoopStatistics().
 *
 * @warning A region whose label fills the whole image cannot be absorbed and is kept.
 * @sa vtkNonManifoldCure vtkMultiMaterialPartition
 */
#ifndef vtkTinyRegionCure_h
#define vtkTinyRegionCure_h

#include "MultiMaterialFiltersModule.h" // For export macro
#include "vtkImageAlgorithm.h"
#include "vtkNew.h" // For vtkNew

class vtkTable;

class MULTIMATERIALFILTERS_EXPORT vtkTinyRegionCure : public vtkImageAlgorithm
{
public:
  static vtkTinyRegionCure* New();
  vtkTypeMacro(vtkTinyRegionCure, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Regions with fewer voxels than this are removed. Default 64; range [1, 2^62]; 1 disables the
   * cure.
   */
  vtkSetClampMacro(MinimumRegionSize, vtkIdType, 1, VTK_ID_MAX);
  vtkGetMacro(MinimumRegionSize, vtkIdType);
  ///@}

  ///@{
  /**
   * Keep the largest region of every label even when it is smaller than MinimumRegionSize, so
   * that no material silently disappears. Default on.
   */
  vtkSetMacro(KeepLargestRegion, bool);
  vtkGetMacro(KeepLargestRegion, bool);
  vtkBooleanMacro(KeepLargestRegion, bool);
  ///@}

  ///@{
  /// The background label; a material like the others for this cure. Default 0.
  vtkSetMacro(BackgroundLabel, vtkTypeInt64);
  vtkGetMacro(BackgroundLabel, vtkTypeInt64);
  ///@}

  /// One row per loop of the last execution (see the class documentation).
  vtkTable* GetLoopStatistics();
  /// Voxels whose label changed in the last execution.
  vtkGetMacro(NumberOfVoxelsRelabelled, vtkIdType);
  /// 6-connected regions (all labels) after the last execution.
  vtkGetMacro(NumberOfRegions, vtkIdType);

protected:
  vtkTinyRegionCure();
  ~vtkTinyRegionCure() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  /// The cure is global: the whole input extent, whatever piece or extent is asked for.
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  vtkIdType MinimumRegionSize = 64;
  bool KeepLargestRegion = true;
  vtkTypeInt64 BackgroundLabel = 0;
  vtkIdType NumberOfVoxelsRelabelled = 0;
  vtkIdType NumberOfRegions = 0;
  vtkNew<vtkTable> LoopStatistics;

private:
  vtkTinyRegionCure(const vtkTinyRegionCure&) = delete;
  void operator=(const vtkTinyRegionCure&) = delete;
};

#endif
