#include "dexwrench/progress.h"

#include <cstdio>
#include <cstdlib>
#include <unistd.h>

namespace dexwrench {

Progress::Progress(std::string label, std::int64_t total, bool quiet, std::int64_t done)
    : label_(std::move(label)), total_(total > 0 ? total : 1), done_(done), first_(done),
      tty_(isatty(STDERR_FILENO) != 0) {
  // On a terminal: a bar redrawn in place. Elsewhere (logs, CI): a line every ~10%.
  enabled_ = !quiet;
  start_ = last_draw_ = std::chrono::steady_clock::now();
}

Progress::~Progress() {
  if (!finished_) finish();
}

void Progress::advance(std::int64_t steps) {
  const std::int64_t before = done_;
  done_ += steps;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (tty_) {
    if (now - last_draw_ > std::chrono::milliseconds(100) || done_ >= total_) {
      last_draw_ = now;
      draw(false);
    }
  } else if (done_ * 10 / total_ != before * 10 / total_) {
    draw(false);
  }
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  // Off a terminal the last advance already printed the full line.
  if (enabled_ && (tty_ || done_ < total_)) draw(true);
}

void Progress::draw(bool final) {
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const int width = 30;
  const int filled = static_cast<int>(width * std::min<std::int64_t>(done_, total_) / total_);
  std::string bar(filled, '=');
  if (filled < width) bar += '>' + std::string(width - filled - 1, ' ');
  // The time left at this process's rate so far.
  char eta[48] = "";
  if (!final && done_ > first_ && done_ < total_)
    std::snprintf(eta, sizeof eta, "  ETA %.1f s", seconds / static_cast<double>(done_ - first_) *
                                                       static_cast<double>(total_ - done_));
  std::fprintf(stderr, "%s%-24s [%s] %lld/%lld  %.1f s%s%s", tty_ ? "\r" : "", label_.c_str(),
               bar.c_str(), static_cast<long long>(done_), static_cast<long long>(total_), seconds, eta,
               (final || !tty_) ? "   \n" : "   ");
  std::fflush(stderr);
}

}  // namespace dexwrench
