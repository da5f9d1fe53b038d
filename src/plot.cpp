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

namespace {

std::string python_exe() {
  const char* py_env = std::getenv("SBMPO_PYTHON");
  return py_env ? py_env : "/usr/bin/python3";
}

//! The format of a plot path (its extension, lower case; "png" without one).
std::string plot_format(const std::string& path) {
  std::string fmt = "png";
  const auto dot = path.find_last_of('.');
  if (dot != std::string::npos && path.find('/', dot) == std::string::npos) fmt = path.substr(dot + 1);
  for (char& c : fmt) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  return fmt;
}

//! Scratch inputs for a script: beside the plot when it is a file, else in $TMPDIR.
std::string scratch_folder(const io::OutputTarget& plot) {
  if (plot.mode == io::OutputMode::Replace) {
    const auto slash = plot.file.find_last_of('/');
    return slash == std::string::npos ? "." : slash == 0 ? "/" : plot.file.substr(0, slash);
  }
  const char* tmp = std::getenv("TMPDIR");
  return tmp && *tmp ? tmp : "/tmp";
}

//! Run `script` with `args` + ["--out", IMAGE] so that IMAGE becomes output `index` of `plan`
//! (staged: committed with the invocation's other outputs). "" or one line.
std::string render(io::OutputPlan& plan, int index, const std::string& script_name, const std::string& script,
                   std::vector<std::string> args) {
  const io::OutputTarget& plot = plan.target(index);
  const std::string what = "cannot draw '" + plot.path + "': ";
  const std::string python = python_exe();
  std::string image_path;
  io::ScratchFile image;
  if (plot.mode == io::OutputMode::Replace) {
    if (std::string err = plan.stage(index, ""); !err.empty()) return err;
    image_path = plan.writer(index).temp_path();
  } else {
    if (std::string err = image.create(scratch_folder(plot)); !err.empty()) return what + err;
    image_path = image.path();
  }
  args.insert(args.begin(), {python, script});
  args.push_back("--out");
  args.push_back(image_path);
  std::string child_err;
  const int rc = run_captured(args, child_err);
  if (rc != 0) {
    const std::string line = last_line(child_err);
    if (rc < 0) return what + "cannot start " + python + (line.empty() ? "" : ": " + line);
    return what + script_name + " failed (exit status " + std::to_string(rc) + ")" +
           (line.empty() ? std::string() : ": " + line);
  }
  if (plot.mode == io::OutputMode::Replace) return {};
  std::string bytes;
  if (std::string err = io::read_capped(image_path, std::size_t{1} << 30, io::InputKind::RegularFile, bytes);
      !err.empty())
    return what + "cannot read the drawn image: " + err;
  return plan.stage(index, bytes);
}

}  // namespace

std::string check_plotter(const std::string& plot_path, bool closed_loop) {
  const std::string what = "cannot draw '" + plot_path + "': ";
  const std::string fmt = plot_format(plot_path);
  static const char* const kFormats[] = {"png", "pdf", "svg", "svgz", "eps", "ps"};
  bool known = false;
  for (const char* f : kFormats) known = known || fmt == f;
  if (!known) return what + "'" + fmt + "' is not a plot format (png, pdf, svg, svgz, eps, ps)";
  const std::string script = closed_loop ? find_script("SBMPO_CLOSED_LOOP_PLOT_SCRIPT", "plot_closed_loop.py")
                                         : find_plot_script();
  if (script.empty())
    return what + (closed_loop ? "scripts/plot_closed_loop.py not found (set SBMPO_CLOSED_LOOP_PLOT_SCRIPT)"
                               : "scripts/plot_trajectory.py not found (set SBMPO_PLOT_SCRIPT)");
  const std::string python = python_exe();
  std::string child_err;
  const int rc = run_captured({python, "-c", "import matplotlib"}, child_err);
  if (rc != 0) {
    const std::string line = last_line(child_err);
    if (rc < 0) return what + "cannot start " + python + (line.empty() ? "" : ": " + line);
    return what + python + " cannot import matplotlib" + (line.empty() ? std::string() : ": " + line);
  }
  return {};
}

std::string draw_closed_loop_plot(io::OutputPlan& plan, int index, const io::Json& data, const std::string& title) {
  const io::OutputTarget& plot = plan.target(index);
  const std::string what = "cannot draw '" + plot.path + "': ";
  const std::string script = find_script("SBMPO_CLOSED_LOOP_PLOT_SCRIPT", "plot_closed_loop.py");
  if (script.empty()) return what + "scripts/plot_closed_loop.py not found (set SBMPO_CLOSED_LOOP_PLOT_SCRIPT)";
  io::ScratchFile data_file;
  if (std::string err = data_file.create(scratch_folder(plot)); !err.empty()) return what + err;
  if (!write_whole(data_file.path(), io::json_text(data)))
    return what + "cannot write its input file in '" + scratch_folder(plot) + "'";
  return render(plan, index, "plot_closed_loop.py", script, {"--data", data_file.path(), "--title", title});
}

std::string draw_plot(io::OutputPlan& plan, int index, const std::string& csv_text, const io::Json& scene,
                      const std::string& title) {
  const io::OutputTarget& plot = plan.target(index);
  const std::string what = "cannot draw '" + plot.path + "': ";
  const std::string script = find_plot_script();
  if (script.empty()) return what + "scripts/plot_trajectory.py not found (set SBMPO_PLOT_SCRIPT)";
  const std::string folder = scratch_folder(plot);
  io::ScratchFile csv, scene_file;
  std::string err = csv.create(folder);
  if (err.empty()) err = scene_file.create(folder);
  if (!err.empty()) return what + err;
  if (!write_whole(csv.path(), csv_text) || !write_whole(scene_file.path(), io::json_text(scene)))
    return what + "cannot write its input files in '" + folder + "'";
  return render(plan, index, "plot_trajectory.py", script,
                {"--csv", csv.path(), "--scene", scene_file.path(), "--format", plot_format(plot.path), "--title", title});
}

}  // namespace sbmpo::app
