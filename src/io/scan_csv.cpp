// CSV scan readers (itmnav, Ouster, Velodyne layouts) and the itmnav CSV writer.
#include <algorithm>
#include <exception>
#include <cmath>
#include <map>
#include <sstream>

#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"
#include "itmnav/io/atomic_file.h"
#include "itmnav/io/scan_io.h"
#include "itmnav/io/text_parsing.h"
#include "plain_threads.h"
#include "scan_format.h"


namespace itmnav::io {
namespace detail {
namespace {

const char* const kItmnavHeader = "azimuth_rad,elevation_rad,range_m,intensity,row,col";

enum class Layout { Itmnav, Ouster, Velodyne };

struct Columns {
  Layout layout = Layout::Itmnav;
  int azimuth = -1, elevation = -1, range = -1, intensity = -1, row = -1, col = -1;
  int packet = -1, block = -1, firing = -1, laser = -1;
  double angle_scale = 1.0;  // to radians
  std::size_t count = 0;
};

int find(const std::vector<std::string_view>& names, std::initializer_list<const char*> wanted) {
  for (const char* w : wanted) {
    auto it = std::find(names.begin(), names.end(), w);
    if (it != names.end()) return static_cast<int>(it - names.begin());
  }
  return -1;
}

bool identify(const std::vector<std::string_view>& names, Columns& c) {
  c.count = names.size();
  c.range = find(names, {"range_m"});
  c.intensity = find(names, {"intensity", "reflectivity"});
  c.laser = find(names, {"laser_id"});
  if (find(names, {"azimuth_rad"}) >= 0) {
    c.layout = Layout::Itmnav;
    c.azimuth = find(names, {"azimuth_rad"});
    c.elevation = find(names, {"elevation_rad"});
    c.row = find(names, {"row"});
    c.col = find(names, {"col"});
  } else if (c.laser >= 0) {
    c.layout = Layout::Velodyne;
    c.angle_scale = kDegree;
    c.azimuth = find(names, {"azimuth_deg"});
    c.elevation = find(names, {"elevation_deg"});
    c.packet = find(names, {"packet"});
    c.block = find(names, {"block"});
    c.firing = find(names, {"firing_seq"});
  } else if (find(names, {"azimuth_deg"}) >= 0) {
    c.layout = Layout::Ouster;
    c.angle_scale = kDegree;
    c.azimuth = find(names, {"azimuth_deg"});
    c.elevation = find(names, {"elevation_deg"});
    c.row = find(names, {"row"});
    c.col = find(names, {"col"});
  } else {
    return false;
  }
  const bool velodyne_columns = c.layout != Layout::Velodyne || (c.packet >= 0 && c.block >= 0 && c.firing >= 0);
  return c.azimuth >= 0 && c.elevation >= 0 && c.range >= 0 && velodyne_columns;
}

const char* layoutName(Layout l) {
  switch (l) {
    case Layout::Itmnav: return "itmnav-csv";
    case Layout::Ouster: return "ouster-csv";
    default: return "velodyne-csv";
  }
}

/// Reads `key=value` and itmnav `# key values` metadata from a comment line.
void readComment(std::string_view line, PolarScan& scan, LineReader& lines) {
  // Split by hand (no istringstream: its first use costs half a millisecond of locale set-up).
  const std::vector<std::string_view> words = splitWhitespace(line.substr(1));
  auto word = [&](std::size_t i) { return i < words.size() ? words[i] : std::string_view(); };
  const std::string_view key = word(0);
  if (key == "sensor_pose") {
    double v[7];
    for (std::size_t i = 0; i < 7; ++i) v[i] = parseDouble(word(i + 1), lines.location(), "sensor_pose");
    scan.sensor_pose = poseFromValues(v, lines.location());
    return;
  }
  if (key == "grid") {
    const auto rows = parseInt(word(1), lines.location(), "grid rows"), cols = parseInt(word(2), lines.location(), "grid cols");
    requireGridIndex(lines.location(), "grid rows", rows - 1, kMaxRows);
    requireGridIndex(lines.location(), "grid cols", cols - 1, kMaxCols);
    scan.rows = static_cast<std::int32_t>(rows);
    scan.cols = static_cast<std::int32_t>(cols);
    return;
  }
  if (key == "sensor") {
    scan.sensor = std::string(word(1));
    return;
  }
  // Ouster-style "key=value" pairs.
  for (const std::string_view pair : words) {
    const auto eq = pair.find('=');
    if (eq == std::string_view::npos) continue;
    const std::string k(pair.substr(0, eq));
    const std::string_view v = pair.substr(eq + 1);
    if (k == "rows" || k == "cols") {
      const auto n = parseInt(v, lines.location(), k);
      requireGridIndex(lines.location(), k == "rows" ? "rows" : "cols", n - 1, k == "rows" ? kMaxRows : kMaxCols);
      (k == "rows" ? scan.rows : scan.cols) = static_cast<std::int32_t>(n);
    }
    if (k == "prod_line") scan.sensor = std::string(v);
  }
}

std::string headerLine(const std::string& text, std::int64_t* line_number = nullptr) {
  LineReader lines("", text);
  std::string_view line;
  while (lines.next(line)) {
    line = trim(line);
    if (line.empty() || line.front() == '#') continue;
    if (line_number) *line_number = lines.lineNumber();
    return std::string(line);
  }
  return {};
}

}  // namespace

std::string csvScanKind(const std::string& text) {
  Columns c;
  const std::string header = headerLine(text);
  if (header.empty() || !identify(splitFields(header, ','), c)) return {};
  return layoutName(c.layout);
}

namespace {

/// The data rows of one stretch of the file (whole lines, the first numbered `first_line`),
/// parsed into `samples`; the first bad row throws.
struct RowChunk {
  std::vector<PolarSample> samples;
  std::int32_t max_row = -1, max_col = -1;
  int lasers = 0;  ///< Velodyne: one more than the largest laser id
};

void parseRows(const std::string& path, std::string_view text, std::int64_t first_line, const Columns& c, RowChunk& out) {
  LineReader lines(path, text, first_line - 1);
  std::string_view line;
  std::vector<std::string_view> fields;
  // Rows of 32 bytes or more (a guess: counting them costs a pass); reserved pages that stay
  // unused cost nothing.
  out.samples.reserve(std::max(out.samples.capacity(), text.size() / 32 + 1));
  while (lines.next(line)) {
    line = trim(line);
    if (line.empty() || line.front() == '#') continue;
    splitFields(line, ',', fields);
    if (fields.size() != c.count) {
      throw ParseError(lines.location(), "columns", std::to_string(c.count) + " comma-separated fields",
                       std::to_string(fields.size()) + " fields");
    }
    const LineReader& at = lines;  // the location is built only for an error
    const double range = parseDouble(fields[c.range], at, "range_m");
    if (range < 0 || range > kMaxRange) {
      throw ParseError(at.location(), "range_m", "a non-negative range of at most 1e5 m (0 = no return)", std::string(fields[c.range]));
    }
    const char* az_name = c.layout == Layout::Itmnav ? "azimuth_rad" : "azimuth_deg";
    const char* el_name = c.layout == Layout::Itmnav ? "elevation_rad" : "elevation_deg";
    const double az = parseDouble(fields[c.azimuth], at, az_name) * c.angle_scale;
    const double el = parseDouble(fields[c.elevation], at, el_name) * c.angle_scale;
    if (std::abs(el) > M_PI / 2 + 1e-9) {
      throw ParseError(at.location(), el_name, "an elevation within [-90, 90] degrees", std::string(fields[c.elevation]));
    }
    if (std::abs(az) > 2 * M_PI + 1e-9) {
      throw ParseError(at.location(), az_name, "an azimuth within [-360, 360] degrees", std::string(fields[c.azimuth]));
    }
    PolarSample s;
    s.range = range;
    s.elevation = std::clamp(el, -M_PI / 2, M_PI / 2);
    // Velodyne azimuth runs clockwise from +y; ours counter-clockwise from +x.
    s.azimuth = wrapTwoPi(c.layout == Layout::Velodyne ? M_PI / 2 - az : az);
    if (c.intensity >= 0) s.intensity = static_cast<float>(parseDouble(fields[c.intensity], at, "intensity"));
    if (c.layout == Layout::Velodyne) {
      // A VLP-16 packet holds 12 blocks of 2 firing sequences: each bounded before the column is
      // computed (a packet number of 5.6e18 once overflowed it: a fuzz finding).
      const auto packet = parseInt(fields[c.packet], at, "packet");
      const auto block = parseInt(fields[c.block], at, "block");
      const auto firing = parseInt(fields[c.firing], at, "firing_seq");
      requireGridIndex(at, "packet", packet, kMaxCols / 24);
      requireGridIndex(at, "block", block, 12);
      requireGridIndex(at, "firing_seq", firing, 2);
      const auto column = packet * 24 + block * 2 + firing;
      requireGridIndex(at, "packet/block/firing_seq column", column, kMaxCols);
      s.col = static_cast<std::int32_t>(column);
      const int laser = static_cast<int>(parseInt(fields[c.laser], at, "laser_id"));
      if (laser < 0 || laser > 255) throw ParseError(at.location(), "laser_id", "an id in [0, 255]", std::string(fields[c.laser]));
      out.lasers = std::max(out.lasers, laser + 1);
      if (range > 0) s.row = laser;  // remapped below
    } else if (c.row >= 0 && c.col >= 0) {
      const auto row = parseInt(fields[c.row], at, "row"), col = parseInt(fields[c.col], at, "col");
      requireGridIndex(at, "row", row, kMaxRows);
      requireGridIndex(at, "col", col, kMaxCols);
      s.row = static_cast<std::int32_t>(row);
      s.col = static_cast<std::int32_t>(col);
    }
    out.max_row = std::max(out.max_row, s.row);
    out.max_col = std::max(out.max_col, s.col);
    if (range == 0) continue;  // no-return
    out.samples.push_back(s);
  }
}

/// Files this large are parsed in stretches on several threads (smaller ones gain nothing).
constexpr std::size_t kParallelBytes = 1 << 20;

}  // namespace

PolarScan readScanCsvText(const std::string& path, std::string_view text) {
  PolarScan scan;
  LineReader lines(path, text);
  std::string_view line;
  Columns c;
  bool have_header = false;
  // The comments and the header, in order; then the rows.
  while (!have_header && lines.next(line)) {
    line = trim(line);
    if (line.empty()) continue;
    if (line.front() == '#') {
      readComment(line, scan, lines);
      continue;
    }
    if (!identify(splitFields(line, ','), c)) {
      throw ParseError(lines.location(), "header",
                       std::string("a scan CSV header such as '") + kItmnavHeader +
                           "' (Ouster: row,col,azimuth_deg,elevation_deg,range_m; Velodyne: packet,block,firing_seq,laser_id,"
                           "elevation_deg,azimuth_deg,range_m)",
                       std::string(line.substr(0, 80)));
    }
    have_header = true;
    if (c.layout == Layout::Ouster && scan.sensor.empty()) scan.sensor = "ouster";
    if (c.layout == Layout::Velodyne && scan.sensor.empty()) scan.sensor = "velodyne";
  }
  if (!have_header) {
    throw ParseError(lines.location(), "header", std::string("a CSV header line such as '") + kItmnavHeader + "'", "no header");
  }
  // The rows in stretches of whole lines parsed in parallel and joined in order. Lines are
  // counted only when a stretch fails: the first failing stretch is parsed again numbered from
  // its true first line, so that its error (the file's first) names it.
  const std::string_view rows = text.substr(std::min(lines.offset(), text.size()));
  // As many stretches as threads (more for a large file, for balance): with three stretches
  // on two threads one thread parses two thirds of the file.
  const std::size_t threads = availableThreads();
  const std::size_t parts =
      rows.size() < kParallelBytes ? 1 : std::min<std::size_t>(16 * threads, threads * (1 + rows.size() / (16 * kParallelBytes)));
  std::vector<std::string_view> stretch;
  for (std::size_t begin = 0; begin < rows.size();) {
    std::size_t end = stretch.size() + 1 == parts ? rows.size() : std::min(rows.size(), begin + rows.size() / parts);
    if (end < rows.size()) {
      const std::size_t newline = rows.find('\n', end);
      end = newline == std::string_view::npos ? rows.size() : newline + 1;
    }
    stretch.push_back(rows.substr(begin, end - begin));
    begin = end;
  }
  if (stretch.empty()) stretch.push_back(rows);  // a header and no rows: one empty stretch
  std::vector<RowChunk> chunks(stretch.size());
  // The first stretch's samples become the scan's: room for all of them there, so that the
  // others are appended without a copy of the first (or fresh pages for it).
  chunks[0].samples.reserve(rows.size() / 32 + 1);
  std::vector<char> failed(stretch.size(), 0);
  const std::int64_t header_lines = lines.lineNumber();
  // On plain threads: a scan is what a command reads first, before TBB has started.
  forEachOnPlainThreads(stretch.size(), [&](std::size_t i) {
    try {
      parseRows(path, stretch[i], i == 0 ? header_lines + 1 : 1, c, chunks[i]);
    } catch (...) {
      failed[i] = 1;
    }
  });
  for (std::size_t i = 0; i < stretch.size(); ++i) {
    if (!failed[i]) continue;
    const auto before = static_cast<std::int64_t>(std::count(rows.data(), stretch[i].data(), '\n'));
    RowChunk again;
    parseRows(path, stretch[i], header_lines + before + 1, c, again);  // throws, now with the file's line number
    throw Error(path + ": a stretch of rows failed to parse once but not twice (a bug)");
  }
  std::int32_t max_row = -1, max_col = -1;
  int lasers = 0;
  std::size_t total = 0;
  for (const RowChunk& k : chunks) total += k.samples.size();
  scan.samples = std::move(chunks[0].samples);
  scan.samples.reserve(total);
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    const RowChunk& k = chunks[i];
    if (i > 0) scan.samples.insert(scan.samples.end(), k.samples.begin(), k.samples.end());
    max_row = std::max(max_row, k.max_row);
    max_col = std::max(max_col, k.max_col);
    lasers = std::max(lasers, k.lasers);
  }
  if (c.layout == Layout::Velodyne) {
    // Rows: lasers ordered by elevation, top beam first (as Ouster's row 0).
    std::map<int, double> laser_elevation;
    for (const auto& s : scan.samples) laser_elevation[s.row] = s.elevation;
    std::vector<std::pair<double, int>> order;
    for (const auto& [laser, el] : laser_elevation) order.emplace_back(-el, laser);
    std::sort(order.begin(), order.end());
    std::map<int, int> row_of;
    for (std::size_t r = 0; r < order.size(); ++r) row_of[order[r].second] = static_cast<int>(r);
    for (auto& s : scan.samples) s.row = row_of[s.row];
    scan.rows = static_cast<std::int32_t>(lasers);
    scan.cols = max_col + 1;
  } else if (!scan.organized() && max_row >= 0 && max_col >= 0) {
    scan.rows = max_row + 1;
    scan.cols = max_col + 1;
  }
  return scan;  // readScan applies the rules every format shares (validateScan)
}

}  // namespace detail

void writeScanCsv(const std::string& path, const PolarScan& scan) {
  std::ostringstream out;
  out.precision(10);
  out << "# itmnav-scan 1\n";
  if (!scan.sensor.empty()) out << "# sensor " << scan.sensor << "\n";
  out << "# grid " << scan.rows << " " << scan.cols << "\n";
  out << "# sensor_pose " << detail::poseToText(scan.sensor_pose) << "\n";
  out << detail::kItmnavHeader << "\n";
  for (const auto& s : scan.samples) {
    out << s.azimuth << ',' << s.elevation << ',' << s.range << ',' << s.intensity << ',' << s.row << ',' << s.col << '\n';
  }
  const std::string text = std::move(out).str();
  AtomicFile file(path, false);
  file.stream() << text;
  file.commit();
}

}  // namespace itmnav::io
