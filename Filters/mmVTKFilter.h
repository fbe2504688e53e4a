// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmVTKFilter.h
 * @brief Private: what the module's filters do the same way, as TTK's ttkAlgorithm holds it for
 * its filters: fetch the label array chosen by SetInputArrayToProcess(0, ...), adapt a kernel's
 * progress callback to UpdateProgress and the abort flag, and the cure filters' common request.
 * Plain functions on vtkAlgorithm, so filters of any VTK superclass use them.
 */
#ifndef mmVTKFilter_h
#define mmVTKFilter_h

#include "Kernels/mmGrid.h"       // For mm::ProgressFunction
#include "Kernels/mmVoxelCures.h" // For mm::CureParameters, mm::CureResult

#include <string> // For std::string

class vtkAlgorithm;
class vtkDataArray;
class vtkImageData;
class vtkInformation;
class vtkInformationVector;
struct mmLabelField;

/**
 * Whether `self`'s SetInputArrayToProcess(0, ...) asks for point or cell data (or names no
 * association): only then may the filter call GetInputArrayToProcess on an image. Another
 * association (a stale ParaView default such as ROWS, 'BoundaryEdges', from a table filter)
 * would make VTK raise an error there; the filter passes a null array instead and
 * mmGetSelectedLabels falls back to the obvious label array with a warning.
 */
bool mmSelectsPointOrCellData(vtkAlgorithm* self);

/**
 * The labels of `image` chosen by `self`'s SetInputArrayToProcess(0, ...): `array` and
 * `association` are what `self->GetInputArrayToProcess(0, inputVector, association)` returned
 * (protected in vtkAlgorithm, so the filter fetches them), the requested name comes from
 * `self`'s input array information. mmGetLabels with a one-line reason on failure.
 */
bool mmGetSelectedLabels(vtkAlgorithm* self, vtkDataArray* array, int association,
  vtkImageData* image, long long backgroundLabel, mmLabelField& field, std::string& error);

/**
 * A kernel's progress callback for `self`: a kernel fraction f is reported as
 * UpdateProgress(lo + (hi - lo) f); the kernel is asked to stop when `self` is aborted, and
 * `*aborted` (if given) says whether it was.
 */
mm::ProgressFunction mmProgress(
  vtkAlgorithm* self, double lo = 0.0, double hi = 1.0, bool* aborted = nullptr);

/**
 * For a global step: ask the input (port 0) for all of it, whatever piece or sub-extent the
 * consumer asked for, so that the result does not depend on the request: piece 0 of 1, no ghost
 * levels, and the whole extent when the input is structured (an image). An image output keeps
 * the whole extent (the executive hands the consumer what it asked for).
 */
int mmRequestWholeInputExtent(vtkInformationVector** inputVector);

/**
 * The piece asked of `self`'s output: UPDATE_PIECE_NUMBER of the output port the request came
 * from (vtkExecutive::FROM_OUTPUT_PORT, else port 0), 0 when the request is for 1 piece or has
 * no piece. The global steps compute their whole result in piece 0 and give every other piece
 * the same block structure with empty datasets, so the pieces together are the serial result.
 * `numberOfPieces` (if given) gets that port's UPDATE_NUMBER_OF_PIECES (1 when the piece is 0).
 */
int mmOutputPiece(
  vtkInformation* request, vtkInformationVector* outputVector, int* numberOfPieces = nullptr);

/**
 * The cure filters' RequestData up to their statistics: the output image (port 0) becomes a
 * shallow copy of the input with the labels chosen by `array` / `association` (what
 * `self->GetInputArrayToProcess(0, inputVector, association)` returned) cured by
 * mm::CureLabels(p), with progress (named `progressText`) and abort. Returns 0 after reporting
 * invalid input or a failed cure as `self`'s error (output emptied), 1 when there is nothing
 * more to do (an empty image, an abort: output emptied), 2 when `result` is a finished cure.
 * Labels of the input left with no voxel (mm::CureResult::VanishedLabels) are named in
 * warnings and in the output's field data: `VanishedLabels` (their values, the label array's
 * type) and `VanishedLabelReasons` (one line each).
 */
int mmCureRequest(vtkAlgorithm* self, vtkDataArray* array, int association,
  vtkInformationVector** inputVector, vtkInformationVector* outputVector, long long background,
  const mm::CureParameters& p, const char* progressText, mm::CureResult& result);

#endif
