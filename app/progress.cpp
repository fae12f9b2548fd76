#include "app/progress.h"

#include <cmath>
#include <cstdio>

namespace toponav::app {

Progress::Progress(std::string what, std::string unit, bool terminal, double every)
    : what_(std::move(what)), unit_(std::move(unit)), terminal_(terminal), every_(every),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

std::string Progress::duration(double s) {
  char b[48];
  const long t = std::lround(std::max(0.0, s));
  if (t < 60) std::snprintf(b, sizeof b, "%ld s", t);
  else if (t < 3600) std::snprintf(b, sizeof b, "%ld min %02ld s", t / 60, t % 60);
  else std::snprintf(b, sizeof b, "%ld h %02ld min", t / 3600, (t % 3600) / 60);
  return b;
}

std::string Progress::line(const std::string& unit, int done, int total, double elapsed) {
  char b[160];
  const int pct = total > 0 ? static_cast<int>(100.0 * done / total) : 100;
  std::snprintf(b, sizeof b, "%d/%d %s (%d %%), %s", done, total, unit.c_str(), pct, duration(elapsed).c_str());
  std::string s = b;
  if (done > 0 && done < total) s += ", about " + duration(elapsed / done * (total - done)) + " left";
  return s;
}

void Progress::update(int done, int total) {
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (terminal_) {
    if (done == last_done_ || (since < 0.1 && done < total)) return;
    const int width = 30, filled = total ? done * width / total : width;
    std::fprintf(stderr, "\r%s [%.*s%*s] %s   ", what_.c_str(), filled, "##############################", width - filled, "",
                 line(unit_, done, total, elapsed).c_str());
    drew_ = true;
  } else {
    if (since < every_ && done < total) return;
    if (done == total && done == last_done_) return;
    std::fprintf(stderr, "%s: %s\n", what_.c_str(), line(unit_, done, total, elapsed).c_str());
  }
  std::fflush(stderr);
  last_ = now;
  last_done_ = done;
}

void Progress::finish() {
  if (terminal_ && drew_) std::fprintf(stderr, "\n");
  drew_ = false;
}

}  // namespace toponav::app
