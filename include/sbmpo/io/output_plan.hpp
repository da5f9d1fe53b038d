#pragma once
//! @file output_plan.hpp
//! The output plan of one invocation: every file it will write, checked before anything is
//! planned or written, and committed together at the end. Every mode of sbmpo-plan (single,
//! batch, shards, closed loop) goes through it; the rules of each file are output_files.hpp's.
//!
//!  1. `add_output()` for every output (prepare_output: folder exists and is writable, type,
//!     owner, mode) and `add_input()` for every input (the scenarios, ALL of them, and every mesh
//!     they name, in or out of a shard: scenario_inputs.hpp lists them without planning);
//!  2. `check()`: no output is an input or another output, by file identity with symbolic links
//!     followed (output_files.hpp, find_clash). Nothing has been written yet;
//!  3. `stage()` an output's content (a regular file: into its temporary beside it; a device, a
//!     FIFO or a descriptor: kept in memory) or `open_stream()` it to write rows as they come;
//!  4. `commit_all()`: every staged output is finished first (fsync, close: what a full disk or
//!     a quota makes fail), then the device / FIFO / descriptor outputs are written, and only
//!     then are the regular files renamed into place, with the cleanup signals blocked, so a
//!     failure or a signal before that point leaves every existing file as it was. Outputs
//!     never staged are not written.
//! Destruction without commit_all() removes every temporary.

#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

#include "sbmpo/io/file_read.hpp"
#include "sbmpo/io/output_files.hpp"

namespace sbmpo::io {

//! The identity of input `path` with symbolic links followed ("-": standard input); empty when
//! it does not exist.
inline FileId input_identity(const std::string& path) {
  struct stat st {};
  const int rc = path == "-" ? ::fstat(0, &st) : ::stat(path.c_str(), &st);
  return rc == 0 ? FileId::of(st) : FileId{};
}

class OutputPlan {
 public:
  OutputPlan() = default;
  OutputPlan(const OutputPlan&) = delete;
  OutputPlan& operator=(const OutputPlan&) = delete;

  //! An input of the invocation, compared with every output by identity.
  void add_input(const std::string& role, const std::string& path, const std::string& note = {}) {
    inputs_.push_back({RunFile{role, path, note}, input_identity(path)});
  }
  void add_input(RunFile file, FileId id) { inputs_.push_back({std::move(file), id}); }

  //! An output: checked now (prepare_output). Returns "" (and its index in `index`) or the reason.
  [[nodiscard]] std::string add_output(const std::string& role, const std::string& path, int* index = nullptr) {
    auto e = std::make_unique<Entry>();
    e->file = RunFile{role, path, {}};
    const std::string err = prepare_output(path, e->target);
    if (!err.empty()) return err;
    if (index != nullptr) *index = static_cast<int>(entries_.size());
    entries_.push_back(std::move(e));
    return {};
  }

  //! "" when no output is an input or another output; else the message naming both.
  [[nodiscard]] std::string check() const {
    std::vector<std::pair<RunFile, const OutputTarget*>> outs;
    for (const auto& e : entries_) outs.push_back({e->file, &e->target});
    return find_clash(outs, inputs_);
  }

  std::size_t size() const noexcept { return entries_.size(); }
  const std::vector<std::pair<RunFile, FileId>>& inputs() const noexcept { return inputs_; }
  const OutputTarget& target(int i) const { return entries_.at(static_cast<std::size_t>(i))->target; }
  //! True when output i goes to standard output.
  bool is_stdout(int i) const {
    const OutputTarget& t = target(i);
    return t.mode == OutputMode::Descriptor && t.descriptor == 1;
  }
  bool any_stdout() const {
    for (std::size_t i = 0; i < entries_.size(); ++i)
      if (is_stdout(static_cast<int>(i))) return true;
    return false;
  }

  //! Stage the whole content of output i (see the file comment). "" or the reason.
  [[nodiscard]] std::string stage(int i, std::string_view content) {
    Entry& e = *entries_.at(static_cast<std::size_t>(i));
    e.staged = true;
    if (e.target.mode != OutputMode::Replace) {
      e.pending.assign(content.data(), content.size());
      e.in_memory = true;
      return {};
    }
    std::string err = e.writer.open(e.target);
    if (err.empty()) err = e.writer.write(content);
    return err;
  }

  //! Open output i to be written piece by piece through writer(i) (rows as they finish).
  //! `keep_on_signal`: a signal keeps what was written so far (output_files.hpp).
  [[nodiscard]] std::string open_stream(int i, bool keep_on_signal = false) {
    Entry& e = *entries_.at(static_cast<std::size_t>(i));
    e.staged = true;
    return e.writer.open(e.target, keep_on_signal);
  }
  OutputWriter& writer(int i) { return entries_.at(static_cast<std::size_t>(i))->writer; }

  //! finish_all(), then publish_all(). "" or the first reason; on a failure before publishing
  //! nothing is published and every temporary is removed.
  [[nodiscard]] std::string commit_all() {
    std::string err = finish_all();
    if (err.empty()) err = publish_all();
    return err;
  }

  //! Every staged regular file fsync'ed and closed, then every device / FIFO / descriptor output
  //! written, signals NOT blocked (a FIFO may wait for its reader, and must stay interruptible).
  //! Nothing is renamed yet. On a failure every temporary is removed.
  [[nodiscard]] std::string finish_all() {
    for (auto& e : entries_) {
      if (!e->staged || e->in_memory) continue;
      if (std::string err = e->writer.finish(); !err.empty()) {
        abort_all();
        return err;
      }
    }
    for (auto& e : entries_) {
      if (!e->staged || !e->in_memory) continue;
      std::string err = write_output(e->target, e->pending);
      e->pending.clear();
      e->staged = e->in_memory = false;
      if (!err.empty()) {
        abort_all();
        return err;
      }
    }
    return {};
  }

  //! Rename every finished regular file into place, with the cleanup signals blocked: all of
  //! them or, on a signal before this call, none.
  [[nodiscard]] std::string publish_all() {
    detail::out::SignalBlock block;
    for (auto& e : entries_) {
      if (!e->staged) continue;
      e->staged = false;
      if (std::string err = e->writer.publish(); !err.empty()) {
        abort_all();
        return err;
      }
    }
    return {};
  }

  //! Give up every output not yet published: temporaries removed, targets untouched.
  void abort_all() noexcept {
    for (auto& e : entries_) {
      e->writer.abort();
      e->staged = false;
      e->in_memory = false;
      e->pending.clear();
    }
  }

 private:
  struct Entry {
    RunFile file;
    OutputTarget target;
    OutputWriter writer;
    std::string pending;  //!< staged content of a device / FIFO / descriptor output
    bool staged = false, in_memory = false;
  };
  std::vector<std::unique_ptr<Entry>> entries_;
  std::vector<std::pair<RunFile, FileId>> inputs_;
};

}  // namespace sbmpo::io
