// Typed exceptions for invalid input and I/O at the API boundary.
// Expected outcomes (no path, goal outside the map) are statuses, never exceptions.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace itmnav {

/// Root of every exception the library throws on purpose.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// A caller passed a value that violates a documented pre-condition.
class InvalidArgument : public Error {
 public:
  explicit InvalidArgument(const std::string& message) : Error(message) {}
};

/// A file could not be opened, created, read or renamed.
class FileError : public Error {
 public:
  FileError(std::string file, const std::string& what);
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

/// Where in a file a problem was found: a 1-based text line or a byte offset.
struct FileLocation {
  std::string file;
  std::optional<std::int64_t> line;
  std::optional<std::int64_t> byte_offset;
};

/// The content of a file is not what the format requires.
/// The message reads "FILE:LINE: field 'F': expected E, got 'V'".
class ParseError : public Error {
 public:
  ParseError(FileLocation where, std::string field, std::string expected, std::string found);
  const FileLocation& where() const { return where_; }
  const std::string& field() const { return field_; }
  const std::string& expected() const { return expected_; }
  const std::string& found() const { return found_; }

 private:
  FileLocation where_;
  std::string field_, expected_, found_;
};

/// A configuration file (YAML) has an unknown key or a value of the wrong type.
class ConfigError : public Error {
 public:
  explicit ConfigError(const std::string& message) : Error(message) {}
};

}  // namespace itmnav
