// SPDX-License-Identifier: BSD-3-Clause
#include "mmNiftiCheck.h"

#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

std::string mmCheckNiftiHeader(const std::string& file)
{
  gzFile f = gzopen(file.c_str(), "rb");
  if (!f)
    return "cannot open the file";
  unsigned char h[540];
  const int n = gzread(f, h, sizeof(h));
  gzclose(f);
  if (n < 348)
    return "too short for a NIfTI header (" + std::to_string(n < 0 ? 0 : n) + " bytes)";
  bool swap = false;
  auto u32 = [&](int off)
  {
    std::uint32_t v;
    std::memcpy(&v, h + off, 4);
    return swap ? __builtin_bswap32(v) : v;
  };
  auto i16 = [&](int off)
  {
    std::uint16_t v;
    std::memcpy(&v, h + off, 2);
    return static_cast<std::int16_t>(swap ? __builtin_bswap16(v) : v);
  };
  auto i64 = [&](int off)
  {
    std::uint64_t v;
    std::memcpy(&v, h + off, 8);
    return static_cast<std::int64_t>(swap ? __builtin_bswap64(v) : v);
  };
  auto f32 = [&](int off)
  {
    const std::uint32_t v = u32(off);
    float x;
    std::memcpy(&x, &v, 4);
    return x;
  };
  std::uint32_t size = u32(0);
  if (size != 348 && size != 540)
  {
    swap = true;
    size = u32(0);
  }
  if (size != 348 && size != 540)
    return "not a NIfTI file (header size field " + std::to_string(u32(0)) +
      ", expected 348 or 540)";
  std::int64_t dim[8];
  int datatype, bitpix;
  double offset;
  if (size == 348)
  {
    if (std::memcmp(h + 344, "n+1\0", 4) != 0)
      return "not a single-file NIfTI-1 file (no \"n+1\" magic)";
    for (int a = 0; a < 8; ++a)
      dim[a] = i16(40 + 2 * a);
    datatype = i16(70);
    bitpix = i16(72);
    offset = f32(108);
  }
  else
  {
    if (n < 540)
      return "too short for a NIfTI-2 header (" + std::to_string(n) + " bytes)";
    if (std::memcmp(h + 4, "n+2\0\r\n\032\n", 8) != 0)
      return "not a single-file NIfTI-2 file (no \"n+2\" magic)";
    datatype = i16(12);
    bitpix = i16(14);
    for (int a = 0; a < 8; ++a)
      dim[a] = i64(16 + 8 * a);
    offset = static_cast<double>(i64(168));
  }
  if (dim[0] < 1 || dim[0] > 7)
    return "corrupt NIfTI header: dim[0] is " + std::to_string(dim[0]) + " (1 to 7 allowed)";
  for (int a = 1; a <= dim[0]; ++a)
    if (dim[a] < 1)
      return "corrupt NIfTI header: dim[" + std::to_string(a) + "] is " + std::to_string(dim[a]);
  static const int known[][2] = { { 2, 8 }, { 4, 16 }, { 8, 32 }, { 16, 32 }, { 32, 64 },
    { 64, 64 }, { 128, 24 }, { 256, 8 }, { 512, 16 }, { 768, 32 }, { 1024, 64 }, { 1280, 64 },
    { 1536, 128 }, { 1792, 128 }, { 2048, 256 }, { 2304, 32 } };
  bool typeKnown = false, bitsMatch = false;
  for (const auto& k : known)
    if (k[0] == datatype)
    {
      typeKnown = true;
      bitsMatch = k[1] == bitpix;
    }
  if (!typeKnown)
    return "corrupt NIfTI header: unknown datatype " + std::to_string(datatype);
  if (!bitsMatch)
    return "corrupt NIfTI header: bitpix " + std::to_string(bitpix) + " does not match datatype " +
      std::to_string(datatype);
  if (!std::isfinite(offset) || offset < size + 4.0 || offset > 1e15)
    return "corrupt NIfTI header: data offset " + std::to_string(offset);
  return std::string();
}
