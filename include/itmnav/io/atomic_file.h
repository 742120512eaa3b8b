// Writes that never leave a half file over a good one: write a sibling temporary, then rename.
#pragma once

#include <filesystem>
#include <fstream>

namespace itmnav::io {

/// A temporary file beside `target`; commit() renames it over `target`. If the object is
/// destroyed without commit() (an exception, say), the temporary is removed and `target` is
/// left untouched.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target, bool binary = true);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  const std::filesystem::path& temporaryPath() const { return temporary_; }
  /// Flushes, checks the stream and renames. Throws FileError on any failure.
  void commit();

 private:
  std::filesystem::path target_, temporary_;
  std::ofstream out_;
  bool committed_ = false;
};

/// A unique temporary path beside `target` (same directory, so rename is atomic), for writers
/// such as GDAL that open files themselves. Use with commitTemporary().
std::filesystem::path temporarySibling(const std::filesystem::path& target);
/// Renames `temporary` over `target`; on failure removes `temporary` and throws FileError.
void commitTemporary(const std::filesystem::path& temporary, const std::filesystem::path& target);

/// Creates `dir` (and parents) or throws FileError.
void ensureDirectory(const std::filesystem::path& dir);

}  // namespace itmnav::io
