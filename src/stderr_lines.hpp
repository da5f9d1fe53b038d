#pragma once
//! @file stderr_lines.hpp
//! sbmpo-plan's stderr: every message is ONE terminal-safe line (`say`), whole lines even from
//! several threads, the usage text only after a usage error (`usage_error`), and whatever a
//! library prints to std::cerr / std::clog re-emitted as prefixed lines.

#include <string>

namespace sbmpo::app {

constexpr int kExitSolved = 0;
constexpr int kExitNoSolution = 1;
constexpr int kExitInvalid = 2;

extern const char* const kUsage;

//! One line on stderr, made terminal-safe (user strings may hold escape bytes); serialised.
void say(const std::string& line);

//! A usage error: "sbmpo-plan: MSG", then the usage text; exit 2.
[[noreturn]] void usage_error(const std::string& msg);

//! Any other error: the one line "sbmpo-plan: MSG" (or MSG when it already names a file), exit 2.
[[noreturn]] void fail(const std::string& msg);

//! Route std::cerr and std::clog through whole, prefixed, terminal-safe lines.
void capture_library_stderr();

//! The stderr lock (progress lines, say()).
void lock_stderr();
void unlock_stderr();

//! Runs `f` with the stderr lock held (progress lines that must not interleave with say()).
template <class F>
void with_stderr(F&& f) {
  lock_stderr();
  try {
    f();
  } catch (...) {
    unlock_stderr();
    throw;
  }
  unlock_stderr();
}

}  // namespace sbmpo::app
