#include <gtest/gtest.h>

#include <cstring>

#include "itmnav/core/errors.h"
#include "itmnav/io/atomic_file.h"
#include "itmnav/io/ply.h"
#include "test_util.h"

namespace itmnav {
namespace {

using test::TempDir;

TriangleMesh sampleMesh() {
  TriangleMesh m = test::makePlane(1.0, 3, 0.25);
  auto& quality = m.vertex_attributes["quality"];
  for (std::size_t i = 0; i < m.vertices.size(); ++i) quality.values.push_back(0.5 * i);
  auto& label = m.face_attributes["label"];
  label.type = "int";
  auto& slope = m.face_attributes["slope"];
  slope.type = "double";
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    label.values.push_back(static_cast<double>(f) - 5);
    slope.values.push_back(0.1 * f + 1e-9);
  }
  return m;
}

void expectSameMesh(const TriangleMesh& a, const TriangleMesh& b) {
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i) EXPECT_LT((a.vertices[i] - b.vertices[i]).norm(), 1e-6);
  for (std::size_t i = 0; i < a.triangles.size(); ++i) EXPECT_EQ(a.triangles[i], b.triangles[i]);
  ASSERT_EQ(a.vertex_attributes.size(), b.vertex_attributes.size());
  for (const auto& [name, attr] : a.vertex_attributes) {
    ASSERT_TRUE(b.vertex_attributes.count(name)) << name;
    for (std::size_t i = 0; i < attr.values.size(); ++i) EXPECT_NEAR(attr.values[i], b.vertex_attributes.at(name).values[i], 1e-5);
  }
  for (const auto& [name, attr] : a.face_attributes) {
    ASSERT_TRUE(b.face_attributes.count(name)) << name;
    EXPECT_EQ(attr.type, b.face_attributes.at(name).type);
    for (std::size_t i = 0; i < attr.values.size(); ++i) EXPECT_NEAR(attr.values[i], b.face_attributes.at(name).values[i], 1e-5);
  }
}

TEST(Ply, BinaryRoundTripKeepsAttributes) {
  TempDir dir;
  const TriangleMesh m = sampleMesh();
  io::writePly(dir.file("m.ply"), m);
  expectSameMesh(m, io::readPly(dir.file("m.ply")));
  EXPECT_EQ(io::readPlyHeader(dir.file("m.ply")).format, "binary_little_endian");
}

TEST(Ply, AsciiRoundTripKeepsAttributes) {
  TempDir dir;
  const TriangleMesh m = sampleMesh();
  io::PlyWriteOptions o;
  o.binary = false;
  o.double_coordinates = true;
  io::writePly(dir.file("m.ply"), m, o);
  expectSameMesh(m, io::readPly(dir.file("m.ply")));
}

TEST(Ply, ReadsBigEndianAndPolygonsAsFans) {
  TempDir dir;
  std::string data = "ply\nformat binary_big_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                     "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  auto putFloat = [&](float f) {
    unsigned char b[4];
    std::memcpy(b, &f, 4);
    for (int k = 3; k >= 0; --k) data.push_back(static_cast<char>(b[k]));
  };
  auto putInt = [&](std::int32_t v) {
    for (int k = 3; k >= 0; --k) data.push_back(static_cast<char>((v >> (8 * k)) & 0xFF));
  };
  const float xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 2}};
  for (const auto& v : xyz) for (float f : v) putFloat(f);
  data.push_back(4);
  for (int i = 0; i < 4; ++i) putInt(i);
  test::writeText(dir.file("be.ply"), data);
  const TriangleMesh m = io::readPly(dir.file("be.ply"));
  ASSERT_EQ(m.vertices.size(), 4u);
  EXPECT_FLOAT_EQ(m.vertices[3].z(), 2.0f);
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.triangles[1], Triangle(0, 2, 3));
}

TEST(Ply, WrongMagicIsParseError) {
  TempDir dir;
  test::writeText(dir.file("bad.ply"), "plx\nformat ascii 1.0\nend_header\n");
  try {
    io::readPly(dir.file("bad.ply"));
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.where().line, 1);
    EXPECT_NE(std::string(e.what()).find("bad.ply:1"), std::string::npos) << e.what();
  }
}

TEST(Ply, UnknownFormatAndTypeNameTheLine) {
  TempDir dir;
  test::writeText(dir.file("f.ply"), "ply\nformat binary_middle_endian 1.0\nend_header\n");
  EXPECT_THROW(io::readPly(dir.file("f.ply")), ParseError);
  test::writeText(dir.file("t.ply"), "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n");
  try {
    io::readPly(dir.file("t.ply"));
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.where().line, 4);
    EXPECT_EQ(e.found(), "float128");
  }
}

TEST(Ply, MalformedAsciiNumberNamesLineAndField) {
  TempDir dir;
  test::writeText(dir.file("a.ply"), "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                                     "property float z\nend_header\n0 0 0\n1 zz 0\n");
  try {
    io::readPly(dir.file("a.ply"));
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.where().line, 9);
    EXPECT_EQ(e.field(), "y");
    EXPECT_EQ(e.found(), "zz");
  }
}

TEST(Ply, TruncatedBinaryNamesByteOffset) {
  TempDir dir;
  io::writePly(dir.file("m.ply"), test::makePlane(1, 2, 0));
  std::string bytes = test::readText(dir.file("m.ply"));
  bytes.resize(bytes.size() - 7);
  test::writeText(dir.file("cut.ply"), bytes);
  try {
    io::readPly(dir.file("cut.ply"));
    FAIL();
  } catch (const ParseError& e) {
    ASSERT_TRUE(e.where().byte_offset.has_value());
    EXPECT_GT(*e.where().byte_offset, 100);
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos);
  }
}

TEST(Ply, FaceIndexOutOfRangeIsParseError) {
  TempDir dir;
  test::writeText(dir.file("i.ply"), "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                     "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                     "0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n");
  EXPECT_THROW(io::readPly(dir.file("i.ply")), ParseError);
}

TEST(Ply, MissingFileIsFileError) {
  EXPECT_THROW(io::readPly("/nonexistent/dir/none.ply"), FileError);
}

TEST(Ply, FailedWriteLeavesTheOldFileIntact) {
  TempDir dir;
  const TriangleMesh good = sampleMesh();
  io::writePly(dir.file("m.ply"), good);
  const std::string before = test::readText(dir.file("m.ply"));
  TriangleMesh bad = good;
  bad.face_attributes["label"].values.pop_back();  // wrong column length
  EXPECT_THROW(io::writePly(dir.file("m.ply"), bad), InvalidArgument);
  EXPECT_EQ(test::readText(dir.file("m.ply")), before);
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename(), "m.ply") << "temporary left behind: " << entry.path();
  }
}

TEST(AtomicFile, AbandonedWriteRemovesTemporary) {
  TempDir dir;
  test::writeText(dir.file("x.txt"), "good");
  {
    io::AtomicFile f(dir.file("x.txt"));
    f.stream() << "half";
    // destroyed without commit(), as when an exception unwinds
  }
  EXPECT_EQ(test::readText(dir.file("x.txt")), "good");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), std::filesystem::directory_iterator()), 1);
}

}  // namespace
}  // namespace itmnav
