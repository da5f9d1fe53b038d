//! @file stderr_lines.cpp
//! See stderr_lines.hpp.

#include "stderr_lines.hpp"

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <streambuf>
#include <string>

#include "sbmpo/io/text.hpp"

namespace sbmpo::app {

const char* const kUsage =
    "usage: sbmpo-plan SCENARIO.yaml [--out F.csv] [--summary F.json] [--plot F.png]\n"
    "                  [--partial] [--quiet] [--seed N]\n"
    "       sbmpo-plan batch SCENARIO.yaml... [--jobs N] [--shard K/N] [--out results.csv]\n"
    "                  [--quiet] [--seed N]\n"
    "       sbmpo-plan SCENARIO.yaml --closed-loop --out DIR [--open-loop] [--jobs N] [--shard K/N]\n"
    "                  [--run N] [--quiet] [--seed N]\n"
    "       sbmpo-plan --help | --version      ('--' ends the options: sbmpo-plan -- batch)\n";

namespace {
std::mutex g_stderr_mutex;
}

void lock_stderr() { g_stderr_mutex.lock(); }
void unlock_stderr() { g_stderr_mutex.unlock(); }

void say(const std::string& line) {
  const std::lock_guard<std::mutex> lock(g_stderr_mutex);
  std::fputs((io::terminal_safe(line) + "\n").c_str(), stderr);
  std::fflush(stderr);
}

void usage_error(const std::string& msg) {
  {
    const std::lock_guard<std::mutex> lock(g_stderr_mutex);
    std::fputs(("sbmpo-plan: " + io::terminal_safe(msg) + "\n" + kUsage).c_str(), stderr);
    std::fflush(stderr);
  }
  std::exit(kExitInvalid);
}

void fail(const std::string& msg) {
  say(msg.rfind("sbmpo-plan: ", 0) == 0 ? msg : "sbmpo-plan: " + msg);
  std::exit(kExitInvalid);
}

namespace {

//! Whatever a library writes to std::cerr or std::clog (FCL prints some warnings there) leaves
//! as whole, terminal-safe lines prefixed "sbmpo-plan: library: ", never unprefixed.
class PrefixedLines : public std::streambuf {
 protected:
  int overflow(int ch) override {
    if (ch == traits_type::eof()) return traits_type::not_eof(ch);
    line_ += static_cast<char>(ch);
    if (ch == '\n') flush_line();
    return ch;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    for (std::streamsize i = 0; i < n; ++i) overflow(static_cast<unsigned char>(s[i]));
    return n;
  }
  int sync() override {
    flush_line();
    return 0;
  }

 private:
  static void flush_line() {
    if (line_.empty()) return;
    if (line_.back() == '\n') line_.pop_back();
    if (!line_.empty()) say("sbmpo-plan: library: " + line_);
    line_.clear();
  }
  static thread_local std::string line_;
};
thread_local std::string PrefixedLines::line_;

}  // namespace

void capture_library_stderr() {
  static PrefixedLines buf;
  std::cerr.rdbuf(&buf);
  std::clog.rdbuf(&buf);
}

}  // namespace sbmpo::app
