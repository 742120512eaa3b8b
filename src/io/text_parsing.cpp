#include "itmnav/io/text_parsing.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <type_traits>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>


namespace itmnav::io {

bool requireReadableFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw FileError(path, "cannot open file (missing or unreadable)");
  if (fs::is_directory(status)) throw FileError(path, "is a directory, not a file");
  const bool pipe = fs::is_fifo(status);
  if (!fs::is_regular_file(status) && !pipe) {
    throw FileError(path, "not a regular file (a device or socket): itmnav reads files and pipes only");
  }
  return pipe;
}

std::string readWholeFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool pipe = requireReadableFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "cannot open file (unreadable)");
  if (!pipe) {  // one read into a buffer of the file's size
    const auto size = fs::file_size(path, ec);
    if (ec) throw FileError(path, "cannot read its size: " + ec.message());
    std::string data(static_cast<std::size_t>(size), '\0');
    in.read(data.data(), static_cast<std::streamsize>(size));
    if (in.bad() || static_cast<std::uintmax_t>(in.gcount()) != size) throw FileError(path, "read failed");
    return data;
  }
  // A pipe: read until its end, up to a limit no scan, mesh or DEM of ours comes near.
  constexpr std::size_t kMaxPipeBytes = std::size_t{1} << 31;
  std::string data;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    data.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (data.size() > kMaxPipeBytes) throw FileError(path, "a pipe of more than 2 GiB: write it to a file first");
  }
  if (in.bad()) throw FileError(path, "read failed");
  return data;
}

FileBytes::FileBytes(const std::string& path) {
  if (requireReadableFile(path)) {
    data_ = readWholeFile(path);
    return;
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw FileError(path, "cannot open file (unreadable)");
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    ::close(fd);
    throw FileError(path, "cannot read its size");
  }
  size_ = static_cast<std::size_t>(st.st_size);
  if (size_ > 0) {
    void* m = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    if (m != MAP_FAILED) map_ = m;
  }
  ::close(fd);
  if (!map_ && size_ > 0) {  // a file system that cannot map: read it
    size_ = 0;
    data_ = readWholeFile(path);
  }
}

FileBytes::~FileBytes() {
  if (map_) ::munmap(map_, size_);
}

bool LineReader::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  std::size_t end = text_.find('\n', pos_);
  if (end == std::string_view::npos) end = text_.size();
  line = text_.substr(pos_, end - pos_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos_ = end + 1;
  ++line_;
  return true;
}

void splitFields(std::string_view line, char sep, std::vector<std::string_view>& out) {
  // Fields are written into the vector's own storage, grown only when a line has more fields
  // than any before it (a push_back and a trim per field took a third of a CSV scan's read),
  // and trimmed only where a field starts or ends with a space or tab.
  std::size_t n = 0;
  if (out.size() < 16) out.resize(16);
  const auto blank = [](char c) { return c == ' ' || c == '\t'; };
  const char* start = line.data();
  const char* const end = start + line.size();
  for (const char* p = start;; ++p) {
    if (p != end && *p != sep) continue;
    std::string_view field(start, static_cast<std::size_t>(p - start));
    if (!field.empty() && (blank(field.front()) || blank(field.back()))) field = trim(field);
    if (n == out.size()) out.resize(2 * n);
    out[n++] = field;
    if (p == end) break;
    start = p + 1;
  }
  out.resize(n);
}

std::vector<std::string_view> splitFields(std::string_view line, char sep) {
  std::vector<std::string_view> out;
  splitFields(line, sep, out);
  return out;
}

std::vector<std::string_view> splitWhitespace(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    std::size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

namespace {
/// A plain decimal ("-12.958": sign, at most 15 digits, at most one point, no exponent) parsed
/// exactly: its digits as an integer below 2^53 and a power of ten at most 1e15 are both exact
/// doubles, so the one division rounds correctly, as std::from_chars does. False for anything
/// else, which from_chars then parses (or refuses).
bool parsePlainDecimal(std::string_view token, double& value) {
  static constexpr double kPow10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};
  const char* p = token.data();
  const char* const end = p + token.size();
  const bool negative = p != end && *p == '-';
  if (negative) ++p;
  std::uint64_t digits = 0;
  int count = 0, decimals = 0;
  bool point = false;
  for (; p != end; ++p) {
    const char c = *p;
    if (c >= '0' && c <= '9') {
      if (++count > 15) return false;
      digits = digits * 10 + static_cast<std::uint64_t>(c - '0');
      decimals += point;
    } else if (c == '.' && !point) {
      point = true;
    } else {
      return false;
    }
  }
  if (count == 0) return false;
  value = static_cast<double>(digits) / kPow10[decimals];
  if (negative) value = -value;
  return true;
}

/// A plain integer ("-12": sign, at most 18 digits), exactly as std::from_chars reads it; false
/// for anything else, which from_chars then parses (or refuses).
bool parsePlainInteger(std::string_view token, std::int64_t& value) {
  const char* p = token.data();
  const char* const end = p + token.size();
  const bool negative = p != end && *p == '-';
  if (negative) ++p;
  if (p == end || end - p > 18) return false;
  std::int64_t v = 0;
  for (; p != end; ++p) {
    if (*p < '0' || *p > '9') return false;
    v = v * 10 + (*p - '0');
  }
  value = negative ? -v : v;
  return true;
}

/// The number in `token` into `value`, or false with `expected` set to what it should have been.
/// (A bool, not a std::optional: the optional's flag, stored as a byte and read back as a word
/// on return, stalled store forwarding on every number: a fifth of a CSV scan's parse time.)
template <class T>
bool parseNumber(std::string_view& token, T& value, const char*& expected) {
  token = trim(token);
  if constexpr (std::is_floating_point_v<T>) {
    if (!token.empty() && token.front() == '+') token.remove_prefix(1);
    if (parsePlainDecimal(token, value)) return true;
  } else if constexpr (std::is_same_v<T, std::int64_t>) {
    if (parsePlainInteger(token, value)) return true;
  }
  value = 0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  expected = std::is_floating_point_v<T> ? "a number" : "an integer";
  if (token.empty() || ec != std::errc() || ptr != token.data() + token.size()) return false;
  if constexpr (std::is_floating_point_v<T>) {
    expected = "a finite number";
    if (!std::isfinite(value)) return false;
  }
  return true;
}

template <class T, class Where>
T parseOrThrow(std::string_view token, const Where& where, std::string_view field) {
  const char* expected = nullptr;
  T value{};
  if (parseNumber<T>(token, value, expected)) return value;
  if constexpr (std::is_same_v<Where, LineReader>) {
    throw ParseError(where.location(), std::string(field), expected, std::string(token));
  } else {
    throw ParseError(where, std::string(field), expected, std::string(token));
  }
}
}  // namespace

double parseDouble(std::string_view token, const FileLocation& where, std::string_view field) {
  return parseOrThrow<double>(token, where, field);
}
std::int64_t parseInt(std::string_view token, const FileLocation& where, std::string_view field) {
  return parseOrThrow<std::int64_t>(token, where, field);
}
double parseDouble(std::string_view token, const LineReader& where, std::string_view field) {
  return parseOrThrow<double>(token, where, field);
}
std::int64_t parseInt(std::string_view token, const LineReader& where, std::string_view field) {
  return parseOrThrow<std::int64_t>(token, where, field);
}

}  // namespace itmnav::io
