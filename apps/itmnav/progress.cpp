#include "progress.h"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>

namespace itmnav::cli {
namespace {

std::atomic<bool> g_quiet{false};
constexpr double kPlainPeriodS = 5;
constexpr int kBarWidth = 24;

std::string duration(double s) {
  char t[32];
  if (!std::isfinite(s)) return "?";
  if (s < 90) std::snprintf(t, sizeof t, "%.0f s", s);
  else if (s < 5400) std::snprintf(t, sizeof t, "%.0f min", s / 60);
  else std::snprintf(t, sizeof t, "%.1f h", s / 3600);
  return t;
}

}  // namespace

void setQuiet(bool quiet) { g_quiet = quiet; }
bool quiet() { return g_quiet; }

ProgressBar::ProgressBar(std::string what, int total)
    : what_(std::move(what)), total_(total), tty_(isatty(fileno(stderr)) == 1),
      start_(std::chrono::steady_clock::now()), last_print_(start_) {}

ProgressBar::~ProgressBar() {
  if (tty_ && !quiet() && done_ > 0 && done_ < total_) std::fputc('\n', stderr);  // an unfinished bar keeps its line
}

void ProgressBar::step(const std::string& detail, bool always) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  if (quiet()) return;
  const auto now = std::chrono::steady_clock::now();
  const bool last = done_ >= total_;
  if (tty_) {
    if (always) std::fprintf(stderr, "\r\033[K  %s\n", detail.c_str());
    draw(always ? std::string() : detail, false);
    if (last) std::fputc('\n', stderr);  // the finished bar keeps its line; what follows starts on the next
    return;
  }
  if (always || last || std::chrono::duration<double>(now - last_print_).count() >= kPlainPeriodS) {
    draw(detail, true);
    last_print_ = now;
  }
}

void ProgressBar::draw(const std::string& detail, bool plain) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? done_ / elapsed : 0;
  const double left = rate > 0 ? (total_ - done_) / rate : NAN;
  char stats[160];
  std::snprintf(stats, sizeof stats, "%d/%d %s, %.2f/s, %s left", done_, total_, what_.c_str(), rate, done_ >= total_ ? "0 s" : duration(left).c_str());
  if (plain) {
    std::fprintf(stderr, "  %s%s%s\n", stats, detail.empty() ? "" : ": ", detail.c_str());
  } else {
    const int filled = total_ > 0 ? static_cast<int>(kBarWidth * static_cast<double>(done_) / total_) : kBarWidth;
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kBarWidth, ' ');
    std::string line = "  [" + bar + "] " + stats + (detail.empty() ? "" : "  " + detail);
    if (line.size() > 160) line.resize(160);
    std::fprintf(stderr, "\r\033[K%s", line.c_str());
  }
  std::fflush(stderr);
}

}  // namespace itmnav::cli
