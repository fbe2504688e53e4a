// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmVTKStatistics.h
 * @brief Private: the cure statistics (the paper's Table 1) as field data and as a vtkTable.
 *
 * Two tables, each row one loop: "tiny" rows (Iteration, Loop, Threshold, Regions,
 * RegionsRemoved, VoxelsRelabelled) and "non-manifold" rows (Iteration, Loop,
 * NonManifoldVertices, NonManifoldEdges, VoxelsRelabelled). Field data array names are the
 * column names prefixed by "TinyRegion" / "NonManifold".
 */
#ifndef mmVTKStatistics_h
#define mmVTKStatistics_h

#include "Kernels/mmGeometricFlow.h"
#include "Kernels/mmMeshChecks.h"
#include "Kernels/mmVoxelCures.h"

class vtkFieldData;
class vtkTable;

/// Fill the tiny-region loop table (cleared first).
void mmTinyRegionTable(const mm::CureResult& r, vtkTable* table);
/// Fill the non-manifold loop table (cleared first).
void mmNonManifoldTable(const mm::CureResult& r, vtkTable* table);
/// Add the columns of a table to field data, each name prefixed.
void mmAddTableToFieldData(vtkTable* table, const char* prefix, vtkFieldData* fd);

/// The flow's figures as one-value field data arrays: FlowIterations, RejectedMoves,
/// IntersectionRepairs, RemainingIntersections, MaximumRelativeVolumeError,
/// MaximumDisplacementVoxels.
void mmAddFlowFigures(vtkFieldData* fd, const mm::FlowResult& r);

/// A quality summary as field data: MinimumAngle, MedianMinimumAngle, ShareBelow25Degrees,
/// MinimumRadiusRatio, MeanRadiusRatio (one value each) and MinimumAngleHistogram (its bins),
/// each name followed by `suffix` ("Before", "After"), replacing arrays of the same names.
void mmAddQuality(vtkFieldData* fd, const mm::QualitySummary& q, const char* suffix);

/// Set a one-value double array `name` in field data (replacing one of the same name).
void mmSetScalar(vtkFieldData* fd, const char* name, double value);

#endif
