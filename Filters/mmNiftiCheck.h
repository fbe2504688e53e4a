// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmNiftiCheck.h
 * @brief A plausibility check of a NIfTI-1 / NIfTI-2 header before VTK's reader sees it.
 *
 * Debian 12's vtkNIFTIImageReader (VTK 9.1, ParaView 5.11) crashes (SIGBUS / SIGSEGV in
 * RequestInformation) on some corrupt headers that libFuzzer found, for instance a NIfTI-1
 * header without its "n+1" magic and with an unknown datatype. mmReadLabelVolume (mmmesh, the
 * fuzz target) reads the header here first (zlib reads .nii and .nii.gz alike) and refuses what
 * the standard does not allow: a wrong header size, a missing magic, dim[0] outside 1..7, an
 * axis below 1, an unknown datatype or a bitpix that does not match it, a data offset inside
 * the header.
 * zlib is a private dependency of the module.
 */
#ifndef mmNiftiCheck_h
#define mmNiftiCheck_h

#include "MultiMaterialFiltersModule.h" // For export macro

#include <string> // For std::string

/// Empty when `file`'s header is a plausible single-file NIfTI-1 (n+1) or NIfTI-2 (n+2)
/// header, else a one-line reason.
MULTIMATERIALFILTERS_EXPORT std::string mmCheckNiftiHeader(const std::string& file);

#endif
