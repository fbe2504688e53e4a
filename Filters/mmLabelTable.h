// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmLabelTable.h
 * @brief Label tables: a name and a colour per label value, read from the files atlases come
 * with. Plain C++ (no VTK); vtkMultiMaterialPartition and mmmesh use it.
 *
 * Formats, recognised by content (never by extension):
 * - MRIcron names (`aal.nii.txt`): lines `ID NAME [anything]`, e.g. `1 Precentral_L 2001`;
 * - MRIcron colour table (`*.lut`): 768 bytes, 256 red, then 256 green, then 256 blue bytes,
 *   the index being the label value (colours only, no names);
 * - ITK-SNAP label descriptions: lines `IDX R G B A VIS MSH-VIS "LABEL"`;
 * - FreeSurfer `FreeSurferColorLUT.txt` and 3D Slicer colour tables (`.ctbl`, `.txt`): lines
 *   `ID NAME R G B A` (the alpha is ignored).
 * Text formats: `#` starts a comment line, blank lines are skipped, CRLF and a UTF-8 byte order
 * mark are accepted. The first data line decides the format.
 *
 * Nothing here fails hard: a bad table (no such file, unknown format, duplicate ids, lines that
 * do not parse) gives one-line warnings and as much of the table as could be read.
 */
#ifndef mmLabelTable_h
#define mmLabelTable_h

#include "MultiMaterialFiltersModule.h" // For export macro

#include <array>  // For std::array
#include <map>    // For std::map
#include <string> // For std::string
#include <vector> // For std::vector

/// One entry per label value: a name, a colour, or both.
struct mmLabelTable
{
  struct Entry
  {
    std::string Name;
    bool HasName = false;
    std::array<unsigned char, 3> Color{ { 0, 0, 0 } }; ///< RGB, 0-255
    bool HasColor = false;
  };
  std::map<long long, Entry> Entries;
  /// The files read into this table, in order.
  std::vector<std::string> Files;

  bool Empty() const { return this->Entries.empty(); }
  /// The entry of `label`, or null.
  const Entry* Find(long long label) const;
};

enum class mmLabelTableFormat
{
  Unknown,
  MRIcronNames, ///< ID NAME [extra]
  MRIcronLut,   ///< 768-byte binary colour table
  ITKSnap,      ///< IDX R G B A VIS MSH "LABEL"
  FreeSurfer    ///< ID NAME R G B A (FreeSurfer, 3D Slicer)
};

/// "MRIcron names", "MRIcron LUT", "ITK-SNAP", "FreeSurfer/Slicer", "unknown".
MULTIMATERIALFILTERS_EXPORT const char* mmLabelTableFormatName(mmLabelTableFormat format);

/**
 * Parse the bytes of a label table (`name` is the file name in warnings). Entries are added to
 * `table` where it has none for the id yet (a name to an id without a name, a colour to an id
 * without a colour), so several tables combine, the first one's winning. Returns false (with a
 * warning) when nothing could be read: unknown format, empty table.
 */
MULTIMATERIALFILTERS_EXPORT bool mmParseLabelTable(const std::string& bytes,
  const std::string& name, mmLabelTable& table, std::vector<std::string>& warnings,
  mmLabelTableFormat* format = nullptr);

/// mmParseLabelTable on the file `path` (at most 64 MB; larger files are refused with a
/// warning); `path` is appended to table.Files when something was read.
MULTIMATERIALFILTERS_EXPORT bool mmReadLabelTable(const std::string& path, mmLabelTable& table,
  std::vector<std::string>& warnings, mmLabelTableFormat* format = nullptr);

/// Read `files` separated by ';' (e.g. "aal.nii.txt;aal.nii.lut") into one table, the first
/// file's names and colours winning. Returns true when any was read.
MULTIMATERIALFILTERS_EXPORT bool mmReadLabelTables(
  const std::string& files, mmLabelTable& table, std::vector<std::string>& warnings);

/**
 * The label tables next to a volume, in the order to read them: for `DIR/X.nii.gz` the first
 * existing of `DIR/X.nii.txt`, `DIR/X.txt` (names, maybe colours), then the first existing of
 * `DIR/X.nii.lut`, `DIR/X.lut` (colours). Any volume extension works the same (`X.vti` ->
 * `X.vti.txt`, `X.txt`, ...). Empty when there are none.
 */
MULTIMATERIALFILTERS_EXPORT std::vector<std::string> mmFindLabelTables(const std::string& volume);

/**
 * A deterministic categorical colour for a label without one: hues spaced by the golden angle
 * over the label value (so consecutive labels get far-apart hues), with three alternating
 * lightness levels. Never black or white; the same label always gets the same colour.
 */
MULTIMATERIALFILTERS_EXPORT std::array<unsigned char, 3> mmCategoricalColor(long long label);

/// `name` made safe as a file name: characters other than letters, digits, '-', '_' and '.'
/// become '_', a leading '.' becomes '_'; an empty name gives "_".
MULTIMATERIALFILTERS_EXPORT std::string mmSanitizeFileName(const std::string& name);

#endif
