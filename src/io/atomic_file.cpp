#include "itmnav/io/atomic_file.h"

#include <atomic>
#include <system_error>
#include <unistd.h>

#include "itmnav/core/errors.h"

namespace itmnav::io {

namespace fs = std::filesystem;

fs::path temporarySibling(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  fs::path tmp = target;
  tmp += ".tmp" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  return tmp;
}

void commitTemporary(const fs::path& temporary, const fs::path& target) {
  std::error_code ec;
  fs::rename(temporary, target, ec);
  if (ec) {
    fs::remove(temporary, ec);
    throw FileError(target.string(), "cannot replace file: " + ec.message());
  }
}

void ensureDirectory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw FileError(dir.string(), "cannot create directory" + (ec ? ": " + ec.message() : ""));
  }
}

AtomicFile::AtomicFile(fs::path target, bool binary)
    : target_(std::move(target)), temporary_(temporarySibling(target_)) {
  out_.open(temporary_, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
  if (!out_) throw FileError(target_.string(), "cannot create file for writing");
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    fs::remove(temporary_, ec);
  }
}

void AtomicFile::commit() {
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok || out_.fail()) {
    std::error_code ec;
    fs::remove(temporary_, ec);
    committed_ = true;
    throw FileError(target_.string(), "write failed (disk full or I/O error)");
  }
  committed_ = true;
  commitTemporary(temporary_, target_);
}

}  // namespace itmnav::io
