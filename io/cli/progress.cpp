#include "cli/progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace auvgrav::cli {

Progress::Progress(std::string label)
    : label_(std::move(label)),
      tty_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_(start_),
      pass_start_(start_) {
  if (const char* e = std::getenv("AUVGRAV_PROGRESS")) {
    if (std::strcmp(e, "off") == 0) {
      enabled_ = false;
    } else if (std::strcmp(e, "lines") == 0) {
      tty_ = false;
    } else {
      char* end = nullptr;
      const double s = std::strtod(e, &end);
      if (end != e && *end == '\0' && s > 0) {
        period_s_ = s;
        tty_ = false;
      }
    }
  }
}

Progress::~Progress() { finish(); }

double Progress::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::set_pass(int pass, int passes, std::string what) {
  pass_ = pass;
  passes_ = passes;
  pass_what_ = std::move(what);
  pass_start_ = std::chrono::steady_clock::now();
}

bool Progress::due() {
  if (!enabled_) return false;
  const auto now = std::chrono::steady_clock::now();
  const auto min_gap = tty_ ? std::chrono::duration<double>(0.25) : std::chrono::duration<double>(period_s_);
  // Not on a terminal, the first line also waits one period: short runs print nothing.
  if ((drawn_ || !tty_) && now - last_ < min_gap) return false;
  last_ = now;
  return true;
}

void Progress::emit(const std::string& body) {
  std::string pass;
  if (passes_ > 1) {
    pass = " pass " + std::to_string(pass_) + "/" + std::to_string(passes_);
    if (!pass_what_.empty()) pass += " (" + pass_what_ + ")";
  }
  if (tty_) {
    std::fprintf(stderr, "\r%s%s: %s   ", label_.c_str(), pass.c_str(), body.c_str());
  } else {
    std::fprintf(stderr, "%s%s: %s\n", label_.c_str(), pass.c_str(), body.c_str());
  }
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::update(double fraction, const std::string& detail) {
  if (!due()) return;
  if (fraction < 0) fraction = 0;
  if (fraction > 1) fraction = 1;
  const double el = elapsed_s();
  const double el_pass = std::chrono::duration<double>(std::chrono::steady_clock::now() - pass_start_).count();
  char buf[160];
  if (fraction > 1e-3) {
    std::snprintf(buf, sizeof buf, "%5.1f %%  elapsed %.0f s  ETA %.0f s", 100.0 * fraction, el,
                  el_pass * (1.0 - fraction) / fraction);
  } else {
    std::snprintf(buf, sizeof buf, "%5.1f %%  elapsed %.0f s", 100.0 * fraction, el);
  }
  emit(detail.empty() ? std::string(buf) : std::string(buf) + "  " + detail);
}

void Progress::update_text(const std::string& text) {
  if (!due()) return;
  char buf[64];
  std::snprintf(buf, sizeof buf, "  (elapsed %.0f s)", elapsed_s());
  emit(text + buf);
}

void Progress::finish() {
  if (enabled_ && tty_ && drawn_) {
    std::fprintf(stderr, "\r%s done in %.1f s%40s\n", label_.c_str(), elapsed_s(), "");
  }
  drawn_ = false;
}

}  // namespace auvgrav::cli
