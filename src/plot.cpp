//! @file plot.cpp
//! See plot.hpp.

#include "plot.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sbmpo/io/file_read.hpp"
#include "sbmpo/io/text.hpp"

extern char** environ;

namespace sbmpo::app {

namespace {

bool is_regular(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string executable_dir() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  buf[n] = '\0';
  const std::string p(buf);
  const auto slash = p.find_last_of('/');
  return slash == std::string::npos ? "." : p.substr(0, slash);
}

//! The last non-empty line of `text`, trimmed.
std::string last_line(const std::string& text) {
  std::size_t end = text.size();
  while (end > 0) {
    while (end > 0 && (text[end - 1] == '\n' || text[end - 1] == '\r' || text[end - 1] == ' ')) --end;
    const std::size_t begin = text.find_last_of('\n', end == 0 ? 0 : end - 1);
    const std::size_t b = begin == std::string::npos ? 0 : begin + 1;
    if (end > b) return text.substr(b, end - b);
    if (begin == std::string::npos) break;
    end = begin;
  }
  return {};
}

//! Run `args` (no shell) with stdout to /dev/null and stderr captured (its last 64 KiB).
//! Returns the exit status (128 + N for a signal), or -1 when it could not start.
int run_captured(const std::vector<std::string>& args, std::string& err_text) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  int pipefd[2];
  if (::pipe2(pipefd, O_CLOEXEC) != 0) return -1;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, pipefd[1], 2);
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(pipefd[1]);
  if (rc != 0) {
    ::close(pipefd[0]);
    err_text = std::strerror(rc);
    return -1;
  }
  io::set_cleanup_child(pid);
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(pipefd[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    err_text.append(buf, static_cast<std::size_t>(n));
    if (err_text.size() > 65536) err_text.erase(0, err_text.size() - 65536);
  }
  ::close(pipefd[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      io::set_cleanup_child(0);
      return -1;
    }
  }
  io::set_cleanup_child(0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

bool write_whole(const std::string& path, const std::string& text) {
  std::ofstream os(path, std::ios::binary | std::ios::trunc);
  os << text;
  os.close();
  return static_cast<bool>(os);
}

}  // namespace

namespace {
//! The script `file` (under scripts/): `env_var` when set, the source tree, the install prefix,
//! or ../share/sbmpo/scripts beside the executable.
std::string find_script(const char* env_var, const std::string& file) {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv(env_var)) candidates.emplace_back(env);
#ifdef SBMPO_SOURCE_DIR
  candidates.emplace_back(std::string(SBMPO_SOURCE_DIR) + "/scripts/" + file);
#endif
#ifdef SBMPO_INSTALL_DATADIR
  candidates.emplace_back(std::string(SBMPO_INSTALL_DATADIR) + "/scripts/" + file);
#endif
  candidates.push_back(executable_dir() + "/../share/sbmpo/scripts/" + file);
  for (const std::string& c : candidates)
    if (is_regular(c)) return c;
  return {};
}
}  // namespace

std::string find_plot_script() { return find_script("SBMPO_PLOT_SCRIPT", "plot_trajectory.py"); }

std::string draw_closed_loop_plot(const io::OutputTarget& plot, const io::Json& data, const std::string& title) {
  const std::string what = "cannot draw '" + plot.path + "': ";
  const std::string script = find_script("SBMPO_CLOSED_LOOP_PLOT_SCRIPT", "plot_closed_loop.py");
  if (script.empty()) return what + "scripts/plot_closed_loop.py not found (set SBMPO_CLOSED_LOOP_PLOT_SCRIPT)";
  const char* py_env = std::getenv("SBMPO_PYTHON");
  const std::string python = py_env ? py_env : "/usr/bin/python3";
  std::string folder;
  if (plot.mode == io::OutputMode::Replace) {
    const auto slash = plot.file.find_last_of('/');
    folder = slash == std::string::npos ? "." : slash == 0 ? "/" : plot.file.substr(0, slash);
  } else {
    const char* tmp = std::getenv("TMPDIR");
    folder = tmp && *tmp ? tmp : "/tmp";
  }
  io::ScratchFile data_file, image;
  std::string err = data_file.create(folder);
  if (!err.empty()) return what + err;
  if (!write_whole(data_file.path(), io::json_text(data)))
    return what + "cannot write its input file in '" + folder + "'";
  io::OutputWriter out;
  std::string image_path;
  if (plot.mode == io::OutputMode::Replace) {
    err = out.open(plot);
    if (!err.empty()) return err;
    image_path = out.temp_path();
  } else {
    err = image.create(folder);
    if (!err.empty()) return what + err;
    image_path = image.path();
  }
  std::string child_err;
  const int rc = run_captured({python, script, "--data", data_file.path(), "--out", image_path, "--title", title},
                              child_err);
  if (rc != 0) {
    std::string line = last_line(child_err);
    if (rc < 0) return what + "cannot start " + python + (line.empty() ? "" : ": " + line);
    return what + "plot_closed_loop.py failed (exit status " + std::to_string(rc) + ")" +
           (line.empty() ? std::string() : ": " + line);
  }
  if (plot.mode == io::OutputMode::Replace) return out.commit();
  std::string bytes;
  err = io::read_capped(image_path, std::size_t{1} << 30, io::InputKind::RegularFile, bytes);
  if (!err.empty()) return what + "cannot read the drawn image: " + err;
  return io::write_output(plot, bytes);
}

std::string draw_plot(const io::OutputTarget& plot, const std::string& csv_text, const io::Json& scene,
                      const std::string& title) {
  const std::string what = "cannot draw '" + plot.path + "': ";
  const std::string script = find_plot_script();
  if (script.empty()) return what + "scripts/plot_trajectory.py not found (set SBMPO_PLOT_SCRIPT)";
  const char* py_env = std::getenv("SBMPO_PYTHON");
  const std::string python = py_env ? py_env : "/usr/bin/python3";

  // Scratch inputs for the script: beside the plot when it is a file, else in $TMPDIR.
  std::string folder;
  if (plot.mode == io::OutputMode::Replace) {
    const auto slash = plot.file.find_last_of('/');
    folder = slash == std::string::npos ? "." : slash == 0 ? "/" : plot.file.substr(0, slash);
  } else {
    const char* tmp = std::getenv("TMPDIR");
    folder = tmp && *tmp ? tmp : "/tmp";
  }
  io::ScratchFile csv, scene_file, image;
  std::string err = csv.create(folder);
  if (err.empty()) err = scene_file.create(folder);
  if (!err.empty()) return what + err;
  if (!write_whole(csv.path(), csv_text) || !write_whole(scene_file.path(), io::json_text(scene)))
    return what + "cannot write its input files in '" + folder + "'";

  io::OutputWriter out;
  std::string image_path;
  if (plot.mode == io::OutputMode::Replace) {
    err = out.open(plot);
    if (!err.empty()) return err;
    image_path = out.temp_path();
  } else {
    err = image.create(folder);
    if (!err.empty()) return what + err;
    image_path = image.path();
  }
  std::string fmt = "png";
  const auto dot = plot.path.find_last_of('.');
  if (dot != std::string::npos && plot.path.find('/', dot) == std::string::npos) fmt = plot.path.substr(dot + 1);
  std::string child_err;
  const int rc = run_captured({python, script, "--csv", csv.path(), "--scene", scene_file.path(), "--out",
                               image_path, "--format", fmt, "--title", title},
                              child_err);
  if (rc != 0) {
    std::string line = last_line(child_err);
    if (rc < 0) return what + "cannot start " + python + (line.empty() ? "" : ": " + line);
    return what + "plot_trajectory.py failed (exit status " + std::to_string(rc) + ")" +
           (line.empty() ? std::string() : ": " + line);
  }
  if (plot.mode == io::OutputMode::Replace) return out.commit();
  std::string bytes;
  err = io::read_capped(image_path, std::size_t{1} << 30, io::InputKind::RegularFile, bytes);
  if (!err.empty()) return what + "cannot read the drawn image: " + err;
  return io::write_output(plot, bytes);
}

}  // namespace sbmpo::app
