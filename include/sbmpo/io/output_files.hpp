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
//!  - `install_signal_cleanup()`: on SIGINT, SIGTERM or SIGHUP every temporary still registered
//!    is removed (or, for an output opened with `keep_on_signal`, cut back to its last complete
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

#include "sbmpo/io/file_read.hpp"

namespace sbmpo::io {

namespace detail::out {

constexpr int kSlots = 64;
constexpr std::size_t kPathMax = 4096;

//! One temporary file the signal handler must clean up.
struct Slot {
  std::atomic<int> state{0};  //!< 0 free, 1 being filled, 2 live
  bool keep_on_signal = false;
  int fd = -1;
  std::atomic<long long> complete_bytes{0};  //!< keep_on_signal: length of the complete writes
  char temp[kPathMax] = {};
  char final_path[kPathMax] = {};
};

inline Slot g_slots[kSlots];
inline std::atomic<long> g_child_pid{0};

inline void on_signal(int sig) {
  for (Slot& s : g_slots) {
    if (s.state.load(std::memory_order_acquire) != 2) continue;
    if (s.keep_on_signal) {
      if (s.fd >= 0) (void)::ftruncate(s.fd, static_cast<off_t>(s.complete_bytes.load()));
      (void)::rename(s.temp, s.final_path);
    } else {
      (void)::unlink(s.temp);
    }
  }
  const long child = g_child_pid.load();
  if (child > 0) (void)::kill(static_cast<pid_t>(child), SIGTERM);
  ::_exit(128 + sig);
}

//! Blocks SIGINT, SIGTERM and SIGHUP in this thread for its lifetime.
class SignalBlock {
 public:
  SignalBlock() noexcept {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGHUP);
    pthread_sigmask(SIG_BLOCK, &set, &old_);
  }
  ~SignalBlock() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  SignalBlock(const SignalBlock&) = delete;
  SignalBlock& operator=(const SignalBlock&) = delete;

 private:
  sigset_t old_;
};

//! Register a temporary (call with signals blocked). Returns the slot index, or -1 if full.
inline int claim(const std::string& temp, const std::string& final_path, bool keep, int fd) noexcept {
  if (temp.size() >= kPathMax || final_path.size() >= kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (!g_slots[i].state.compare_exchange_strong(expected, 1)) continue;
    Slot& s = g_slots[i];
    std::memcpy(s.temp, temp.c_str(), temp.size() + 1);
    std::memcpy(s.final_path, final_path.c_str(), final_path.size() + 1);
    s.keep_on_signal = keep;
    s.fd = fd;
    s.complete_bytes.store(0);
    s.state.store(2, std::memory_order_release);
    return i;
  }
  return -1;
}

inline void release(int slot) noexcept {
  if (slot >= 0) g_slots[slot].state.store(0, std::memory_order_release);
}

inline std::string dirname_of(const std::string& p) {
  const auto slash = p.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return p.substr(0, slash);
}
inline std::string basename_of(const std::string& p) {
  const auto slash = p.find_last_of('/');
  return slash == std::string::npos ? p : p.substr(slash + 1);
}

//! The descriptor a path names directly ("-", /dev/stdout, /dev/fd/N, ...), or -1.
inline int descriptor_of(const std::string& p) noexcept {
  if (p == "-" || p == "/dev/stdout") return 1;
  if (p == "/dev/stderr") return 2;
  for (const char* prefix : {"/dev/fd/", "/proc/self/fd/", "/proc/thread-self/fd/"}) {
    const std::size_t n = std::strlen(prefix);
    if (p.size() > n && p.compare(0, n, prefix) == 0 &&
        p.find_first_not_of("0123456789", n) == std::string::npos && p.size() - n < 9)
      return std::atoi(p.c_str() + n);
  }
  return -1;
}

//! True when the process is a member of group `g` (supplementary groups included).
inline bool in_group(gid_t g) noexcept {
  if (g == ::getegid()) return true;
  gid_t groups[256];
  const int n = ::getgroups(256, groups);
  for (int i = 0; i < n; ++i)
    if (groups[i] == g) return true;
  return false;
}

//! The process umask, read once (the first call must come before threads start).
inline mode_t process_umask() noexcept {
  static const mode_t m = [] {
    const mode_t old = ::umask(022);
    ::umask(old);
    return old;
  }();
  return m;
}

//! Create and register a temporary in `folder`. Returns the fd (and `temp`, `slot`) or -1 and
//! sets errno.
inline int make_temp(const std::string& folder, const std::string& final_path, bool keep,
                     std::string& temp, int& slot) {
  std::string templ = folder + "/.sbmpo-XXXXXX";
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  SignalBlock block;
  const int fd = ::mkostemp(buf.data(), O_CLOEXEC);
  if (fd < 0) return -1;
  temp.assign(buf.data());
  slot = claim(temp, final_path, keep, fd);
  if (slot < 0) {
    ::unlink(temp.c_str());
    ::close(fd);
    errno = EMFILE;
    return -1;
  }
  return fd;
}

}  // namespace detail::out

//! Install the SIGINT / SIGTERM / SIGHUP cleanup (see the file comment). Call once, early.
inline void install_signal_cleanup() noexcept {
  (void)detail::out::process_umask();
  struct sigaction sa {};
  sa.sa_handler = &detail::out::on_signal;
  sigfillset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &sa, nullptr);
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
    namespace d = detail::out;
    const std::string q = "'" + target_.path + "'";
    if (fd_ < 0) return "cannot write " + q + ": not open";
    if (target_.mode == OutputMode::Descriptor) {
      fd_ = -1;
      return {};
    }
    if (target_.mode == OutputMode::WriteThrough) {
      const int rc = ::close(fd_);
      fd_ = -1;
      return rc == 0 ? std::string() : "cannot write " + q + ": " + std::strerror(errno);
    }
    if (::fsync(fd_) != 0 || ::close(fd_) != 0) {
      const int e = errno;
      fd_ = -1;
      abort();
      return "cannot write " + q + ": " + std::strerror(e);
    }
    fd_ = -1;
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
