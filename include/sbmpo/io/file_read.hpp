#pragma once
//! @file file_read.hpp
//! Reading an input file with a size cap that holds before anything grows, and the identity of a
//! file (device and inode) used to tell inputs and outputs apart. POSIX only.
//!
//! `read_capped(path, max_bytes, kind, out)`:
//!  - `path` "-" is standard input (descriptor 0, never closed);
//!  - the type is checked on the open descriptor (fstat); `RegularFile` inputs are opened with
//!    O_NONBLOCK, so a FIFO or a device in their place cannot block the open or feed it forever;
//!  - `InputKind::RegularFile` (meshes) refuses anything but a regular file at once;
//!    `InputKind::Stream` (scenarios) also takes FIFOs, pipes, terminals and character devices,
//!    read with blocking I/O like any other program's stdin;
//!  - at most `max_bytes` are read: a regular file larger than that is refused from its size,
//!    a stream once one more byte arrives (`/dev/zero` fails after `max_bytes`, in milliseconds).
//! Returns an empty string on success, else the reason, without the path (the caller names it).

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

namespace sbmpo::io {

//! A file's identity: device and inode of an existing file.
struct FileId {
  bool valid = false;
  dev_t dev = 0;
  ino_t ino = 0;
  bool operator==(const FileId& o) const noexcept {
    return valid && o.valid && dev == o.dev && ino == o.ino;
  }
  static FileId of(const struct stat& st) noexcept { return FileId{true, st.st_dev, st.st_ino}; }
};

enum class InputKind {
  RegularFile,  //!< regular files only (meshes)
  Stream,       //!< regular files, FIFOs, pipes, terminals, character devices (scenarios)
};

//! "16 MiB", "512 MiB", "3 KiB", "12 B".
inline std::string byte_size_text(std::size_t n) {
  if (n >= (std::size_t{1} << 30) && n % (std::size_t{1} << 30) == 0) return std::to_string(n >> 30) + " GiB";
  if (n >= (std::size_t{1} << 20) && n % (std::size_t{1} << 20) == 0) return std::to_string(n >> 20) + " MiB";
  if (n >= (std::size_t{1} << 10) && n % (std::size_t{1} << 10) == 0) return std::to_string(n >> 10) + " KiB";
  return std::to_string(n) + " B";
}

//! What kind of file `st` describes, for messages ("a directory", "a FIFO", ...).
inline const char* file_type_text(const struct stat& st) noexcept {
  if (S_ISDIR(st.st_mode)) return "a directory";
  if (S_ISFIFO(st.st_mode)) return "a FIFO";
  if (S_ISCHR(st.st_mode)) return "a character device";
  if (S_ISBLK(st.st_mode)) return "a block device";
  if (S_ISSOCK(st.st_mode)) return "a socket";
  if (S_ISREG(st.st_mode)) return "a regular file";
  return "not a regular file";
}

//! Read `path` into `out` (see the file comment). `id` (optional) receives the file's identity.
[[nodiscard]] inline std::string read_capped(const std::string& path, std::size_t max_bytes,
                                             InputKind kind, std::string& out,
                                             FileId* id = nullptr) {
  out.clear();
  const bool is_stdin = path == "-";
  int fd = 0;
  if (!is_stdin) {
    do {
      // Regular-file inputs open without blocking, so a FIFO put in their place cannot hang the
      // open; streams open as `cat` opens them (a FIFO waits for its writer).
      fd = ::open(path.c_str(), O_RDONLY | O_NOCTTY | O_CLOEXEC | (kind == InputKind::RegularFile ? O_NONBLOCK : 0));
    } while (fd < 0 && errno == EINTR);
    if (fd < 0) return std::strerror(errno);
  }
  struct Closer {
    int fd;
    bool own;
    ~Closer() {
      if (own) ::close(fd);
    }
  } closer{fd, !is_stdin};
  struct stat st {};
  if (::fstat(fd, &st) != 0) return std::strerror(errno);
  if (id != nullptr) *id = FileId::of(st);
  if (S_ISDIR(st.st_mode)) return "it is a directory";
  const bool regular = S_ISREG(st.st_mode);
  if (kind == InputKind::RegularFile && !regular)
    return std::string("it is ") + file_type_text(st) + ", not a regular file";
  if (kind == InputKind::Stream && !regular && !S_ISFIFO(st.st_mode) && !S_ISCHR(st.st_mode) &&
      !S_ISSOCK(st.st_mode))
    return std::string("it is ") + file_type_text(st) + ", not a file or a stream";
  if (regular && st.st_size > static_cast<off_t>(max_bytes))
    return "it is larger than " + byte_size_text(max_bytes) + " (" + std::to_string(st.st_size) + " bytes)";
  if (regular) out.reserve(static_cast<std::size_t>(st.st_size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      out.clear();
      return std::strerror(e);
    }
    if (n == 0) break;
    if (out.size() + static_cast<std::size_t>(n) > max_bytes) {
      out.clear();
      return "it is larger than " + byte_size_text(max_bytes);
    }
    out.append(buf, static_cast<std::size_t>(n));
  }
  return {};
}

}  // namespace sbmpo::io
