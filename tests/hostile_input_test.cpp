// Hostile input (issue 16, first cases): inputs that crashed or aborted the CLI now end in a
// one-line error naming the file or flag, exit code 1 (bad input) or 2 (bad command
// line), and leave no output behind.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "test_util.h"

namespace itmnav {
namespace {

using test::runCli;

void writeBinaryPlyWithNan(const std::string& path) {
  std::ofstream f(path, std::ios::binary);
  f << "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
  const float v[12] = {0, 0, 0, 1, 0, 0, 0, 1, std::numeric_limits<float>::quiet_NaN(), 1, 1, 0};
  f.write(reinterpret_cast<const char*>(v), sizeof v);
  const int faces[2][3] = {{0, 1, 2}, {1, 3, 2}};
  for (const auto& t : faces) {
    const unsigned char n = 3;
    f.write(reinterpret_cast<const char*>(&n), 1);
    f.write(reinterpret_cast<const char*>(t), sizeof t);
  }
}

TEST(HostileInput, ABinaryPlyWithANanVertexIsRefusedNamingTheFileAndOffset) {
  test::TempDir dir;
  writeBinaryPlyWithNan(dir.file("nan.ply"));
  std::string out;
  EXPECT_EQ(runCli("plan " + dir.file("nan.ply") + " --from 0.2,0.2 --to 0.8,0.8 --out " + dir.file("p.json"), &out), 1) << out;
  EXPECT_NE(out.find("nan.ply"), std::string::npos) << out;
  EXPECT_NE(out.find("a finite number"), std::string::npos) << out;
  EXPECT_NE(out.find("byte"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir.file("p.json")));
  EXPECT_EQ(runCli("info " + dir.file("nan.ply"), &out), 1) << out;
}

TEST(HostileInput, NonFiniteOrOutOfRangeFlagsAreCommandLineErrors) {
  test::TempDir dir;
  test::writeText(dir.file("s.csv"), "azimuth_rad,elevation_rad,range_m,intensity,row,col\n0,-0.5,2,0,-1,-1\n0.1,-0.5,2,0,-1,-1\n0,-0.6,2,0,-1,-1\n");
  std::string out;
  for (const char* bad : {"--max-error inf", "--max-error nan", "--max-error -1", "--max-error 0", "--target-ratio 1", "--target-ratio nan"}) {
    const int rc = runCli("mesh " + dir.file("s.csv") + " --out " + dir.file("m.ply") + " " + bad, &out);
    EXPECT_EQ(rc, 2) << bad << ": " << out;
    EXPECT_NE(out.find(std::string(bad).substr(0, std::string(bad).find(' '))), std::string::npos) << out;
    EXPECT_NE(out.find("expected a finite number in"), std::string::npos) << out;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("m.ply")));
}

TEST(HostileInput, NonFiniteConfigValuesNameTheFileAndKey) {
  test::TempDir dir;
  std::string out;
  test::writeText(dir.file("w.yaml"), "terrain:\n  cell_m: 0.2\n");
  ASSERT_EQ(runCli("--config " + dir.file("w.yaml") + " terrain --preset met --seed 4 --out " + dir.file("w"), &out), 0) << out;
  for (const char* yaml : {"lidar:\n  mast_height_m: .nan\n", "lidar:\n  mast_height_m: .inf\n", "decimation:\n  max_error_m: .inf\n",
                           "rover_sim:\n  slip_noise: .nan\n"}) {
    test::writeText(dir.file("bad.yaml"), yaml);
    EXPECT_EQ(runCli("--config " + dir.file("bad.yaml") + " scan --world " + dir.file("w") + " --at 10,10 --out " + dir.file("s.pscan"), &out),
              1)
        << yaml << out;
    EXPECT_NE(out.find("bad.yaml"), std::string::npos) << out;
    EXPECT_NE(out.find("a finite number"), std::string::npos) << out;
  }
  // In range for YAML but not for a mast: the library says which field.
  test::writeText(dir.file("tall.yaml"), "lidar:\n  mast_height_m: -3\n");
  EXPECT_EQ(runCli("--config " + dir.file("tall.yaml") + " scan --world " + dir.file("w") + " --at 10,10 --out " + dir.file("s.pscan"), &out), 1)
      << out;
  EXPECT_NE(out.find("mast_height_m"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir.file("s.pscan")));
}

TEST(HostileInput, ADemValueThatIsNoElevationIsRefusedWithItsCell) {
  test::TempDir dir;
  test::writeText(dir.file("d.asc"),
                  "ncols 3\nnrows 3\nxllcorner 0\nyllcorner 0\ncellsize 1\nNODATA_value -9999\n1 2 3\n4 1e30 6\n7 8 9\n");
  std::string out;
  EXPECT_EQ(runCli("terrain --dem " + dir.file("d.asc") + " --out " + dir.file("w"), &out), 1) << out;
  EXPECT_NE(out.find("d.asc"), std::string::npos) << out;
  EXPECT_NE(out.find("row 1, column 1"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir.file("w/world.json")));
}

TEST(HostileInput, AnOutputThatIsAnInputIsRefusedBeforeAnyWork) {
  test::TempDir dir;
  test::writeText(dir.file("s.csv"), "azimuth_rad,elevation_rad,range_m,intensity,row,col\n0,-0.5,2,0,-1,-1\n0.1,-0.5,2,0,-1,-1\n0,-0.6,2,0,-1,-1\n");
  const std::string scan = test::readText(dir.file("s.csv"));
  std::string out;
  for (const std::string& args : {"mesh " + dir.file("s.csv") + " --out " + dir.file("s.csv"),
                                  "mesh " + dir.file("s.csv") + " --out " + dir.file("m.ply") + " --report " + dir.file("s.csv"),
                                  "mesh " + dir.file("s.csv") + " --out " + dir.file("m.ply") + " --filtered-out " + dir.file("m.ply"),
                                  "mesh " + dir.file("s.csv") + " --out " + dir.file(".") + "/./s.csv"}) {
    const int rc = runCli(args, &out);
    EXPECT_EQ(rc, 2) << args << ": " << out;
    EXPECT_NE(out.find("refusing to overwrite"), std::string::npos) << out;
  }
  EXPECT_EQ(test::readText(dir.file("s.csv")), scan);  // untouched
  EXPECT_FALSE(std::filesystem::exists(dir.file("m.ply")));
}

TEST(HostileInput, APlyHeaderDeclaringMoreThanItsBodyHoldsIsRefusedAtOnce) {
  test::TempDir dir;
  std::string out;
  // 10^12 vertices in a 6-byte body, and 10^15 records of an element with no properties (it
  // once spun forever): refused from the header, before any allocation.
  test::writeText(dir.file("big.ply"), "ply\nformat ascii 1.0\nelement vertex 1000000000000\nproperty float x\nproperty float y\n"
                                       "property float z\nend_header\n0 0 0\n");
  EXPECT_EQ(runCli("info " + dir.file("big.ply"), &out), 1) << out;
  EXPECT_NE(out.find("big.ply:7"), std::string::npos) << out;
  EXPECT_NE(out.find("at most 1 records"), std::string::npos) << out;
  test::writeText(dir.file("spin.ply"), "ply\nformat binary_little_endian 1.0\nelement junk 1000000000000000\nelement vertex 0\n"
                                        "property float x\nproperty float y\nproperty float z\nend_header\n");
  EXPECT_EQ(runCli("info " + dir.file("spin.ply"), &out), 1) << out;
  EXPECT_NE(out.find("element junk"), std::string::npos) << out;
  // An ascii file whose last record lacks its newline still reads.
  test::writeText(dir.file("ok.ply"), "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2");
  EXPECT_EQ(runCli("info " + dir.file("ok.ply"), &out), 0) << out;
}

}  // namespace
}  // namespace itmnav
