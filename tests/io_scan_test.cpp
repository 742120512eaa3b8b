#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <thread>

#include <sys/stat.h>

#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"
#include "itmnav/io/ply.h"
#include "itmnav/io/scan_io.h"
#include "itmnav/io/text_parsing.h"
#include "test_util.h"

namespace itmnav {
namespace {

using test::TempDir;

PolarScan sampleScan(bool organized) {
  PolarScan s;
  s.sensor = "unit";
  s.sensor_pose = makePose(Point(1.5, -2.0, 0.8), 0.3, 0.02, -0.01);
  if (organized) {
    s.rows = 3;
    s.cols = 4;
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      if (r == 1 && c == 2) continue;  // a hole
      PolarSample p;
      p.azimuth = c * 0.5f;
      p.elevation = -0.2f - r * 0.1f;
      p.range = 2.0f + r + 0.25f * c;
      p.intensity = 0.5f * c;
      if (organized) {
        p.row = r;
        p.col = c;
      }
      s.samples.push_back(p);
    }
  }
  return s;
}

void expectSameScan(const PolarScan& a, const PolarScan& b) {
  EXPECT_EQ(a.rows, b.rows);
  EXPECT_EQ(a.cols, b.cols);
  EXPECT_EQ(a.sensor, b.sensor);
  EXPECT_TRUE(a.sensor_pose.isApprox(b.sensor_pose, 1e-9));
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_NEAR(a.samples[i].azimuth, b.samples[i].azimuth, 1e-6);
    EXPECT_NEAR(a.samples[i].elevation, b.samples[i].elevation, 1e-6);
    EXPECT_NEAR(a.samples[i].range, b.samples[i].range, 1e-6);
    EXPECT_NEAR(a.samples[i].intensity, b.samples[i].intensity, 1e-6);
    EXPECT_EQ(a.samples[i].row, b.samples[i].row);
    EXPECT_EQ(a.samples[i].col, b.samples[i].col);
  }
}

class ScanRoundTrip : public ::testing::TestWithParam<const char*> {};

TEST_P(ScanRoundTrip, KeepsEverything) {
  TempDir dir;
  for (bool organized : {true, false}) {
    const PolarScan scan = sampleScan(organized);
    const std::string path = dir.file(std::string("s") + GetParam());
    io::writeScan(path, scan);
    expectSameScan(scan, io::readScan(path));
  }
}
INSTANTIATE_TEST_SUITE_P(Formats, ScanRoundTrip, ::testing::Values(".csv", ".pscan", ".ply"));

// FileBytes maps a regular file and reads a pipe; both give the file's bytes, and what is not a
// file is refused as readWholeFile refuses it.
TEST(TextParsing, FileBytesGivesAFilesBytesMappedOrFromAPipe) {
  TempDir dir;
  std::string content = "ply\n";
  for (int i = 0; i < 100000; ++i) content += static_cast<char>('a' + i % 26);
  const std::string path = dir.file("f.bin");
  { std::ofstream(path, std::ios::binary) << content; }
  EXPECT_EQ(io::FileBytes(path).view(), content);
  const std::string empty = dir.file("empty");
  { std::ofstream{empty}; }
  EXPECT_TRUE(io::FileBytes(empty).view().empty());
  const std::string fifo = dir.file("pipe");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] { std::ofstream(fifo, std::ios::binary) << content; });
  const std::string from_pipe(io::FileBytes(fifo).view());
  writer.join();
  EXPECT_EQ(from_pipe, content);
  EXPECT_THROW(io::FileBytes(dir.file("missing")), FileError);
  EXPECT_THROW(io::FileBytes(dir.path().string()), FileError);
  EXPECT_THROW(io::FileBytes("/dev/zero"), FileError);
}

// The readers' fast path for plain decimals must give the same double as std::from_chars (the
// correctly rounded value), bit for bit, and leave everything else to it.
TEST(TextParsing, PlainDecimalsParseToTheSameDoubleAsFromChars) {
  std::mt19937_64 rng(7);
  const FileLocation here{"test.csv", 1, std::nullopt};
  auto same = [&](const std::string& token) {
    double expected = 0;
    std::string_view t = token;
    if (!t.empty() && t.front() == '+') t.remove_prefix(1);
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), expected);
    ASSERT_TRUE(ec == std::errc() && ptr == t.data() + t.size()) << token;
    const double got = io::parseDouble(token, here, "x");
    EXPECT_EQ(std::memcmp(&got, &expected, sizeof got), 0) << token << ": " << got << " vs " << expected;
  };
  for (int i = 0; i < 200000; ++i) {
    const int digits = 1 + static_cast<int>(rng() % 18);  // up to 18: past the fast path's 15 too
    std::string token = rng() % 3 == 0 ? "-" : "";
    const int point = static_cast<int>(rng() % (digits + 1));
    for (int d = 0; d < digits; ++d) {
      if (d == point && rng() % 4 != 0) token += '.';
      token += static_cast<char>('0' + rng() % 10);
    }
    same(token);
  }
  for (const char* token : {"0", "-0", "0.", ".5", "+1.5", "-.25", "1e3", "-2.5E-3", "123456789012345", "1234567890123456",
                            "0.000000000000001", "9007199254740993", "179.99999999999997", "12.958"})
    same(token);
  for (const char* bad : {"", "-", ".", "1.2.3", "1,5", "--1", "0x10", "1 2", "nan", "inf"})
    EXPECT_THROW(io::parseDouble(bad, here, "x"), ParseError) << bad;
}


// The same for integers: the readers' fast path gives what std::from_chars gives, and leaves
// the rest (signs, overflow, junk) to it.
TEST(TextParsing, PlainIntegersParseAsFromCharsDoes) {
  std::mt19937_64 rng(11);
  const FileLocation here{"test.csv", 1, std::nullopt};
  for (int i = 0; i < 100000; ++i) {
    std::string token = rng() % 3 == 0 ? "-" : "";
    const int digits = 1 + static_cast<int>(rng() % 20);  // past 18 and past int64 too
    for (int d = 0; d < digits; ++d) token += static_cast<char>('0' + rng() % 10);
    std::int64_t expected = 0;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), expected);
    if (ec == std::errc() && ptr == token.data() + token.size()) {
      EXPECT_EQ(io::parseInt(token, here, "x"), expected) << token;
    } else {
      EXPECT_THROW(io::parseInt(token, here, "x"), ParseError) << token;
    }
  }
  for (const char* bad : {"", "-", "+5", "1.0", "1e3", "--1", "0x10", "1 2", "9223372036854775808"})
    EXPECT_THROW(io::parseInt(bad, here, "x"), ParseError) << bad;
  EXPECT_EQ(io::parseInt(" -007 ", here, "x"), -7);
  EXPECT_EQ(io::parseInt("-9223372036854775808", here, "x"), std::numeric_limits<std::int64_t>::min());
}

// Fields into a reused vector: trimmed only of spaces and tabs at their ends, empty fields kept,
// lines with more fields than the vector has room for, and a shorter line after a longer one.
TEST(TextParsing, SplitFieldsKeepsEveryFieldTrimmedWhateverTheLineBefore) {
  std::vector<std::string_view> fields;
  io::splitFields("", ',', fields);
  EXPECT_EQ(fields, (std::vector<std::string_view>{""}));
  io::splitFields(" a ,\tb\t, c d ,", ',', fields);
  EXPECT_EQ(fields, (std::vector<std::string_view>{"a", "b", "c d", ""}));
  std::string wide;
  for (int i = 0; i < 40; ++i) wide += (i ? "," : "") + std::to_string(i);
  io::splitFields(wide, ',', fields);
  ASSERT_EQ(fields.size(), 40u);
  for (int i = 0; i < 40; ++i) EXPECT_EQ(fields[static_cast<std::size_t>(i)], std::to_string(i));
  io::splitFields(",,", ',', fields);
  EXPECT_EQ(fields, (std::vector<std::string_view>{"", "", ""}));
  io::splitFields("x;  ; y", ';', fields);
  EXPECT_EQ(fields, (std::vector<std::string_view>{"x", "", "y"}));
  EXPECT_EQ(io::splitFields(" 1 , 2 ", ','), (std::vector<std::string_view>{"1", "2"}));
}
TEST(ScanIo, DetectsFormatFromContentNotName) {
  TempDir dir;
  io::writeScanBinary(dir.file("looks.csv"), sampleScan(true));
  EXPECT_EQ(io::detectScanFormat(dir.file("looks.csv")), "itmnav-binary");
  expectSameScan(sampleScan(true), io::readScan(dir.file("looks.csv")));
}

TEST(ScanIo, PointCloudPlyToPolarAboutOrigin) {
  TempDir dir;
  TriangleMesh cloud;
  cloud.vertices = {Point(3, 2, 1), Point(1, 4, 1), Point(1, 2, 1)};  // the last one is the origin
  io::writePly(dir.file("cloud.ply"), cloud);
  io::ScanReadOptions o;
  o.ply_origin = Point(1, 2, 1);
  const PolarScan s = io::readScan(dir.file("cloud.ply"), o);
  ASSERT_EQ(s.samples.size(), 2u);
  EXPECT_NEAR(s.samples[0].range, 2.0, 1e-6);
  EXPECT_NEAR(s.samples[0].azimuth, 0.0, 1e-6);
  EXPECT_NEAR(s.samples[1].azimuth, M_PI / 2, 1e-6);
  EXPECT_TRUE(s.sensor_pose.translation().isApprox(Point(1, 2, 1)));
  EXPECT_FALSE(s.organized());
}

const char* kHeader = "azimuth_rad,elevation_rad,range_m,intensity,row,col\n";

ParseError expectParseError(const std::string& path) {
  try {
    io::readScan(path);
  } catch (const ParseError& e) {
    return e;
  }
  ADD_FAILURE() << "no ParseError for " << path;
  return ParseError({path, 0, std::nullopt}, "", "", "");
}

TEST(ScanIo, MalformedNumberNamesLineAndField) {
  TempDir dir;
  test::writeText(dir.file("m.csv"), std::string("# c\n") + kHeader + "0.1,-0.2,3.0,0,-1,-1\n0.2,-0.2,3.x,0,-1,-1\n");
  const ParseError e = expectParseError(dir.file("m.csv"));
  EXPECT_EQ(e.where().line, 4);
  EXPECT_EQ(e.field(), "range_m");
  EXPECT_EQ(e.found(), "3.x");
}

TEST(ScanIo, ALargeCsvReadInStretchesIsTheWholeFileInOrderAndNamesTheFirstBadLine) {
  // Over a megabyte, so the rows are parsed in stretches on several threads: every row in
  // order, comments and blank lines between them skipped, and of two bad rows the first named,
  // by its line in the whole file.
  TempDir dir;
  std::string text = std::string("# itmnav-scan 1\n") + kHeader;
  std::vector<std::string> rows;
  for (int i = 0; i < 60000; ++i) {
    rows.push_back(std::to_string(0.0001 * i) + "," + std::to_string(-0.3 + 1e-6 * i) + "," + std::to_string(2.0 + 0.001 * (i % 977)) +
                   ",0.5,-1,-1\n");
    if (i % 20011 == 7) rows.push_back("# a comment between rows\n\n");
  }
  std::string all = text;
  for (const auto& r : rows) all += r;
  ASSERT_GT(all.size(), std::size_t{2} << 20);
  test::writeText(dir.file("big.csv"), all);
  const PolarScan scan = io::readScan(dir.file("big.csv"));
  ASSERT_EQ(scan.samples.size(), 60000u);
  for (int i = 0; i < 60000; i += 997) {
    EXPECT_NEAR(scan.samples[static_cast<std::size_t>(i)].azimuth, 0.0001 * i, 1e-6) << i;
    EXPECT_NEAR(scan.samples[static_cast<std::size_t>(i)].range, 2.0 + 0.001 * (i % 977), 1e-6) << i;
  }
  // Two bad rows, at three quarters and at one half of the file: the earlier is the error.
  const std::size_t late = 3 * rows.size() / 4, early = rows.size() / 2;
  rows[late] = "0.1,-0.2,bad,0,-1,-1\n";
  rows[early] = "0.1,-0.2,3.x,0,-1,-1\n";
  std::string broken = text;
  std::int64_t early_line = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    broken += rows[i];
    if (i + 1 == early) early_line = std::count(broken.begin(), broken.end(), '\n') + 1;
  }
  test::writeText(dir.file("broken.csv"), broken);
  const ParseError e = expectParseError(dir.file("broken.csv"));
  EXPECT_EQ(e.where().line, early_line);
  EXPECT_EQ(e.found(), "3.x");
}

TEST(ScanIo, NanRangeRejected) {
  TempDir dir;
  test::writeText(dir.file("n.csv"), std::string(kHeader) + "0.1,-0.2,nan,0,-1,-1\n");
  const ParseError e = expectParseError(dir.file("n.csv"));
  EXPECT_EQ(e.where().line, 2);
  EXPECT_EQ(e.field(), "range_m");
}

TEST(ScanIo, NegativeRangeRejected) {
  TempDir dir;
  test::writeText(dir.file("neg.csv"), std::string(kHeader) + "0.1,-0.2,2,0,-1,-1\n0.1,-0.3,-1.5,0,-1,-1\n");
  const ParseError e = expectParseError(dir.file("neg.csv"));
  EXPECT_EQ(e.where().line, 3);
  EXPECT_NE(e.expected().find("non-negative"), std::string::npos);
}

TEST(ScanIo, EmptyScanRejected) {
  TempDir dir;
  test::writeText(dir.file("e.csv"), std::string(kHeader) + "0.1,-0.2,0,0,-1,-1\n");  // only a no-return
  const ParseError e = expectParseError(dir.file("e.csv"));
  EXPECT_NE(std::string(e.what()).find("at least one return"), std::string::npos);
  test::writeText(dir.file("h.csv"), "# nothing here\n");
  EXPECT_THROW(io::readScan(dir.file("h.csv")), ParseError);
}

TEST(ScanIo, WrongColumnCountRejected) {
  TempDir dir;
  test::writeText(dir.file("c.csv"), std::string(kHeader) + "0.1,-0.2,2,0,-1\n");
  EXPECT_EQ(expectParseError(dir.file("c.csv")).field(), "columns");
}

TEST(ScanIo, UnknownHeaderRejected) {
  TempDir dir;
  test::writeText(dir.file("u.csv"), "a,b,c\n1,2,3\n");
  const ParseError e = expectParseError(dir.file("u.csv"));
  EXPECT_EQ(e.field(), "header");
  EXPECT_EQ(e.where().line, 1);
}

TEST(ScanIo, TruncatedBinaryNamesByteOffset) {
  TempDir dir;
  io::writeScanBinary(dir.file("s.pscan"), sampleScan(true));
  std::string bytes = test::readText(dir.file("s.pscan"));
  for (std::size_t cut : {bytes.size() - 5, std::size_t{30}}) {
    test::writeText(dir.file("cut.pscan"), bytes.substr(0, cut));
    const ParseError e = expectParseError(dir.file("cut.pscan"));
    ASSERT_TRUE(e.where().byte_offset.has_value()) << e.what();
    EXPECT_LE(*e.where().byte_offset, static_cast<std::int64_t>(cut));
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
}

TEST(ScanIo, BinaryNegativeRangeRejected) {
  TempDir dir;
  PolarScan s = sampleScan(false);
  s.samples[2].range = -1;
  io::writeScanBinary(dir.file("b.pscan"), s);
  const ParseError e = expectParseError(dir.file("b.pscan"));
  EXPECT_EQ(e.field(), "range");
  ASSERT_TRUE(e.where().byte_offset.has_value());
}

TEST(ScanIo, MissingFileIsFileError) { EXPECT_THROW(io::readScan("/nonexistent/scan.csv"), FileError); }

TEST(ScanIo, FuzzedInputsNeverCrash) {
  // Flip and truncate bytes of valid files: every outcome is a scan or an itmnav::Error.
  TempDir dir;
  io::writeScanBinary(dir.file("s.pscan"), sampleScan(true));
  io::writeScanCsv(dir.file("s.csv"), sampleScan(true));
  std::uint64_t state = 12345;  // fixed seed, printed on failure
  for (const char* name : {"s.pscan", "s.csv"}) {
    const std::string original = test::readText(dir.file(name));
    for (int trial = 0; trial < 300; ++trial) {
      std::string bytes = original;
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      const std::size_t at = (state >> 33) % bytes.size();
      bytes[at] = static_cast<char>(state >> 13);
      if (trial % 3 == 0) bytes.resize(at + 1);
      test::writeText(dir.file("fuzz"), bytes);
      try {
        const PolarScan s = io::readScan(dir.file("fuzz"));
        EXPECT_FALSE(s.samples.empty());
        for (const auto& p : s.samples) EXPECT_TRUE(p.range > 0) << "seed 12345 trial " << trial;
      } catch (const Error&) {
      }
    }
  }
}

}  // namespace
}  // namespace itmnav
