// The compact binary scan format (layout documented in scan_io.h).
#include <cmath>
#include <cstring>

#include "itmnav/core/errors.h"
#include "itmnav/io/atomic_file.h"
#include "itmnav/io/scan_io.h"
#include "scan_format.h"

namespace itmnav::io {
namespace detail {
namespace {

constexpr char kMagic[8] = {'I', 'T', 'M', 'S', 'C', 'A', 'N', '1'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kSampleBytes = 24;

class ByteReader {
 public:
  ByteReader(const std::string& path, std::string_view bytes) : path_(path), bytes_(bytes) {}
  template <class T>
  T get(const char* field) {
    if (pos_ + sizeof(T) > bytes_.size()) {
      throw ParseError({path_, std::nullopt, static_cast<std::int64_t>(pos_)}, field,
                       std::to_string(sizeof(T)) + " more bytes", "truncated file");
    }
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::size_t pos() const { return pos_; }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  void skip(std::size_t n) { pos_ += n; }

 private:
  const std::string& path_;
  std::string_view bytes_;
  std::size_t pos_ = 0;
};

template <class T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

}  // namespace

bool isBinaryScan(std::string_view bytes) {
  return bytes.size() >= sizeof(kMagic) && std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) == 0;
}

PolarScan readScanBinaryBytes(const std::string& path, std::string_view bytes) {
  if (!isBinaryScan(bytes)) {
    throw ParseError({path, std::nullopt, 0}, "magic", "the 8 bytes 'ITMSCAN1'", std::string(bytes.substr(0, 8)));
  }
  ByteReader in(path, bytes);
  in.skip(sizeof(kMagic));
  const auto version_at = static_cast<std::int64_t>(in.pos());
  const auto version = in.get<std::uint32_t>("version");
  if (version != kVersion) {
    throw ParseError({path, std::nullopt, version_at}, "version", "format version 1", std::to_string(version));
  }
  in.get<std::uint32_t>("reserved");
  double pose[7];
  const auto pose_at = static_cast<std::int64_t>(in.pos());
  for (double& v : pose) v = in.get<double>("sensor_pose");
  PolarScan scan;
  scan.sensor_pose = poseFromValues(pose, {path, std::nullopt, pose_at});
  scan.rows = in.get<std::int32_t>("rows");
  scan.cols = in.get<std::int32_t>("cols");
  const auto name_at = static_cast<std::int64_t>(in.pos());
  const auto name_length = in.get<std::uint32_t>("sensor name length");
  if (name_length > in.remaining()) {
    throw ParseError({path, std::nullopt, name_at}, "sensor name length",
                     "at most " + std::to_string(in.remaining()) + " bytes", std::to_string(name_length));
  }
  scan.sensor = std::string(bytes.substr(in.pos(), name_length));
  in.skip(name_length);
  const auto count_at = static_cast<std::int64_t>(in.pos());
  const auto count = in.get<std::uint64_t>("count");
  if (count > in.remaining() / kSampleBytes) {
    throw ParseError({path, std::nullopt, static_cast<std::int64_t>(in.pos() + in.remaining() / kSampleBytes * kSampleBytes)},
                     "samples", std::to_string(count) + " samples of 24 bytes (count at byte " + std::to_string(count_at) + ")",
                     "truncated file with " + std::to_string(in.remaining() / kSampleBytes) + " whole samples");
  }
  scan.samples.resize(count);
  for (auto& s : scan.samples) {
    const auto at = static_cast<std::int64_t>(in.pos());
    s.azimuth = in.get<float>("azimuth");
    s.elevation = in.get<float>("elevation");
    s.range = in.get<float>("range");
    s.intensity = in.get<float>("intensity");
    s.row = in.get<std::int32_t>("row");
    s.col = in.get<std::int32_t>("col");
    if (!std::isfinite(s.azimuth) || !std::isfinite(s.elevation)) {
      throw ParseError({path, std::nullopt, at}, "azimuth/elevation", "finite angles", "NaN or infinite");
    }
    if (!(s.range > 0) || !std::isfinite(s.range)) {
      throw ParseError({path, std::nullopt, at + 8}, "range", "a finite positive range", std::to_string(s.range));
    }
  }
  return scan;  // readScan applies the rules every format shares (validateScan)
}

}  // namespace detail

void writeScanBinary(const std::string& path, const PolarScan& scan) {
  const std::string out = scanBinaryBytes(scan);
  AtomicFile file(path);
  file.stream().write(out.data(), static_cast<std::streamsize>(out.size()));
  file.commit();
}

std::string scanBinaryBytes(const PolarScan& scan) {
  std::string out;
  out.reserve(128 + scan.samples.size() * detail::kSampleBytes);
  out.append(detail::kMagic, sizeof(detail::kMagic));
  detail::put(out, detail::kVersion);
  detail::put(out, std::uint32_t{0});
  const Eigen::Quaterniond q(scan.sensor_pose.rotation());
  const auto& t = scan.sensor_pose.translation();
  for (double v : {t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()}) detail::put(out, v);
  detail::put(out, scan.rows);
  detail::put(out, scan.cols);
  detail::put(out, static_cast<std::uint32_t>(scan.sensor.size()));
  out += scan.sensor;
  detail::put(out, static_cast<std::uint64_t>(scan.samples.size()));
  for (const auto& s : scan.samples) {
    detail::put(out, static_cast<float>(s.azimuth));
    detail::put(out, static_cast<float>(s.elevation));
    detail::put(out, static_cast<float>(s.range));
    detail::put(out, s.intensity);
    detail::put(out, s.row);
    detail::put(out, s.col);
  }
  return out;
}

}  // namespace itmnav::io
