#pragma once
//! @file campaign_folder.hpp
//! The folder of a campaign's per-run files, DIR/NAME, replaced WHOLE: the runs are written into
//! a temporary folder DIR/.sbmpo-XXXXXX beside it (registered with the signal cleanup, which
//! removes it and its files), and only at the end does `commit()` swap it in: the old DIR/NAME
//! is renamed aside, the new one renamed to DIR/NAME, and the old one removed, with the cleanup
//! signals blocked. An interrupted rerun leaves the old campaign exactly as it was.
//!
//! `prepare()` refuses, before anything is planned: a DIR/NAME that is not a folder or is a
//! symbolic link (it would be replaced, not followed); one that holds anything but regular files
//! named `run-*.csv` (replacing the folder would delete them: user files, a scenario, a mesh);
//! a run file that is a symbolic link, or that is an input of the invocation (a hard link to the
//! scenario), by file identity.

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sbmpo/io/detail/temp_registry.hpp"
#include "sbmpo/io/output_files.hpp"

namespace sbmpo::io {

class CampaignFolder {
 public:
  CampaignFolder() = default;
  CampaignFolder(const CampaignFolder&) = delete;
  CampaignFolder& operator=(const CampaignFolder&) = delete;
  ~CampaignFolder() { discard(); }

  //! Check DIR/NAME (see the file comment) against `inputs`. "" or the reason.
  [[nodiscard]] std::string prepare(const std::string& dir, const std::string& name,
                                    const std::vector<std::pair<RunFile, FileId>>& inputs) {
    dir_ = dir;
    final_ = dir + "/" + name;
    const std::string q = "'" + final_ + "'";
    struct stat st {};
    if (::lstat(final_.c_str(), &st) != 0) {
      if (errno != ENOENT) return "cannot write " + q + ": " + std::strerror(errno);
      old_exists_ = false;
      return {};
    }
    if (S_ISLNK(st.st_mode))
      return "cannot write " + q + ": it is a symbolic link, and a campaign folder is replaced whole; remove it";
    if (!S_ISDIR(st.st_mode)) return "cannot write " + q + ": it exists and is not a folder";
    old_exists_ = true;
    old_mode_ = st.st_mode & 07777;
    DIR* d = ::opendir(final_.c_str());
    if (d == nullptr) return "cannot write " + q + ": " + std::strerror(errno);
    std::string err;
    while (dirent* e = ::readdir(d)) {
      const std::string n = e->d_name;
      if (n == "." || n == "..") continue;
      const std::string p = final_ + "/" + n;
      struct stat fs {};
      if (::lstat(p.c_str(), &fs) != 0) continue;
      if (S_ISLNK(fs.st_mode)) {
        struct stat ts {};
        std::string what = "a symbolic link";
        if (::stat(p.c_str(), &ts) == 0)
          for (const auto& [in, id] : inputs)
            if (id == FileId::of(ts)) what = "a symbolic link to " + in.role + " " + in.quoted();
        err = "cannot write '" + p + "': it is " + what + "; a campaign's run files are replaced, never followed";
        break;
      }
      const bool run_file = n.size() > 8 && n.compare(0, 4, "run-") == 0 && n.compare(n.size() - 4, 4, ".csv") == 0;
      if (!S_ISREG(fs.st_mode) || !run_file) {
        err = "cannot write " + q + ": it holds '" + n +
              "', which is not a campaign run file, and the folder is replaced whole; move it or choose another --out";
        break;
      }
      for (const auto& [in, id] : inputs)
        if (id == FileId::of(fs)) {
          err = "--out '" + p + "' would overwrite " + in.role + " " + in.quoted();
          break;
        }
      if (!err.empty()) break;
    }
    ::closedir(d);
    return err;
  }

  //! Create the temporary folder beside DIR/NAME. Call before worker threads start.
  [[nodiscard]] std::string create() {
    namespace d = detail::out;
    std::string templ = dir_ + "/.sbmpo-XXXXXX";
    std::vector<char> buf(templ.begin(), templ.end());
    buf.push_back('\0');
    d::SignalBlock block;
    if (::mkdtemp(buf.data()) == nullptr)
      return "cannot write '" + final_ + "': cannot create a folder in '" + dir_ + "': " + std::strerror(errno);
    temp_.assign(buf.data());
    slot_ = d::claim_folder(temp_);
    if (slot_ < 0) {
      ::rmdir(temp_.c_str());
      temp_.clear();
      return "cannot write '" + final_ + "': too many temporaries";
    }
    const mode_t mode = old_exists_ ? old_mode_ : (0777 & ~d::process_umask());
    (void)::chmod(temp_.c_str(), mode);
    return {};
  }

  //! Write `text` as the file `name` of the new folder (thread-safe: one file per call).
  [[nodiscard]] std::string write(const std::string& name, std::string_view text) const {
    const std::string p = temp_ + "/" + name;
    const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666 & ~detail::out::process_umask());
    if (fd < 0) return "cannot write '" + final_ + "/" + name + "': " + std::strerror(errno);
    std::size_t off = 0;
    while (off < text.size()) {
      const ssize_t n = ::write(fd, text.data() + off, text.size() - off);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        const int e = errno;
        ::close(fd);
        return "cannot write '" + final_ + "/" + name + "': " + std::strerror(e);
      }
      off += static_cast<std::size_t>(n);
    }
    if (::close(fd) != 0) return "cannot write '" + final_ + "/" + name + "': " + std::strerror(errno);
    return {};
  }

  //! The first half of the swap: everything on disk (syncfs). "" or the reason.
  [[nodiscard]] std::string finish() {
    const int dfd = ::open(temp_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd < 0) return "cannot write '" + final_ + "': " + std::strerror(errno);
    const int rc = ::syncfs(dfd);
    const int e = errno;
    ::close(dfd);
    return rc == 0 ? std::string() : "cannot write '" + final_ + "': " + std::strerror(e);
  }

  //! The swap (call with the cleanup signals blocked, after finish()). "" or the reason; on a
  //! failure the old folder is put back.
  [[nodiscard]] std::string publish() {
    namespace d = detail::out;
    std::string aside;
    if (old_exists_) {
      aside = dir_ + "/.sbmpo-old-XXXXXX";
      std::vector<char> buf(aside.begin(), aside.end());
      buf.push_back('\0');
      if (::mkdtemp(buf.data()) == nullptr) return "cannot write '" + final_ + "': " + std::strerror(errno);
      aside.assign(buf.data());
      if (::rename(final_.c_str(), aside.c_str()) != 0) {  // onto the empty folder just made
        const int e = errno;
        ::rmdir(aside.c_str());
        return "cannot write '" + final_ + "': " + std::strerror(e);
      }
    }
    if (::rename(temp_.c_str(), final_.c_str()) != 0) {
      const int e = errno;
      if (old_exists_) (void)::rename(aside.c_str(), final_.c_str());
      return "cannot write '" + final_ + "': " + std::strerror(e);
    }
    d::release(slot_);
    slot_ = -1;
    temp_.clear();
    if (old_exists_) d::remove_folder_now(aside.c_str());
    const int dfd = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
      ::fsync(dfd);
      ::close(dfd);
    }
    return {};
  }

  //! Remove the temporary folder (nothing published).
  void discard() noexcept {
    if (slot_ < 0) return;
    detail::out::SignalBlock block;
    detail::out::remove_folder_now(temp_.c_str());
    detail::out::release(slot_);
    slot_ = -1;
    temp_.clear();
  }

  const std::string& final_path() const noexcept { return final_; }

 private:
  std::string dir_, final_, temp_;
  bool old_exists_ = false;
  mode_t old_mode_ = 0755;
  int slot_ = -1;
};

}  // namespace sbmpo::io
