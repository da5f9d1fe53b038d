#pragma once
//! @file detail/temp_registry.hpp
//! The machinery of output_files.hpp: the fixed table of temporaries the signal handler cleans
//! up (async-signal-safe: only atomics, fixed char arrays, unlink, unlinkat, getdents64, rmdir,
//! ftruncate, rename, kill and _exit), temporary creation with the signals blocked, and path
//! helpers. A slot holds a temporary file, or a temporary FOLDER (a campaign being written): the
//! handler removes the folder's entries (one level) and then the folder.

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <fcntl.h>
#include <pthread.h>
#include <sys/syscall.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

namespace sbmpo::io {

namespace detail::out {

constexpr int kSlots = 64;
constexpr std::size_t kPathMax = 4096;

//! One temporary file the signal handler must clean up.
struct Slot {
  std::atomic<int> state{0};  //!< 0 free, 1 being filled, 2 live
  bool keep_on_signal = false;
  bool is_folder = false;  //!< a temporary folder: its entries and itself are removed
  int fd = -1;
  std::atomic<long long> complete_bytes{0};  //!< keep_on_signal: length of the complete writes
  char temp[kPathMax] = {};
  char final_path[kPathMax] = {};
};

inline Slot g_slots[kSlots];
inline std::atomic<long> g_child_pid{0};

//! The signals that end the process and after which the temporaries are removed: every
//! catchable signal whose default action terminates it (SIGKILL and SIGSTOP cannot be caught).
inline constexpr int kCleanupSignals[] = {SIGINT,  SIGTERM, SIGHUP,  SIGQUIT,   SIGUSR1, SIGUSR2, SIGXCPU,
                                          SIGXFSZ, SIGPIPE, SIGALRM, SIGVTALRM, SIGPROF, SIGPOLL};

//! Remove the entries of folder `path` (one level: a campaign folder holds files only) and the
//! folder. Async-signal-safe (raw getdents64 into a stack buffer, unlinkat, rmdir).
inline void remove_folder_now(const char* path) noexcept {
  const int dfd = ::open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC | O_NOFOLLOW);
  if (dfd >= 0) {
    alignas(8) char buf[8192];
    for (;;) {
      const long n = ::syscall(SYS_getdents64, dfd, buf, sizeof buf);
      if (n <= 0) break;
      for (long off = 0; off < n;) {
        // struct linux_dirent64: u64 ino, s64 off, u16 reclen, u8 type, char name[].
        unsigned short reclen = 0;
        std::memcpy(&reclen, buf + off + 16, sizeof reclen);
        const char* name = buf + off + 19;
        if (!(name[0] == '.' && (name[1] == '\0' || (name[1] == '.' && name[2] == '\0'))))
          (void)::unlinkat(dfd, name, 0);
        if (reclen == 0) break;
        off += reclen;
      }
    }
    ::close(dfd);
  }
  (void)::rmdir(path);
}

inline void on_signal(int sig) {
  for (Slot& s : g_slots) {
    if (s.state.load(std::memory_order_acquire) != 2) continue;
    if (s.is_folder) {
      remove_folder_now(s.temp);
    } else if (s.keep_on_signal) {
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

//! Blocks the cleanup signals (kCleanupSignals) in this thread for its lifetime.
class SignalBlock {
 public:
  SignalBlock() noexcept {
    sigset_t set;
    sigemptyset(&set);
    for (int sig : kCleanupSignals) sigaddset(&set, sig);
    pthread_sigmask(SIG_BLOCK, &set, &old_);
  }
  ~SignalBlock() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  SignalBlock(const SignalBlock&) = delete;
  SignalBlock& operator=(const SignalBlock&) = delete;

 private:
  sigset_t old_;
};

//! Register a temporary (call with signals blocked). Returns the slot index, or -1 if full.
inline int claim(const std::string& temp, const std::string& final_path, bool keep, int fd,
                 bool folder = false) noexcept {
  if (temp.size() >= kPathMax || final_path.size() >= kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (!g_slots[i].state.compare_exchange_strong(expected, 1)) continue;
    Slot& s = g_slots[i];
    std::memcpy(s.temp, temp.c_str(), temp.size() + 1);
    std::memcpy(s.final_path, final_path.c_str(), final_path.size() + 1);
    s.keep_on_signal = keep;
    s.is_folder = folder;
    s.fd = fd;
    s.complete_bytes.store(0);
    s.state.store(2, std::memory_order_release);
    return i;
  }
  return -1;
}

//! Register a temporary folder (call with signals blocked). The slot index, or -1 if full.
inline int claim_folder(const std::string& folder) noexcept {
  return claim(folder, folder, false, -1, true);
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

}  // namespace sbmpo::io
