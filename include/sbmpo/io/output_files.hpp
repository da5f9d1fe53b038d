#pragma once
//! @file output_files.hpp
//! Writing outputs so that no file is ever harmed. POSIX only. The rules (also in the README,
//! "Outputs"):
//!  - `prepare_output()` checks a path before any planning: its folder exists and a file can be
//!    created in it (a temporary is created and removed at once), it is not a directory, a
//!    socket or a block device. Nothing is opened for writing, truncated or removed.
//!  - A regular file (or a path that does not exist yet) is written to a temporary
//!    `.sbmpo-XXXXXX` in the same folder, fsync'ed and renamed over the path at the end
//!    (`OutputWriter::commit`), so the old file stays whole until the new one is complete. The
//!    replacement keeps the old file's mode and owner (set on the temporary before any byte is
//!    written); a file owned by another user, of a group the process is not in, or made
//!    read-only (no write permission) is refused before planning unless running as root.
//!  - A symbolic link is followed: the file it points to is replaced through a temporary beside
//!    it (the link itself stays a link). A link to a missing file creates that file.
//!  - A character device or a FIFO (`/dev/null`, a terminal, a named pipe) is written through:
//!    opened and written, never renamed over, even as root.
//!  - `-`, `/dev/stdout`, `/dev/stderr`, `/dev/fd/N` and `/proc/self/fd/N` write to that file
//!    descriptor directly, whatever it is connected to (a file redirected with `>` is written
//!    through its descriptor, not replaced).
//!  - `find_clash()`: no output may be an input or another output. Existing files are compared
//!    by identity (st_dev, st_ino), files not yet there by their resolved path (canonical folder
//!    plus name), descriptors by number and by what they point to. Character devices never
//!    clash (writing to /dev/null twice harms nothing).
//!  - `install_signal_cleanup()`: on SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1/2, SIGXCPU,
//!    SIGXFSZ, SIGPIPE, SIGALRM, SIGVTALRM, SIGPROF or SIGPOLL (every catchable signal that
//!    terminates; a signal the process inherited as ignored stays ignored, so `nohup` works)
//!    every temporary still registered is removed (a temporary folder with its files) (or, for an output opened with `keep_on_signal`, cut back to its last complete
//!    write and renamed into place), a registered child process is sent SIGTERM, and the process
//!    exits with 128 + the signal number. The handler only calls async-signal-safe functions
//!    (unlink, ftruncate, rename, kill, _exit) on a fixed table of 64 paths, filled with the
//!    signals blocked in the creating thread. A signal delivered to another thread inside that
//!    window (between mkstemp and the table entry, a few microseconds) would miss the file, so
//!    sbmpo-plan creates temporaries only while one thread runs (before batch workers start).

#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <pthread.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "sbmpo/io/detail/temp_registry.hpp"
#include "sbmpo/io/file_read.hpp"

namespace sbmpo::io {

//! Install the signal cleanup (see the file comment) for every signal of
//! detail::out::kCleanupSignals that is not inherited as ignored. Call once, early.
inline void install_signal_cleanup() noexcept {
  (void)detail::out::process_umask();
  struct sigaction sa {};
  sa.sa_handler = &detail::out::on_signal;
  sigfillset(&sa.sa_mask);
  for (int sig : detail::out::kCleanupSignals) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;  // nohup, trap '' ...
    ::sigaction(sig, &sa, nullptr);
  }
}

//! A child process the signal handler should stop (0: none).
inline void set_cleanup_child(long pid) noexcept { detail::out::g_child_pid.store(pid); }

enum class OutputMode {
  Replace,       //!< a regular file (or a new one): temporary beside it, then rename
  WriteThrough,  //!< a character device or FIFO: opened and written, never renamed over
  Descriptor,    //!< "-", /dev/stdout, /dev/fd/N: written to that descriptor
};

//! An output path, checked (prepare_output) and ready to be written.
struct OutputTarget {
  std::string path;  //!< as given, for messages
  OutputMode mode = OutputMode::Replace;
  std::string file;     //!< Replace / WriteThrough: the file written (symbolic links resolved)
  int descriptor = -1;  //!< Descriptor: its number
  bool exists = false;  //!< an existing file (or an open descriptor)
  struct stat st {};    //!< of the existing file or descriptor
  FileId id;            //!< identity of the existing file or of what the descriptor points to
  std::string resolved; //!< a file not there yet: canonical folder + "/" + name
  bool is_char_device() const noexcept { return exists && S_ISCHR(st.st_mode); }
};

//! Check `path` as an output (see the file comment). Returns "" or the reason, which names it.
[[nodiscard]] inline std::string prepare_output(const std::string& path, OutputTarget& t) {
  namespace d = detail::out;
  t = OutputTarget{};
  t.path = path;
  const std::string q = "'" + path + "'";
  if (path.empty()) return "an output path is empty";
  const auto as_descriptor = [&](int fd) -> std::string {
    t.mode = OutputMode::Descriptor;
    t.descriptor = fd;
    if (::fstat(fd, &t.st) != 0) return "cannot write " + q + ": descriptor " + std::to_string(fd) + " is not open";
    t.exists = true;
    t.id = FileId::of(t.st);
    return {};
  };
  if (const int fd = d::descriptor_of(path); fd >= 0) return as_descriptor(fd);
  std::string p = path;
  struct stat st {};
  bool exists = false;
  for (int hops = 0;; ++hops) {
    if (hops > 40) return "cannot write " + q + ": too many levels of symbolic links";
    if (::lstat(p.c_str(), &st) != 0) {
      if (errno != ENOENT) return "cannot write " + q + ": " + std::strerror(errno);
      break;
    }
    if (!S_ISLNK(st.st_mode)) {
      exists = true;
      break;
    }
    char buf[d::kPathMax];
    const ssize_t n = ::readlink(p.c_str(), buf, sizeof buf - 1);
    if (n < 0) return "cannot write " + q + ": " + std::strerror(errno);
    std::string target(buf, static_cast<std::size_t>(n));
    if (const int fd = d::descriptor_of(target); fd >= 0) return as_descriptor(fd);
    if (target.rfind("pipe:", 0) == 0 || target.rfind("socket:", 0) == 0 || target.rfind("anon_inode:", 0) == 0)
      return "cannot write " + q + ": it names an open pipe or socket; use '-' for standard output";
    p = target[0] == '/' ? target : d::dirname_of(p) + "/" + target;
  }
  t.file = p;
  const std::string folder = d::dirname_of(p);
  if (exists) {
    t.exists = true;
    t.st = st;
    t.id = FileId::of(st);
    if (S_ISDIR(st.st_mode)) return "cannot write " + q + ": it is a directory";
    if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
      t.mode = OutputMode::WriteThrough;
      if (::access(p.c_str(), W_OK) != 0) return "cannot write " + q + ": " + std::strerror(errno);
      return {};
    }
    if (!S_ISREG(st.st_mode))
      return "cannot write " + q + ": it is " + file_type_text(st) +
             "; outputs go to regular files, character devices or FIFOs";
    if (::geteuid() != 0) {
      if (st.st_uid != ::geteuid())
        return "cannot write " + q + ": it is owned by user " + std::to_string(st.st_uid) +
               " and replacing it would change its owner; remove it or write elsewhere";
      if (st.st_gid != ::getegid() && !d::in_group(st.st_gid))
        return "cannot write " + q + ": its group " + std::to_string(st.st_gid) +
               " is not one of yours, and replacing it would change it";
      // A file its owner made read-only is not overwritten behind its back (rename could).
      if (::access(p.c_str(), W_OK) != 0) return "cannot write " + q + ": it is read-only";
    }
  } else {
    struct stat ds {};
    if (::stat(folder.c_str(), &ds) != 0)
      return "cannot write " + q + ": folder '" + folder + "': " + std::strerror(errno);
    if (!S_ISDIR(ds.st_mode)) return "cannot write " + q + ": '" + folder + "' is not a folder";
    char real[PATH_MAX];
    if (::realpath(folder.c_str(), real) == nullptr)
      return "cannot write " + q + ": folder '" + folder + "': " + std::strerror(errno);
    t.resolved = std::string(real) + "/" + d::basename_of(p);
  }
  // Writable folder: create (and remove at once) a temporary where the real one will go.
  std::string temp;
  int slot = -1;
  const int fd = d::make_temp(folder, p, false, temp, slot);
  if (fd < 0) return "cannot write " + q + ": cannot create a file in '" + folder + "': " + std::strerror(errno);
  {
    d::SignalBlock block;
    ::unlink(temp.c_str());
    d::release(slot);
  }
  ::close(fd);
  return {};
}

//! A named file of the run, for find_clash(): a role ("--out", "the scenario", ...) and a path.
struct RunFile {
  std::string role;
  std::string path;
  std::string note;  //!< optional, in parentheses after the path ("obstacles[2].mesh.file")
  std::string quoted() const { return "'" + path + "'" + (note.empty() ? std::string() : " (" + note + ")"); }
};

//! "" when no output is an input or another output; else the message naming both.
[[nodiscard]] inline std::string find_clash(const std::vector<std::pair<RunFile, const OutputTarget*>>& outputs,
                                            const std::vector<std::pair<RunFile, FileId>>& inputs) {
  const auto same = [](const OutputTarget& a, const OutputTarget& b) {
    if (a.is_char_device() || b.is_char_device()) return false;
    if (a.mode == OutputMode::Descriptor && b.mode == OutputMode::Descriptor && a.descriptor == b.descriptor)
      return true;
    if (a.exists && b.exists) return a.id == b.id;
    if (!a.exists && !b.exists) return a.resolved == b.resolved;
    return false;
  };
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const OutputTarget& a = *outputs[i].second;
    for (std::size_t j = i + 1; j < outputs.size(); ++j)
      if (same(a, *outputs[j].second))
        return outputs[i].first.role + " " + outputs[i].first.quoted() + " and " + outputs[j].first.role + " " +
               outputs[j].first.quoted() + " name the same file";
    if (a.is_char_device() || !a.exists) continue;
    for (const auto& [in, id] : inputs)
      if (a.id == id)
        return outputs[i].first.role + " " + outputs[i].first.quoted() + " would overwrite " + in.role + " " +
               in.quoted();
  }
  return {};
}

//! Writes one output by the rules of the file comment. Not copyable; abandons (removes its
//! temporary) on destruction unless committed.
class OutputWriter {
 public:
  OutputWriter() = default;
  OutputWriter(const OutputWriter&) = delete;
  OutputWriter& operator=(const OutputWriter&) = delete;
  ~OutputWriter() { abort(); }

  //! Open `t` for writing. `keep_on_signal`: a signal renames what was written so far into
  //! place instead of removing it (batch results). Returns "" or the reason.
  [[nodiscard]] std::string open(const OutputTarget& t, bool keep_on_signal = false) {
    namespace d = detail::out;
    abort();
    target_ = t;
    const std::string q = "'" + t.path + "'";
    switch (t.mode) {
      case OutputMode::Descriptor:
        fd_ = t.descriptor;
        return {};
      case OutputMode::WriteThrough:
        do {
          fd_ = ::open(t.file.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
        } while (fd_ < 0 && errno == EINTR);
        if (fd_ < 0) return "cannot write " + q + ": " + std::strerror(errno);
        return {};
      case OutputMode::Replace: break;
    }
    fd_ = d::make_temp(d::dirname_of(t.file), t.file, keep_on_signal, temp_, slot_);
    if (fd_ < 0) return "cannot write " + q + ": cannot create a temporary file: " + std::strerror(errno);
    if (t.exists) {
      // The owner first: chown clears the set-user-ID and set-group-ID bits.
      if ((t.st.st_uid != ::geteuid() || t.st.st_gid != ::getegid()) && ::fchown(fd_, t.st.st_uid, t.st.st_gid) != 0) {
        const int e = errno;
        abort();
        return "cannot write " + q + ": cannot keep its owner (" + std::strerror(e) + ")";
      }
      if (::fchmod(fd_, t.st.st_mode & 07777) != 0) {
        const int e = errno;
        abort();
        return "cannot write " + q + ": cannot keep its mode (" + std::strerror(e) + ")";
      }
    } else if (::fchmod(fd_, 0666 & ~d::process_umask()) != 0) {
      const int e = errno;
      abort();
      return "cannot write " + q + ": " + std::strerror(e);
    }
    return {};
  }

  //! Append `data` (all of it, or an error).
  [[nodiscard]] std::string write(std::string_view data) {
    if (fd_ < 0) return "cannot write '" + target_.path + "': not open";
    std::size_t off = 0;
    while (off < data.size()) {
      const ssize_t n = ::write(fd_, data.data() + off, data.size() - off);
      if (n < 0) {
        if (errno == EINTR) continue;
        return "cannot write '" + target_.path + "': " + std::strerror(errno);
      }
      off += static_cast<std::size_t>(n);
    }
    written_ += static_cast<long long>(data.size());
    if (slot_ >= 0) detail::out::g_slots[slot_].complete_bytes.store(written_);
    return {};
  }

  //! Finish: Replace fsyncs and renames the temporary over the file (then fsyncs the folder).
  [[nodiscard]] std::string commit() {
    std::string err = finish();
    if (err.empty()) err = publish();
    return err;
  }

  //! The first half of commit(): everything that can fail for a reason of the data (fsync,
  //! close: a full disk, a quota) but no rename. After it only publish() remains, so a set of
  //! outputs is finished first and published together (OutputPlan::commit_all).
  [[nodiscard]] std::string finish() {
    const std::string q = "'" + target_.path + "'";
    if (finished_) return {};
    if (fd_ < 0) return "cannot write " + q + ": not open";
    if (target_.mode == OutputMode::Descriptor) {
      fd_ = -1;
      finished_ = true;
      return {};
    }
    if (target_.mode == OutputMode::WriteThrough) {
      const int rc = ::close(fd_);
      fd_ = -1;
      finished_ = true;
      return rc == 0 ? std::string() : "cannot write " + q + ": " + std::strerror(errno);
    }
    if (::fsync(fd_) != 0 || ::close(fd_) != 0) {
      const int e = errno;
      fd_ = -1;
      abort();
      return "cannot write " + q + ": " + std::strerror(e);
    }
    fd_ = -1;
    finished_ = true;
    return {};
  }

  //! The second half of commit(): rename the finished temporary over the file.
  [[nodiscard]] std::string publish() {
    namespace d = detail::out;
    const std::string q = "'" + target_.path + "'";
    if (!finished_) return "cannot write " + q + ": not finished";
    finished_ = false;
    if (target_.mode != OutputMode::Replace) return {};
    if (::rename(temp_.c_str(), target_.file.c_str()) != 0) {
      const int e = errno;
      abort();
      return "cannot write " + q + ": " + std::strerror(e);
    }
    {
      d::SignalBlock block;
      d::release(slot_);
      slot_ = -1;
    }
    temp_.clear();
    const int dfd = ::open(d::dirname_of(target_.file).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
      ::fsync(dfd);
      ::close(dfd);
    }
    return {};
  }

  //! Give up: the temporary (if any) is removed; the target is untouched.
  void abort() noexcept {
    namespace d = detail::out;
    if (target_.mode != OutputMode::Descriptor && fd_ >= 0) ::close(fd_);
    fd_ = -1;
    finished_ = false;
    if (slot_ >= 0) {
      d::SignalBlock block;
      ::unlink(temp_.c_str());
      d::release(slot_);
      slot_ = -1;
    }
    temp_.clear();
  }

  //! The temporary being written (Replace mode), e.g. for a child process to fill.
  const std::string& temp_path() const noexcept { return temp_; }
  const OutputTarget& target() const noexcept { return target_; }

 private:
  OutputTarget target_;
  int fd_ = -1;
  int slot_ = -1;
  std::string temp_;
  long long written_ = 0;
  bool finished_ = false;
};

//! A scratch file (e.g. for a child process) in `folder`, removed on destruction and on a signal.
class ScratchFile {
 public:
  ScratchFile() = default;
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;
  ~ScratchFile() { remove(); }
  [[nodiscard]] std::string create(const std::string& folder) {
    remove();
    const int fd = detail::out::make_temp(folder, folder, false, path_, slot_);
    if (fd < 0) return "cannot create a scratch file in '" + folder + "': " + std::strerror(errno);
    ::close(fd);
    return {};
  }
  void remove() noexcept {
    if (slot_ < 0) return;
    detail::out::SignalBlock block;
    ::unlink(path_.c_str());
    detail::out::release(slot_);
    slot_ = -1;
  }
  const std::string& path() const noexcept { return path_; }

 private:
  std::string path_;
  int slot_ = -1;
};

//! Write `content` to `t` in one go (open, write, commit). Returns "" or the reason.
[[nodiscard]] inline std::string write_output(const OutputTarget& t, std::string_view content) {
  OutputWriter w;
  std::string err = w.open(t);
  if (err.empty()) err = w.write(content);
  if (err.empty()) err = w.commit();
  return err;
}

}  // namespace sbmpo::io
