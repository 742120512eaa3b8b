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

std::string parseMessage(const FileLocation& where, const std::string& field,
                         const std::string& expected, const std::string& found) {
  std::ostringstream out;
  out << describeLocation(where) << ": ";
  if (!field.empty()) out << "field '" << field << "': ";
  out << "expected " << expected;
  if (!found.empty()) out << ", got '" << found << "'";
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
