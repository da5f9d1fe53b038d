#pragma once
//! @file progress.hpp
//! Progress lines on stderr, only on a terminal: the single plan's (`ProgressLine`, once the plan
//! has run 0.5 s, at most 10 times a second) and the "N/M done" counter of batch and campaigns.

#include <cstdio>
#include <string>

#include "sbmpo/planner.hpp"
#include "stderr_lines.hpp"

namespace sbmpo::app {

class ProgressLine {
 public:
  explicit ProgressLine(bool enabled) : enabled_(enabled) {}
  ~ProgressLine() { finish(); }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  template <class PlannerT>
  void attach(PlannerT& p) {
    if (enabled_) p.set_progress_callback(&ProgressLine::trampoline, this, 256);
  }
  void finish() {
    if (shown_) {
      std::fputs("\r\033[K", stderr);
      std::fflush(stderr);
      shown_ = false;
    }
  }

 private:
  static void trampoline(const sbmpo::Progress& p, void* user) {
    auto* self = static_cast<ProgressLine*>(user);
    if (p.elapsed_s < 0.5 || p.elapsed_s - self->last_ < 0.1) return;
    self->last_ = p.elapsed_s;
    std::fprintf(stderr, "\r\033[Ksbmpo-plan: %lld iterations, %lld nodes, best h %.3f, %.1f s",
                 static_cast<long long>(p.iterations), static_cast<long long>(p.nodes), p.best_heuristic,
                 p.elapsed_s);
    std::fflush(stderr);
    self->shown_ = true;
  }
  bool enabled_;
  bool shown_ = false;
  double last_ = -1.0;
};

//! "\r<text>" on stderr when enabled (a counter line), under the stderr lock.
inline void counter_line(bool enabled, const std::string& text) {
  if (!enabled) return;
  with_stderr([&] {
    std::fputs(("\r\033[K" + text).c_str(), stderr);
    std::fflush(stderr);
  });
}

//! Clear the counter line.
inline void clear_counter_line(bool enabled) {
  if (!enabled) return;
  with_stderr([] {
    std::fputs("\r\033[K", stderr);
    std::fflush(stderr);
  });
}

}  // namespace sbmpo::app
