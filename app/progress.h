#pragma once
/// @file
/// @brief Progress of a long command on standard error: on a terminal a bar redrawn in place with
/// an estimate of the time left; otherwise (a log file, a batch job) one plain line every few
/// seconds, so logs stay short and still show the run is alive.
#include <chrono>
#include <string>

namespace toponav::app {

class Progress {
 public:
  /// @param what the command's name, the start of every line ("eval")
  /// @param unit what is counted ("entries")
  /// @param terminal whether standard error is a terminal (isatty(2))
  /// @param every seconds between two lines when not a terminal
  Progress(std::string what, std::string unit, bool terminal, double every = 5.0);
  /// @brief Reports `done` of `total`; draws only when something visible changed or is due.
  void update(int done, int total);
  /// @brief Ends the bar's line on a terminal; nothing otherwise.
  void finish();
  /// @brief "12 s", "3 min 05 s", "1 h 02 min" (for lines and tests).
  static std::string duration(double seconds);
  /// @brief The text of one report, without the bar (for tests): "120/496 entries (24 %), 12 s,
  /// about 38 s left".
  static std::string line(const std::string& unit, int done, int total, double elapsed);

 private:
  std::string what_, unit_;
  bool terminal_;
  double every_;
  std::chrono::steady_clock::time_point start_, last_;
  int last_done_ = -1;
  bool drew_ = false;
};

}  // namespace toponav::app
