#include "itmnav/core/errors.h"

#include <sstream>
#include <utility>

namespace itmnav {
namespace {

std::string describeLocation(const FileLocation& where) {
  std::ostringstream out;
  out << where.file;
  if (where.line) out << ":" << *where.line;
  if (where.byte_offset) out << ": byte " << *where.byte_offset;
  return out.str();
}

/// What was found, as a user can read it in a terminal: control and non-ASCII bytes as \xNN,
/// at most 100 characters (a binary file or a 10^9-character line is not printed whole).
std::string printable(const std::string& found) {
  constexpr std::size_t kMaxShown = 100;
  std::string out;
  for (std::size_t i = 0; i < found.size() && out.size() < kMaxShown; ++i) {
    const auto c = static_cast<unsigned char>(found[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  if (out.size() >= kMaxShown && found.size() > kMaxShown) out += "... (" + std::to_string(found.size()) + " bytes)";
  return out;
}

std::string parseMessage(const FileLocation& where, const std::string& field,
                         const std::string& expected, const std::string& found) {
  std::ostringstream out;
  out << describeLocation(where) << ": ";
  if (!field.empty()) out << "field '" << field << "': ";
  out << "expected " << expected;
  if (!found.empty()) out << ", got '" << printable(found) << "'";
  return out.str();
}

}  // namespace

FileError::FileError(std::string file, const std::string& what)
    : Error(file + ": " + what), file_(std::move(file)) {}

ParseError::ParseError(FileLocation where, std::string field, std::string expected,
                       std::string found)
    : Error(parseMessage(where, field, expected, found)),
      where_(std::move(where)),
      field_(std::move(field)),
      expected_(std::move(expected)),
      found_(std::move(found)) {}

}  // namespace itmnav
