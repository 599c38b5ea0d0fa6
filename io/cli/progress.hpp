#pragma once
// Progress for long runs, on stderr (README, "Progress"):
// - on a terminal: one line redrawn at most 4 times a second: label, pass (when there are several),
//   percentage, elapsed time and the estimated time left (ETA), or a free-text status when the total is
//   not known;
// - not on a terminal (a log file, CI): one plain line every `period` seconds (default 30), so that a
//   long batch run shows it is alive without filling the log;
// - AUVGRAV_PROGRESS=off silences it, AUVGRAV_PROGRESS=lines forces the periodic lines on a terminal,
//   AUVGRAV_PROGRESS=S sets the period of the lines to S seconds.

#include <chrono>
#include <string>

namespace auvgrav::cli {

class Progress {
 public:
  explicit Progress(std::string label);
  ~Progress();
  /// Which pass of how many is running ("pass 2/2 track"); 0 passes = do not show one.
  void set_pass(int pass, int passes, std::string what = {});
  /// fraction in [0, 1] of the current pass; the ETA covers the current pass.
  void update(double fraction, const std::string& detail = {});
  /// A free-text status (when the total is not known), same rate limits.
  void update_text(const std::string& text);
  void finish();
  double elapsed_s() const;

 private:
  bool due();
  void emit(const std::string& body);
  std::string label_;
  bool tty_;
  bool enabled_ = true;
  double period_s_ = 30;
  bool drawn_ = false;
  int pass_ = 0, passes_ = 0;
  std::string pass_what_;
  std::chrono::steady_clock::time_point start_, last_, pass_start_;
};

}  // namespace auvgrav::cli
