// Writes that never leave a half file over a good one: write a sibling temporary, then rename.
// Every temporary is registered so that an interrupted process can remove them all
// (removeTemporariesAndExit, for the CLI's SIGINT/SIGTERM watcher).
#pragma once

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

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

/// A multi-file output (a world, a mission) written into a temporary folder beside `target`
/// and put in place whole by commit(): the target folder is always either the old one or the
/// complete new one. An existing target is replaced only when every entry in it is a file the
/// output itself writes (`ours`, by name: world.json, itm_003.ply, ...): a folder holding
/// anything else is refused before any work, since replacing it would lose that.
/// Destroyed without commit(), the temporary folder is removed.
using OwnFileTest = std::function<bool(const std::string& name)>;

class StagedFolder {
 public:
  StagedFolder(std::filesystem::path target, const OwnFileTest& ours);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  /// Where the files go until commit().
  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& target() const { return target_; }
  /// Swaps the staged folder into place atomically (the old folder, if any, is then removed).
  void commit();

 private:
  std::filesystem::path target_, staging_;
  bool committed_ = false;
};

/// Checks, before any work, that `target` can be written as a file: its folder exists and is
/// writable, and `target` is not a folder. Throws FileError naming `what` (a flag) and the path.
void requireWritableFile(const std::filesystem::path& target, const std::string& what);
/// The same for a folder output (see StagedFolder for `ours`).
void requireWritableFolder(const std::filesystem::path& target, const OwnFileTest& ours, const std::string& what);

/// A unique temporary path beside `target` (same directory, so rename is atomic), for writers
/// such as GDAL that open files themselves. Use with commitTemporary() or discardTemporary().
std::filesystem::path temporarySibling(const std::filesystem::path& target);
/// Renames `temporary` over `target`; on failure removes `temporary` and throws FileError.
void commitTemporary(const std::filesystem::path& temporary, const std::filesystem::path& target);
/// Removes a temporary (file or folder) that will not be committed.
void discardTemporary(const std::filesystem::path& temporary);

/// Removes every registered temporary, then ends the process with `exit_code` without
/// running destructors or atexit handlers (another thread may be mid-write). Commits that
/// have not started by then never will.
[[noreturn]] void removeTemporariesAndExit(int exit_code);

/// Creates `dir` (and parents) or throws FileError.
void ensureDirectory(const std::filesystem::path& dir);

}  // namespace itmnav::io
