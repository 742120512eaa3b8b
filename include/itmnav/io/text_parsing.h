// Line-oriented text reading with precise error locations, shared by the text readers.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "itmnav/core/errors.h"

namespace itmnav::io {

/// Throws FileError unless `path` is a regular file or a pipe (a device such as /dev/zero, a
/// folder or a socket is refused before any read). Returns true for a pipe.
bool requireReadableFile(const std::string& path);
/// The whole file as bytes; throws FileError when it is missing, unreadable or not a file.
std::string readWholeFile(const std::string& path);

/// A file's bytes without a copy where it is a regular file: mapped read-only and populated up
/// front. Reading a 1.5 MB scan into fresh heap memory costs a page fault per 4 KB that the
/// copy touches (5 ms on a virtual machine, against 0.6 ms mapped). A pipe is read into memory.
/// Like every reader of a mapped file, it assumes the file is not truncated while it is read.
/// Throws FileError as readWholeFile does.
class FileBytes {
 public:
  explicit FileBytes(const std::string& path);
  ~FileBytes();
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;
  std::string_view view() const { return map_ ? std::string_view(static_cast<const char*>(map_), size_) : std::string_view(data_); }

 private:
  void* map_ = nullptr;
  std::size_t size_ = 0;
  std::string data_;  // a pipe's bytes, or an empty file's
};

/// Iterates over the lines of an in-memory text, tracking the 1-based line number. A UTF-8
/// byte-order mark at the start (spreadsheet exports) is skipped.
class LineReader {
 public:
  LineReader(std::string path, std::string_view text) : path_(std::move(path)), text_(text) {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;
  }
  /// A stretch of a file from the start of a line (no byte-order mark there), the line before
  /// it numbered `lines_before`.
  LineReader(std::string path, std::string_view text, std::int64_t lines_before)
      : path_(std::move(path)), text_(text), line_(lines_before) {}
  /// Next line without its terminator ("\n" or "\r\n"); false at the end.
  bool next(std::string_view& line);
  std::int64_t lineNumber() const { return line_; }
  /// Byte offset of the start of the next line.
  std::size_t offset() const { return pos_; }
  FileLocation location() const { return {path_, line_, std::nullopt}; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string_view text_;
  std::size_t pos_ = 0;
  std::int64_t line_ = 0;
};

/// Splits on `sep`, trimming spaces and tabs around each field.
std::vector<std::string_view> splitFields(std::string_view line, char sep);
/// The same into `out` (cleared first), reusing its storage line after line.
void splitFields(std::string_view line, char sep, std::vector<std::string_view>& out);
/// Splits on runs of whitespace.
std::vector<std::string_view> splitWhitespace(std::string_view line);
/// Without the spaces and tabs around it (inline: the readers call it for every field).
inline std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

/// Strict number parsing: the whole token must be a finite number, else ParseError.
double parseDouble(std::string_view token, const FileLocation& where, std::string_view field);
std::int64_t parseInt(std::string_view token, const FileLocation& where, std::string_view field);
/// The same at the reader's current line; the location is only built for an error (a reader
/// parsing a million lines spends no allocation per number on it).
double parseDouble(std::string_view token, const LineReader& where, std::string_view field);
std::int64_t parseInt(std::string_view token, const LineReader& where, std::string_view field);

}  // namespace itmnav::io
