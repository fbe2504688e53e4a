// SPDX-License-Identifier: BSD-3-Clause
// Label tables (issue 17 item 1): every format on small hand-written files, the real MRIcron
// tables, bad tables (warnings, never a failure), auto-detection, colours, file names.
#include "mmLabelTable.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <string>
#include <unistd.h>
#include <vector>

namespace
{
std::string TempDir()
{
  static std::string dir;
  if (dir.empty())
  {
    char t[] = "/tmp/mmLabelTableXXXXXX";
    dir = mkdtemp(t);
  }
  return dir;
}

std::string WriteFile(const std::string& name, const std::string& bytes)
{
  const std::string path = TempDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

std::string Atlas(const char* name)
{
  return std::string(MM_ATLAS_DIR) + "/" + name;
}

bool Exists(const std::string& path)
{
  return access(path.c_str(), R_OK) == 0;
}

std::string Joined(const std::vector<std::string>& w)
{
  std::string s;
  for (const auto& x : w)
    s += x + "\n";
  return s;
}
} // namespace

TEST(LabelTable, MRIcronNames)
{
  mmLabelTable t;
  std::vector<std::string> w;
  mmLabelTableFormat f;
  ASSERT_TRUE(mmParseLabelTable(
    "1 Precentral_L 2001\r\n2 Precentral_R 2002\r\n\r\n", "aal.txt", t, w, &f));
  EXPECT_EQ(f, mmLabelTableFormat::MRIcronNames);
  EXPECT_TRUE(w.empty()) << Joined(w);
  ASSERT_EQ(t.Entries.size(), 2u);
  EXPECT_EQ(t.Find(1)->Name, "Precentral_L");
  EXPECT_EQ(t.Find(2)->Name, "Precentral_R");
  EXPECT_FALSE(t.Find(1)->HasColor);
  EXPECT_EQ(t.Find(3), nullptr);
  // Two columns, tabs (JHU's tables).
  mmLabelTable j;
  ASSERT_TRUE(mmParseLabelTable("0\tUnclassified\n1\tMiddle_cerebellar_peduncle\n", "j", j, w));
  EXPECT_EQ(j.Find(1)->Name, "Middle_cerebellar_peduncle");
}

TEST(LabelTable, MRIcronLut)
{
  std::string bytes(768, '\0');
  bytes[5] = char(10);         // red of 5
  bytes[256 + 5] = char(20);   // green of 5
  bytes[512 + 5] = char(250);  // blue of 5
  mmLabelTable t;
  std::vector<std::string> w;
  mmLabelTableFormat f;
  ASSERT_TRUE(mmParseLabelTable(bytes, "x.lut", t, w, &f));
  EXPECT_EQ(f, mmLabelTableFormat::MRIcronLut);
  EXPECT_TRUE(w.empty());
  EXPECT_EQ(t.Entries.size(), 256u);
  const auto* e = t.Find(5);
  ASSERT_TRUE(e && e->HasColor && !e->HasName);
  EXPECT_EQ(int(e->Color[0]), 10);
  EXPECT_EQ(int(e->Color[1]), 20);
  EXPECT_EQ(int(e->Color[2]), 250);
}

TEST(LabelTable, ITKSnap)
{
  const std::string s = "################################################\n"
                        "# ITK-SNAP Label Description File\n"
                        "#    IDX   -R-  -G-  -B-  -A--  VIS MSH  LABEL\n"
                        "    0     0    0    0        0  0  0    \"Clear Label\"\n"
                        "    1   255    0    0        1  1  1    \"Left hippocampus\"\n"
                        "   12     0  128  255      0.5  1  0    \"Label 12\"\n";
  mmLabelTable t;
  std::vector<std::string> w;
  mmLabelTableFormat f;
  ASSERT_TRUE(mmParseLabelTable(s, "snap.txt", t, w, &f));
  EXPECT_EQ(f, mmLabelTableFormat::ITKSnap);
  EXPECT_TRUE(w.empty()) << Joined(w);
  ASSERT_EQ(t.Entries.size(), 3u);
  EXPECT_EQ(t.Find(1)->Name, "Left hippocampus"); // spaces kept in the name
  EXPECT_EQ(int(t.Find(1)->Color[0]), 255);
  EXPECT_EQ(int(t.Find(12)->Color[1]), 128);
  EXPECT_TRUE(t.Find(12)->HasColor);
}

TEST(LabelTable, FreeSurferAndSlicer)
{
  const std::string fs = "#$Id: FreeSurferColorLUT.txt,v 1.70 2011/05/25 $\n"
                         "\n"
                         "#No. Label Name:                            R   G   B   A\n"
                         "\n"
                         "0   Unknown                                 0   0   0   0\n"
                         "2   Left-Cerebral-White-Matter              245 245 245 0\n"
                         "17  Left-Hippocampus                        220 216 20  0\n";
  mmLabelTable t;
  std::vector<std::string> w;
  mmLabelTableFormat f;
  ASSERT_TRUE(mmParseLabelTable(fs, "FreeSurferColorLUT.txt", t, w, &f));
  EXPECT_EQ(f, mmLabelTableFormat::FreeSurfer);
  EXPECT_TRUE(w.empty()) << Joined(w);
  EXPECT_EQ(t.Find(17)->Name, "Left-Hippocampus");
  EXPECT_EQ(int(t.Find(17)->Color[0]), 220);
  EXPECT_EQ(int(t.Find(17)->Color[2]), 20);
  const std::string ctbl = "# Color table file /tmp/GenericAnatomyColors.ctbl\n"
                           "# 3 values\n"
                           "0 background 0 0 0 0\n"
                           "1 tissue 128 174 128 255\n"
                           "2 bone 241 214 145 255\n";
  mmLabelTable s;
  ASSERT_TRUE(mmParseLabelTable(ctbl, "a.ctbl", s, w, &f));
  EXPECT_EQ(f, mmLabelTableFormat::FreeSurfer);
  EXPECT_EQ(s.Find(2)->Name, "bone");
  EXPECT_EQ(int(s.Find(1)->Color[1]), 174);
}

TEST(LabelTable, DuplicateIdsWarnAndKeepTheFirst)
{
  mmLabelTable t;
  std::vector<std::string> w;
  ASSERT_TRUE(mmParseLabelTable("1 A\n2 B\n1 C\n2 D\n", "dup.txt", t, w));
  ASSERT_EQ(w.size(), 1u) << Joined(w);
  EXPECT_NE(w[0].find("2 duplicate ids"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("id 1 at lines 1 and 3"), std::string::npos) << w[0];
  EXPECT_EQ(t.Find(1)->Name, "A");
  EXPECT_EQ(t.Find(2)->Name, "B");
}

TEST(LabelTable, UnknownFormatWarnsAndReadsNothing)
{
  std::vector<std::string> w;
  mmLabelTable t;
  mmLabelTableFormat f;
  EXPECT_FALSE(mmParseLabelTable("hello world\nthis is prose\n", "notes.txt", t, w, &f));
  EXPECT_EQ(f, mmLabelTableFormat::Unknown);
  EXPECT_TRUE(t.Empty());
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("unknown format"), std::string::npos) << w[0];
  // Binary of the wrong size.
  w.clear();
  EXPECT_FALSE(mmParseLabelTable(std::string(100, '\0'), "x.lut", t, w));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("unknown format"), std::string::npos) << w[0];
  // Comments only, empty file, missing file.
  w.clear();
  EXPECT_FALSE(mmParseLabelTable("# nothing\n", "c.txt", t, w));
  EXPECT_FALSE(mmParseLabelTable("", "e.txt", t, w));
  EXPECT_FALSE(mmReadLabelTable(TempDir() + "/no-such.txt", t, w));
  EXPECT_EQ(w.size(), 3u) << Joined(w);
  EXPECT_TRUE(t.Empty());
}

TEST(LabelTable, BadLinesAreSkippedWithAWarning)
{
  mmLabelTable t;
  std::vector<std::string> w;
  ASSERT_TRUE(mmParseLabelTable("1 A 1 2 3 0\n2 B 300 0 0 0\nthree C 1 2 3 0\n4 D 4 5 6 0\n",
    "fs.txt", t, w));
  ASSERT_EQ(w.size(), 1u) << Joined(w);
  EXPECT_NE(w[0].find("2 lines not understood as FreeSurfer/Slicer (first: line 2)"),
    std::string::npos)
    << w[0];
  EXPECT_EQ(t.Entries.size(), 2u);
}

TEST(LabelTable, CombinedFirstWins)
{
  const std::string names = WriteFile("combo.nii.txt", "1 One\n2 Two\n");
  std::string lut(768, '\0');
  lut[1] = char(200);
  lut[256 + 2] = char(100);
  lut[512 + 3] = char(50);
  const std::string colours = WriteFile("combo.nii.lut", lut);
  mmLabelTable t;
  std::vector<std::string> w;
  ASSERT_TRUE(mmReadLabelTables(names + ";" + colours, t, w));
  EXPECT_TRUE(w.empty()) << Joined(w);
  EXPECT_EQ(t.Files.size(), 2u);
  EXPECT_EQ(t.Find(1)->Name, "One");
  EXPECT_TRUE(t.Find(1)->HasColor);
  EXPECT_EQ(int(t.Find(1)->Color[0]), 200);
  EXPECT_EQ(int(t.Find(2)->Color[1]), 100);
  EXPECT_FALSE(t.Find(3)->HasName);
  EXPECT_EQ(int(t.Find(3)->Color[2]), 50);
}

TEST(LabelTable, FindNextToTheVolume)
{
  const std::string d = TempDir();
  WriteFile("vol.nii.gz", "x");
  EXPECT_TRUE(mmFindLabelTables(d + "/vol.nii.gz").empty());
  WriteFile("vol.txt", "1 A\n");
  EXPECT_EQ(mmFindLabelTables(d + "/vol.nii.gz"), std::vector<std::string>{ d + "/vol.txt" });
  WriteFile("vol.nii.txt", "1 A\n");
  WriteFile("vol.lut", std::string(768, '\0'));
  const std::vector<std::string> both{ d + "/vol.nii.txt", d + "/vol.lut" };
  EXPECT_EQ(mmFindLabelTables(d + "/vol.nii.gz"), both);
  WriteFile("seg.vti", "x");
  WriteFile("seg.txt", "1 A\n");
  EXPECT_EQ(mmFindLabelTables(d + "/seg.vti"), std::vector<std::string>{ d + "/seg.txt" });
  // A dot in a folder name is not an extension.
  EXPECT_TRUE(mmFindLabelTables(d + "/no.such/volume").empty());
}

TEST(LabelTable, RealAtlasTables)
{
  const std::string aal = Atlas("aal.nii.gz");
  if (!Exists(aal) || !Exists(Atlas("aal.nii.txt")))
    GTEST_SKIP() << "mricron-data not installed";
  const std::vector<std::string> found = mmFindLabelTables(aal);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0], Atlas("aal.nii.txt"));
  EXPECT_EQ(found[1], Atlas("aal.nii.lut"));
  mmLabelTable t;
  std::vector<std::string> w;
  mmLabelTableFormat f;
  ASSERT_TRUE(mmReadLabelTable(found[0], t, w, &f));
  EXPECT_EQ(f, mmLabelTableFormat::MRIcronNames);
  ASSERT_TRUE(mmReadLabelTable(found[1], t, w, &f));
  EXPECT_EQ(f, mmLabelTableFormat::MRIcronLut);
  EXPECT_TRUE(w.empty()) << Joined(w);
  int named = 0;
  for (const auto& e : t.Entries)
    named += e.second.HasName ? 1 : 0;
  EXPECT_EQ(named, 116);
  EXPECT_EQ(t.Find(1)->Name, "Precentral_L");
  EXPECT_EQ(t.Find(116)->Name, "Vermis_10");
  EXPECT_TRUE(t.Find(1)->HasColor);
  // Brodmann: a .lut only.
  const std::vector<std::string> b = mmFindLabelTables(Atlas("brodmann.nii.gz"));
  ASSERT_EQ(b, std::vector<std::string>{ Atlas("brodmann.nii.lut") });
  mmLabelTable bt;
  ASSERT_TRUE(mmReadLabelTable(b[0], bt, w, &f));
  EXPECT_EQ(f, mmLabelTableFormat::MRIcronLut);
  EXPECT_EQ(bt.Entries.size(), 256u);
}

TEST(LabelTable, CategoricalColoursAreDeterministicAndSeparated)
{
  for (long long l = -5; l < 300; ++l)
  {
    const auto c = mmCategoricalColor(l);
    EXPECT_EQ(c, mmCategoricalColor(l));
    const auto d = mmCategoricalColor(l + 1);
    const int dist = std::abs(c[0] - d[0]) + std::abs(c[1] - d[1]) + std::abs(c[2] - d[2]);
    EXPECT_GT(dist, 90) << "labels " << l << " and " << l + 1;
    EXPECT_FALSE(c[0] == c[1] && c[1] == c[2]) << l; // never grey, black or white
  }
  std::set<std::array<unsigned char, 3>> distinct;
  for (long long l = 0; l < 256; ++l)
    distinct.insert(mmCategoricalColor(l));
  EXPECT_EQ(distinct.size(), 256u);
}

TEST(LabelTable, SanitizedFileNames)
{
  EXPECT_EQ(mmSanitizeFileName("Precentral_L"), "Precentral_L");
  EXPECT_EQ(mmSanitizeFileName("Left hippocampus"), "Left_hippocampus");
  EXPECT_EQ(mmSanitizeFileName("a/b\\c:d"), "a_b_c_d");
  EXPECT_EQ(mmSanitizeFileName(".."), "_.");
  EXPECT_EQ(mmSanitizeFileName(""), "_");
  EXPECT_EQ(mmSanitizeFileName("-12"), "-12");
  EXPECT_EQ(mmSanitizeFileName("Pontine_(MCP)"), "Pontine__MCP_");
}
