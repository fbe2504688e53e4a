// SPDX-License-Identifier: BSD-3-Clause
// Label tables (issue 17 item 1): every format on small hand-written files, the real MRIcron
// tables, bad tables (warnings, never a failure), auto-detection, colours, file names.
#include "mmIO.h"
#include "mmLabelTable.h"
#include "mmTestHelpers.h"

#include "vtkCompositeDataSet.h"
#include "vtkConstrainedGeometricFlow.h"
#include "vtkDataArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkIntArray.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkMultiMaterialMesh.h"
#include "vtkMultiMaterialPartition.h"
#include "vtkNew.h"
#include "vtkOBJReader.h"
#include "vtkPLYReader.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkStringArray.h"
#include "vtkTable.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVariant.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace
{
/// A folder of this run's files, removed at exit.
struct TemporaryFolder
{
  std::string Path;
  TemporaryFolder()
  {
    char t[] = "/tmp/mmLabelTableXXXXXX";
    this->Path = mkdtemp(t);
  }
  ~TemporaryFolder()
  {
    std::error_code ec;
    std::filesystem::remove_all(this->Path, ec);
  }
};

std::string TempDir()
{
  static TemporaryFolder folder;
  return folder.Path;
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
  ASSERT_TRUE(
    mmParseLabelTable("1 Precentral_L 2001\r\n2 Precentral_R 2002\r\n\r\n", "aal.txt", t, w, &f));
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
  bytes[5] = char(10);        // red of 5
  bytes[256 + 5] = char(20);  // green of 5
  bytes[512 + 5] = char(250); // blue of 5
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
  ASSERT_TRUE(mmParseLabelTable(
    "1 A 1 2 3 0\n2 B 300 0 0 0\nthree C 1 2 3 0\n4 D 4 5 6 0\n", "fs.txt", t, w));
  ASSERT_EQ(w.size(), 1u) << Joined(w);
  EXPECT_NE(
    w[0].find("2 lines not understood as FreeSurfer/Slicer (first: line 2)"), std::string::npos)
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

//------------------------------------------------------------------------------ the filters
namespace
{
/// 10 x 6 x 6 point labels: background 0, cubes of labels 1 and 2 sharing a face, a cube of 5.
vtkSmartPointer<vtkImageData> ThreeCubes()
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(10, 6, 6);
  vtkNew<vtkIntArray> labels;
  labels->SetName("labels");
  labels->SetNumberOfTuples(10 * 6 * 6);
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 10; ++i)
      {
        int l = 0;
        if (j >= 1 && j <= 4 && k >= 1 && k <= 4)
          l = i >= 1 && i <= 2 ? 1 : i >= 3 && i <= 4 ? 2 : i >= 6 && i <= 8 ? 5 : 0;
        labels->SetValue(i + 10 * (j + 6 * k), l);
      }
  image->GetPointData()->SetScalars(labels);
  return image;
}

struct BlockInfo
{
  std::string Name, LabelName;
  long long Label = 0;
  bool HasColor = false;
  std::array<int, 3> Color{ { 0, 0, 0 } };
};

std::vector<BlockInfo> Blocks(vtkMultiBlockDataSet* mb)
{
  std::vector<BlockInfo> out;
  for (unsigned b = 0; mb && b < mb->GetNumberOfBlocks(); ++b)
  {
    BlockInfo i;
    if (mb->HasMetaData(b) && mb->GetMetaData(b)->Get(vtkCompositeDataSet::NAME()))
      i.Name = mb->GetMetaData(b)->Get(vtkCompositeDataSet::NAME());
    vtkFieldData* fd = mb->GetBlock(b)->GetFieldData();
    if (vtkDataArray* l = fd->GetArray("Label"))
      i.Label = static_cast<long long>(l->GetComponent(0, 0));
    if (auto* n = vtkStringArray::SafeDownCast(fd->GetAbstractArray("LabelName")))
      i.LabelName = n->GetValue(0);
    if (auto* c = vtkUnsignedCharArray::SafeDownCast(fd->GetAbstractArray("Color")))
    {
      i.HasColor = c->GetNumberOfComponents() == 3 && c->GetNumberOfTuples() == 1;
      for (int k = 0; k < 3; ++k)
        i.Color[k] = c->GetValue(k);
    }
    out.push_back(i);
  }
  return out;
}

std::array<int, 3> Ints(const std::array<unsigned char, 3>& c)
{
  return { { c[0], c[1], c[2] } };
}

void ExpectNamedAndColoured(const std::vector<BlockInfo>& b)
{
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b[0].Name, "Alpha");
  EXPECT_EQ(b[0].LabelName, "Alpha");
  EXPECT_EQ(b[0].Label, 1);
  EXPECT_EQ(b[0].Color, (std::array<int, 3>{ { 10, 20, 30 } }));
  EXPECT_EQ(b[1].Name, "Beta Two"); // ITK-SNAP names may hold spaces
  EXPECT_EQ(b[1].Label, 2);
  EXPECT_EQ(b[1].Color, (std::array<int, 3>{ { 40, 50, 60 } }));
  // Label 5: not in the table; named by its number, a categorical colour.
  EXPECT_EQ(b[2].Name, "5");
  EXPECT_EQ(b[2].LabelName, "5");
  EXPECT_EQ(b[2].Label, 5);
  EXPECT_TRUE(b[2].HasColor);
  EXPECT_EQ(b[2].Color, Ints(mmCategoricalColor(5)));
}

const char* SnapTable = "# ITK-SNAP Label Description File\n"
                        "    0     0    0    0        0  0  0    \"Clear Label\"\n"
                        "    1    10   20   30        1  1  1    \"Alpha\"\n"
                        "    2    40   50   60        1  1  1    \"Beta Two\"\n"
                        "    7     1    2    3        1  1  1    \"Gamma\"\n"
                        "    2     9    9    9        1  1  1    \"Duplicate\"\n";
} // namespace

TEST(LabelTableFilters, PartitionNamesAndColoursItsBlocks)
{
  const std::string table = WriteFile("three.label", SnapTable);
  vtkNew<vtkMultiMaterialPartition> p;
  vtkNew<mmtest::ErrorObserver> obs;
  mmtest::Watch(p, obs);
  p->SetInputData(ThreeCubes());
  p->SetLabelTableFileName(table.c_str());
  ASSERT_EQ(p->GetExecutive()->Update(), 1) << obs->ErrorText;
  EXPECT_EQ(obs->Errors, 0);
  // Two warnings: the duplicate id 2, id 7 not in the volume; the meshing went on.
  EXPECT_EQ(obs->Warnings, 2) << obs->WarningText;
  EXPECT_NE(
    obs->WarningText.find("1 duplicate id (first: id 2 at lines 4 and 6)"), std::string::npos)
    << obs->WarningText;
  EXPECT_NE(obs->WarningText.find("1 named id is not a label of the volume (7)"), std::string::npos)
    << obs->WarningText;
  EXPECT_EQ(p->GetNumberOfNamedMaterials(), 2);
  ExpectNamedAndColoured(Blocks(vtkMultiBlockDataSet::SafeDownCast(p->GetOutputDataObject(0))));
  // The patches keep the label numbers.
  auto* patches = vtkMultiBlockDataSet::SafeDownCast(p->GetOutputDataObject(1));
  ASSERT_GT(patches->GetNumberOfBlocks(), 0u);
  EXPECT_STREQ(patches->GetMetaData(0u)->Get(vtkCompositeDataSet::NAME()), "0_1");
}

TEST(LabelTableFilters, NamesAndColoursSurviveTheFlowAndTheOneClickFilter)
{
  const std::string table = WriteFile("three-flow.label", SnapTable);
  vtkNew<vtkMultiMaterialPartition> p;
  p->SetInputData(ThreeCubes());
  p->SetLabelTableFileName(table.c_str());
  vtkNew<vtkConstrainedGeometricFlow> flow;
  flow->SetInputConnection(p->GetOutputPort(0));
  flow->SetNumberOfIterations(2);
  vtkNew<mmtest::ErrorObserver> obs;
  mmtest::Watch(flow, obs);
  ASSERT_EQ(flow->GetExecutive()->Update(), 1);
  EXPECT_EQ(obs->Errors, 0) << obs->ErrorText;
  ExpectNamedAndColoured(Blocks(flow->GetOutput()));

  vtkNew<vtkMultiMaterialMesh> mesh;
  mesh->SetInputData(ThreeCubes());
  mesh->SetLabelTableFileName(table.c_str());
  EXPECT_STREQ(mesh->GetPartitionFilter()->GetLabelTableFileName(), table.c_str());
  mesh->Update();
  ExpectNamedAndColoured(Blocks(mesh->GetOutput()));
  // The quality table names the rows after the blocks.
  EXPECT_EQ(mesh->GetQuality()->GetValueByName(0, "Name").ToString(), "Alpha");
  // Changing the table re-executes; no table again: no LabelName, no Color, numbers as names.
  mesh->SetLabelTableFileName("");
  mesh->Update();
  for (const BlockInfo& b : Blocks(mesh->GetOutput()))
  {
    EXPECT_EQ(b.Name, std::to_string(b.Label));
    EXPECT_TRUE(b.LabelName.empty());
    EXPECT_FALSE(b.HasColor);
  }
}

TEST(LabelTableFilters, BadTablesNeverStopTheMeshing)
{
  const std::string prose = WriteFile("prose.txt", "This is not a label table.\n");
  for (const std::string& table : { prose, TempDir() + "/missing.txt" })
  {
    vtkNew<vtkMultiMaterialMesh> mesh;
    vtkNew<mmtest::ErrorObserver> obs;
    mmtest::Watch(mesh->GetPartitionFilter(), obs);
    mmtest::Watch(mesh, obs);
    mesh->SetInputData(ThreeCubes());
    mesh->SetLabelTableFileName(table.c_str());
    mesh->Update();
    EXPECT_EQ(obs->Errors, 0) << obs->ErrorText;
    EXPECT_EQ(obs->Warnings, 1) << obs->WarningText;
    EXPECT_NE(obs->WarningText.find("label table '" + table + "'"), std::string::npos)
      << obs->WarningText;
    const auto b = Blocks(mesh->GetOutput());
    ASSERT_EQ(b.size(), 3u);
    EXPECT_EQ(b[0].Name, "1");
    EXPECT_FALSE(b[0].HasColor); // as without a table
  }
}

TEST(LabelTableFilters, DirectoryFileNamesObjMaterialsPlyColours)
{
  // Labels 1 and 2 both sanitise to "Same_name" (one differs in case and punctuation): they
  // still get two files.
  const std::string table =
    WriteFile("collide.txt", "1 Same/name 255 0 0 0\n2 same_name 0 255 0 0\n5 Five 0 0 255 0\n");
  vtkNew<vtkMultiMaterialMesh> mesh;
  mesh->SetInputData(ThreeCubes());
  mesh->SetSmooth(false);
  mesh->SetLabelTableFileName(table.c_str());
  mesh->Update();
  const std::string dir = TempDir() + "/out";
  for (const char* format : { "vtp", "obj", "ply", "stl" })
  {
    std::string error;
    ASSERT_TRUE(mmWriteMeshes(mesh->GetOutput(), dir + "_" + format, format, error)) << error;
    for (const char* stem : { "material_Same_name", "material_same_name_2", "material_Five" })
      EXPECT_TRUE(Exists(dir + "_" + format + "/" + stem + "." + format)) << stem << format;
  }
  // OBJ: a .mtl per file, Kd the colour; the OBJ names it.
  std::ifstream mtl(dir + "_obj/material_Five.mtl");
  std::stringstream m;
  m << mtl.rdbuf();
  EXPECT_NE(m.str().find("newmtl material_Five\nKd 0 0 1\n"), std::string::npos) << m.str();
  std::ifstream obj(dir + "_obj/material_Five.obj");
  std::string l1, l2, l3;
  std::getline(obj, l1);
  std::getline(obj, l2);
  std::getline(obj, l3);
  EXPECT_EQ(l1[0], '#');
  EXPECT_EQ(l2, "mtllib material_Five.mtl");
  EXPECT_EQ(l3, "usemtl material_Five");
  vtkNew<vtkOBJReader> objReader;
  objReader->SetFileName((dir + "_obj/material_Five.obj").c_str());
  objReader->Update();
  EXPECT_GT(objReader->GetOutput()->GetNumberOfCells(), 0);
  // PLY: red, green, blue on every vertex, read back.
  vtkNew<vtkPLYReader> ply;
  ply->SetFileName((dir + "_ply/material_Same_name.ply").c_str());
  ply->Update();
  vtkDataArray* rgb = ply->GetOutput()->GetPointData()->GetArray("RGB");
  ASSERT_NE(rgb, nullptr);
  ASSERT_EQ(rgb->GetNumberOfTuples(), ply->GetOutput()->GetNumberOfPoints());
  EXPECT_EQ(rgb->GetComponent(0, 0), 255);
  EXPECT_EQ(rgb->GetComponent(rgb->GetNumberOfTuples() - 1, 1), 0);
  // No other files in the OBJ folder than the 3 OBJ and 3 MTL (no staged leftovers).
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir + "_obj"))
    files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 6);
}
