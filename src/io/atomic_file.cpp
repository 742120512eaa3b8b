#include "itmnav/io/atomic_file.h"

#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <set>
#include <system_error>

#include "itmnav/core/errors.h"

namespace itmnav::io {

namespace fs = std::filesystem;

namespace {

/// Every temporary file or folder not yet committed or discarded.
struct Registry {
  std::mutex mutex;
  std::set<fs::path> paths;
};

Registry& registry() {
  static Registry* r = new Registry;  // never destroyed: the exit path may still need it
  return *r;
}

void forget(const fs::path& p) {
  std::lock_guard<std::mutex> lock(registry().mutex);
  registry().paths.erase(p);
}

std::string why(const std::error_code& ec) { return ec ? ": " + ec.message() : std::string(); }

/// Creates and removes a probe file: the only test of writability that also holds for root
/// and for file systems such as /proc. Each probe has a name of its own (process and count):
/// with the process id alone, two missions run side by side into one folder probed it at once
/// and one was refused ("File exists"). A name left by a process that died is skipped.
void probeWritable(const fs::path& dir, const fs::path& target, const std::string& what) {
  static std::atomic<unsigned> count{0};
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    const fs::path probe = dir / (".itmnav-probe-" + std::to_string(::getpid()) + "-" + std::to_string(count++));
    fd = ::open(probe.c_str(), O_CREAT | O_EXCL | O_WRONLY, 0600);
    if (fd >= 0) {
      ::close(fd);
      ::unlink(probe.c_str());
      return;
    }
    if (errno != EEXIST) break;
  }
  throw FileError(target.string(), what + ": cannot create files in folder '" + dir.string() + "': " + std::strerror(errno));
}

fs::path folderOf(const fs::path& target) {
  const fs::path parent = target.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

}  // namespace

fs::path temporarySibling(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  fs::path tmp = target;
  tmp += ".tmp" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  std::lock_guard<std::mutex> lock(registry().mutex);
  registry().paths.insert(tmp);
  return tmp;
}

void discardTemporary(const fs::path& temporary) {
  std::error_code ec;
  fs::remove_all(temporary, ec);
  forget(temporary);
}

void commitTemporary(const fs::path& temporary, const fs::path& target) {
  std::error_code ec;
  {
    std::lock_guard<std::mutex> lock(registry().mutex);
    fs::rename(temporary, target, ec);
    if (!ec) registry().paths.erase(temporary);
  }
  if (ec) {
    discardTemporary(temporary);
    const std::string reason = fs::is_directory(target) ? "it is a folder, not a file" : ec.message();
    throw FileError(target.string(), "cannot replace file: " + reason);
  }
}

void removeTemporariesAndExit(int exit_code) {
  registry().mutex.lock();  // held until the end: no commit starts after this
  for (const fs::path& p : registry().paths) {
    std::error_code ec;
    for (int attempt = 0; attempt < 3 && fs::exists(p, ec); ++attempt) fs::remove_all(p, ec);  // a writer may add files meanwhile
  }
  std::fflush(stdout);
  std::fflush(stderr);
  ::_exit(exit_code);
}

void ensureDirectory(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) throw FileError(dir.string(), "exists and is not a folder");
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw FileError(dir.string(), "cannot create folder" + why(ec));
}

void requireWritableFile(const fs::path& target, const std::string& what) {
  if (target.empty()) throw FileError(what, "an empty path: expected a file name");
  std::error_code ec;
  const fs::path dir = folderOf(target);
  if (!fs::is_directory(dir, ec)) {
    throw FileError(target.string(), what + ": its folder '" + dir.string() + "' does not exist (create it first)");
  }
  if (fs::is_directory(target, ec)) throw FileError(target.string(), what + ": is a directory, not a file");
  if (fs::exists(target, ec) && !fs::is_regular_file(target, ec)) {
    throw FileError(target.string(), what + ": exists and is not a regular file");
  }
  probeWritable(dir, target, what);
}

void requireWritableFolder(const fs::path& target, const OwnFileTest& ours, const std::string& what) {
  if (target.empty()) throw FileError(what, "an empty path: expected a folder name");
  std::error_code ec;
  if (fs::exists(target, ec)) {
    if (!fs::is_directory(target, ec)) throw FileError(target.string(), what + ": exists and is not a folder");
    for (const auto& entry : fs::directory_iterator(target, ec)) {
      const std::string name = entry.path().filename().string();
      if (!entry.is_regular_file(ec) || !ours(name)) {
        throw FileError(target.string(), what + ": the folder holds '" + name +
                                             "', which this command does not write: refusing to replace the folder (and lose it)");
      }
    }
  }
  const fs::path dir = folderOf(target);
  ensureDirectory(dir);
  probeWritable(dir, target, what);
}

AtomicFile::AtomicFile(fs::path target, bool binary)
    : target_(std::move(target)), temporary_(temporarySibling(target_)) {
  out_.open(temporary_, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
  if (!out_) {
    forget(temporary_);
    const fs::path dir = folderOf(target_);
    throw FileError(target_.string(), fs::is_directory(dir) ? "cannot create file for writing"
                                                            : "cannot create file: its folder '" + dir.string() + "' does not exist");
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    discardTemporary(temporary_);
  }
}

void AtomicFile::commit() {
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  committed_ = true;
  if (!ok || out_.fail()) {
    discardTemporary(temporary_);
    throw FileError(target_.string(), "write failed (disk full or I/O error)");
  }
  commitTemporary(temporary_, target_);
}

StagedFolder::StagedFolder(fs::path target, const OwnFileTest& ours) : target_(std::move(target)) {
  requireWritableFolder(target_, ours, "output folder");
  staging_ = temporarySibling(target_);
  std::error_code ec;
  fs::create_directory(staging_, ec);
  if (ec) {
    forget(staging_);
    throw FileError(target_.string(), "cannot create a temporary folder beside it" + why(ec));
  }
}

StagedFolder::~StagedFolder() {
  if (!committed_) discardTemporary(staging_);
}

void StagedFolder::commit() {
  committed_ = true;
  std::error_code ec;
  bool swapped = false;
  {
    std::lock_guard<std::mutex> lock(registry().mutex);
    if (fs::exists(target_, ec)) {
      // One atomic step: the target is the old folder or the new one, never neither.
      swapped = ::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) == 0;
      if (!swapped) {  // a file system without RENAME_EXCHANGE: move the old one aside first
        const fs::path aside = fs::path(staging_) += ".old";
        registry().paths.insert(aside);
        fs::rename(target_, aside, ec);
        if (!ec) fs::rename(staging_, target_, ec);
        if (ec) {
          std::error_code back;
          if (fs::exists(aside, back)) fs::rename(aside, target_, back);
          registry().paths.erase(aside);
        } else {
          registry().paths.erase(staging_);
          staging_ = aside;
          swapped = true;
        }
      }
    } else {
      fs::rename(staging_, target_, ec);
      if (!ec) registry().paths.erase(staging_);
    }
  }
  if (swapped) {  // staging_ now holds the old folder
    discardTemporary(staging_);
    return;
  }
  if (ec) {
    discardTemporary(staging_);
    throw FileError(target_.string(), "cannot put the new folder in place" + why(ec));
  }
}

}  // namespace itmnav::io
