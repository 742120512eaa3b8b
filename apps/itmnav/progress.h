// Progress of long commands on stderr (stdout stays machine-readable): on a terminal one line
// redrawn in place with a bar, the count, the rate and the time left; elsewhere (a log, a pipe, a
// Slurm job) a plain line at most every few seconds and at the end; nothing with --quiet. The
// library reports progress through callbacks; only the CLI prints.
#pragma once

#include <chrono>
#include <mutex>
#include <string>

namespace itmnav::cli {

/// --quiet: no progress at all (errors still print).
void setQuiet(bool quiet);
bool quiet();

class ProgressBar {
 public:
  /// `what` names the items ("missions", "scans"); `total` of them.
  ProgressBar(std::string what, int total);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// One more item done (thread-safe). `detail` (the item's one-line summary) is shown beside the
  /// bar on a terminal and with each plain line; `always` prints it on a line of its own whatever
  /// the period (a failure).
  void step(const std::string& detail = "", bool always = false);

 private:
  void draw(const std::string& detail, bool final_line);
  std::string what_;
  int total_, done_ = 0;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_print_;
  std::mutex mutex_;
};

}  // namespace itmnav::cli
