// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmIO.h
 * @brief Files in and out: reading a label volume safely, writing the meshes and the cured
 * labels. mmmesh, the fuzz target and the tests share this code.
 *
 * Reading (mmReadLabelVolume): the reader comes from the file's extension (.nii .nii.gz .mha
 * .mhd .vti .nrrd). A NIfTI header is checked before VTK's reader sees it (mmNiftiCheck.h); the
 * whole extent in the header is refused above a limit before any voxel is allocated; the read
 * runs under an address-space cap (what is mapped plus 2 GB plus 64 bytes per point of that
 * extent; not under AddressSanitizer), so a corrupt file that claims gigabytes fails at once. Every
 * failure is one line, "cannot read 'FILE': reason".
 *
 * Writing: a `.vtm` (one `.vtp` piece per material, written in parallel, the same bytes as
 * vtkXMLMultiBlockDataWriter's) or a directory of `material_NAME.FORMAT` files, the format one
 * row of a table (vtp, stl, ply, obj); NAME is the block name sanitised (mmSanitizeFileName),
 * with `_LABEL` appended when two names give the same file name (also in case only). Blocks with
 * field data "Color" (a label table's) get it as PLY vertex colours and as an OBJ material (a
 * `.mtl` beside the `.obj`, named in its `mtllib` / `usemtl` lines). The mesh XML files are inline binary with LZ4 compression
 * (mmSetXMLWriterDefaults): Debian 12's expat update makes ParaView 5.11's readers reject large
 * appended sections, and LZ4 writes about 4 times faster than zlib level 1. The cured-label .vti
 * is inline binary with VTK's default zlib compression.
 */
#ifndef mmIO_h
#define mmIO_h

#include "MultiMaterialFiltersModule.h" // For export macro
#include "vtkCommand.h"                 // For vtkCommand
#include "vtkSmartPointer.h"            // For vtkSmartPointer

#include <string> // For std::string

class vtkAlgorithm;
class vtkImageData;
class vtkMultiBlockDataSet;
class vtkXMLWriter;
class mmOutputFiles;

/// Limits of mmReadLabelVolume, checked on the header before the voxels are read.
struct mmReadLimits
{
  long long MaximumPoints = 2147483647; ///< More points in the whole extent: refused.
  int MaximumAxis = 0;                  ///< More points along an axis: refused (0: no limit).
  bool CapAddressSpace = true;          ///< Cap the address space during the read.
};

/**
 * Read the label volume `file`. Returns the image, or null with a one-line reason in `error`
 * (no such file, unsupported extension, corrupt NIfTI header, extent beyond `limits`, a read
 * that asks for more memory than the extent needs, a reader's error, no label scalars).
 */
MULTIMATERIALFILTERS_EXPORT vtkSmartPointer<vtkImageData> mmReadLabelVolume(
  const std::string& file, std::string& error, const mmReadLimits& limits = mmReadLimits());

/// The same checks around a reader already set up (e.g. one reading from memory); `name` is the
/// file name in messages.
MULTIMATERIALFILTERS_EXPORT vtkSmartPointer<vtkImageData> mmReadLabelVolume(vtkAlgorithm* reader,
  const std::string& name, std::string& error, const mmReadLimits& limits = mmReadLimits());

/// The extensions mmReadLabelVolume reads, for messages: ".nii .nii.gz .mha .mhd .vti .nrrd".
MULTIMATERIALFILTERS_EXPORT std::string mmLabelVolumeExtensions();

/// True when `format` names a per-material mesh format (a row of the writer table).
MULTIMATERIALFILTERS_EXPORT bool mmIsMeshFormat(const std::string& format);
/// The per-material formats for messages: "vtp, stl, ply or obj".
MULTIMATERIALFILTERS_EXPORT std::string mmMeshFormatList();

/**
 * Write the material blocks: `output` ending in .vtm gets a multiblock file and its pieces
 * (mmWriteVtm; `format` must be empty), any other name is a directory (created if missing) of
 * one `material_NAME.FORMAT` file per block, `format` empty meaning vtp. Every file is staged
 * in `files` (see mmOutputFiles: nothing appears before its Commit). Returns false with a
 * one-line reason ("no space left on device while writing 'FILE'" on a full disk).
 */
MULTIMATERIALFILTERS_EXPORT bool mmWriteMeshes(vtkMultiBlockDataSet* meshes,
  const std::string& output, const std::string& format, mmOutputFiles& files, std::string& error);
/// mmWriteMeshes with a set of its own, committed when every file is written.
MULTIMATERIALFILTERS_EXPORT bool mmWriteMeshes(vtkMultiBlockDataSet* meshes,
  const std::string& output, const std::string& format, std::string& error);

/**
 * The .vtm writer: VTK's vtkXMLMultiBlockDataWriter writes the collection as always (to a
 * string), its pieces are written in parallel (mm::SetNumberOfThreads), largest first, each by
 * a writer set up as the multiblock writer sets up its own, so the bytes are those VTK writes
 * sequentially. The collection is staged `last`: it appears after its pieces. An empty
 * multiblock gives a valid empty collection (VTK writes nothing for one).
 */
MULTIMATERIALFILTERS_EXPORT bool mmWriteVtm(
  vtkMultiBlockDataSet* meshes, const std::string& file, mmOutputFiles& files, std::string& error);
/// mmWriteVtm with a set of its own, committed when every file is written.
MULTIMATERIALFILTERS_EXPORT bool mmWriteVtm(
  vtkMultiBlockDataSet* meshes, const std::string& file, std::string& error);

/// The settings of every XML file written here: inline binary, LZ4.
MULTIMATERIALFILTERS_EXPORT void mmSetXMLWriterDefaults(vtkXMLWriter* writer);

/// True when `file` ends in an extension mmWriteLabelVolume writes (.vti, .nii, .nii.gz).
MULTIMATERIALFILTERS_EXPORT bool mmIsLabelVolumeOutput(const std::string& file);
/// Write a (cured) label volume as .vti or NIfTI, staged in `files`. Returns false with a
/// one-line reason.
MULTIMATERIALFILTERS_EXPORT bool mmWriteLabelVolume(
  vtkImageData* image, const std::string& file, mmOutputFiles& files, std::string& error);
/// mmWriteLabelVolume with a set of its own, committed when the file is written.
MULTIMATERIALFILTERS_EXPORT bool mmWriteLabelVolume(
  vtkImageData* image, const std::string& file, std::string& error);

/// True when the library is built with AddressSanitizer (no address-space cap then; mmmesh
/// does not re-execute itself for huge pages either).
MULTIMATERIALFILTERS_EXPORT bool mmBuiltWithAddressSanitizer();

/// Case-insensitive suffix test.
MULTIMATERIALFILTERS_EXPORT bool mmEndsWith(const std::string& s, const std::string& suffix);

/**
 * Keeps the first error message of the objects it observes, as its text only (VTK's "ERROR: In
 * file, line N\nclass (ptr): " prefix removed, one line). Observing an object keeps its errors
 * off the output window.
 */
class MULTIMATERIALFILTERS_EXPORT mmErrorCatcher : public vtkCommand
{
public:
  static mmErrorCatcher* New() { return new mmErrorCatcher; }
  void Execute(vtkObject*, unsigned long event, void* data) override;
  /// Observe the errors of `algorithm` and of its executive.
  void Watch(vtkAlgorithm* algorithm);
  std::string Message;
};

#endif
