#pragma once
// Helpers shared by the CLI tests: a scratch directory, and running sbmpo-plan with its
// stdout and stderr captured.

#include <chrono>
#include <csignal>
#include <filesystem>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <dirent.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace clitest {

struct RunResult {
  int code = -1;
  std::string out, err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void spit(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

inline bool exists(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0;
}

//! Names in directory `dir` (no . and ..).
inline std::vector<std::string> list_dir(const std::string& dir) {
  std::vector<std::string> names;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (dirent* e = ::readdir(d)) {
      const std::string n = e->d_name;
      if (n != "." && n != "..") names.push_back(n);
    }
    ::closedir(d);
  }
  return names;
}

//! True when `dir` holds no temporary of sbmpo-plan (".sbmpo-XXXXXX"); names the first found.
inline bool no_temporaries(const std::string& dir) {
  for (const std::string& n : list_dir(dir))
    if (n.rfind(".sbmpo-", 0) == 0) {
      std::fprintf(stderr, "temporary file left behind: %s/%s\n", dir.c_str(), n.c_str());
      return false;
    }
  return true;
}

//! A fresh directory under /tmp, removed (with everything under it) at destruction.
struct ScratchDir {
  std::string path;
  explicit ScratchDir(const char* prefix = "sbmpo-cli-test") {
    std::string templ = std::string("/tmp/") + prefix + ".XXXXXX";
    path = ::mkdtemp(templ.data());
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string file(const std::string& name) const { return path + "/" + name; }
  std::filesystem::path dir() const { return path; }
};

//! The comma-separated fields of one CSV line (no quoting: the campaign tables have none).
inline std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
  return out;
}

//! Run sbmpo-plan with `args` in working directory `cwd`; stdout/stderr captured.
inline RunResult run_plan_exe(const std::vector<std::string>& args, const std::string& cwd) {
  RunResult r;
  const std::string out_path = cwd + "/.stdout", err_path = cwd + "/.stderr";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> all = {SBMPO_PLAN_EXE};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  // Run in cwd: spawn a tiny shell-free trick is not portable, so chdir around the spawn.
  char old[4096];
  if (::getcwd(old, sizeof old) == nullptr) old[0] = '\0';
  if (::chdir(cwd.c_str()) != 0) return r;
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  if (old[0] != '\0' && ::chdir(old) != 0) {
  }
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return r;
  int status = 0;
  ::waitpid(pid, &status, 0);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(out_path);
  r.err = slurp(err_path);
  ::unlink(out_path.c_str());
  ::unlink(err_path.c_str());
  return r;
}

}  // namespace clitest

namespace clitest {

//! A scenario that plans for seconds (a closed cage, a large node budget): about 3 s to allocate
//! the node pool, then several seconds of search.
inline const char* const kSlowScenario =
    "name: slow\nstart:\n  position: [-30.0, 0.0, 0.0]\ngoal:\n  position: [0.0, 0.0, 0.0]\n"
    "obstacles:\n"
    "  - box: {center: [-6.0, 0.0, 0.0], size: [1.0, 13.0, 13.0]}\n"
    "  - box: {center: [6.0, 0.0, 0.0], size: [1.0, 13.0, 13.0]}\n"
    "  - box: {center: [0.0, -6.0, 0.0], size: [13.0, 1.0, 13.0]}\n"
    "  - box: {center: [0.0, 6.0, 0.0], size: [13.0, 1.0, 13.0]}\n"
    "  - box: {center: [0.0, 0.0, -6.0], size: [13.0, 13.0, 1.0]}\n"
    "  - box: {center: [0.0, 0.0, 6.0], size: [13.0, 13.0, 1.0]}\n"
    "planner: {max_iterations: 100000000, max_nodes: 800000, time_budget_s: 60.0}\n";

//! How to run the binary for the hostile-input tests (fork + exec, so limits and users apply).
struct Spawn {
  std::vector<std::string> args;
  std::string cwd;
  std::string stdin_path;   //!< empty: /dev/null
  std::string stdout_path;  //!< empty: captured
  std::vector<std::string> env;  //!< extra NAME=VALUE
  long long address_space_bytes = 0;  //!< RLIMIT_AS when > 0
  int uid = -1, gid = -1;   //!< run as this user (root only)
  double signal_after_s = -1.0;  //!< send `signal` this long after the start
  std::function<bool()> signal_when;  //!< ... or as soon as this returns true (polled every 2 ms)
  int signal = 2;
  std::vector<int> ignored_signals;  //!< set to SIG_IGN before exec (as nohup does for SIGHUP)
  double timeout_s = 60.0;  //!< SIGKILL after this long (code then -9)
};

struct SpawnResult {
  int code = -1;       //!< exit status, 128 + N for a signal, -9 for the timeout
  std::string out, err;
  double seconds = 0.0;
};

inline SpawnResult spawn(const Spawn& s) {
  SpawnResult r;
  char templ[] = "/tmp/sbmpo-cli-io.XXXXXX";
  const std::string io_dir = ::mkdtemp(templ);
  const std::string out_path = s.stdout_path.empty() ? io_dir + "/out" : s.stdout_path;
  const std::string err_path = io_dir + "/err";
  std::vector<std::string> all = {SBMPO_PLAN_EXE};
  all.insert(all.end(), s.args.begin(), s.args.end());
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int in = ::open(s.stdin_path.empty() ? "/dev/null" : s.stdin_path.c_str(), O_RDONLY);
    const int out = ::open(out_path.c_str(), O_WRONLY | O_CREAT | (s.stdout_path.empty() ? O_TRUNC : O_APPEND), 0644);
    const int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || out < 0 || err < 0) ::_exit(125);
    ::dup2(in, 0);
    ::dup2(out, 1);
    ::dup2(err, 2);
    if (!s.cwd.empty() && ::chdir(s.cwd.c_str()) != 0) ::_exit(125);
    if (s.address_space_bytes > 0) {
      struct rlimit rl {};
      rl.rlim_cur = rl.rlim_max = static_cast<rlim_t>(s.address_space_bytes);
      ::setrlimit(RLIMIT_AS, &rl);
    }
    if (s.gid >= 0 && ::setgid(static_cast<gid_t>(s.gid)) != 0) ::_exit(125);
    if (s.uid >= 0 && ::setuid(static_cast<uid_t>(s.uid)) != 0) ::_exit(125);
    for (const std::string& e : s.env) ::putenv(const_cast<char*>(e.c_str()));
    for (const int sig : s.ignored_signals) ::signal(sig, SIG_IGN);
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(126);
  }
  bool signalled = false;
  int status = 0;
  for (;;) {
    const pid_t w = ::waitpid(pid, &status, WNOHANG);
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (w == pid) {
      r.seconds = t;
      r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      break;
    }
    if (!signalled && ((s.signal_after_s >= 0.0 && t >= s.signal_after_s) || (s.signal_when && s.signal_when()))) {
      ::kill(pid, s.signal);
      signalled = true;
    }
    if (t > s.timeout_s) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      r.seconds = t;
      r.code = -9;
      break;
    }
    ::usleep(2000);
  }
  if (s.stdout_path.empty()) r.out = slurp(out_path);
  r.err = slurp(err_path);
  ::unlink(err_path.c_str());
  if (s.stdout_path.empty()) ::unlink(out_path.c_str());
  ::rmdir(io_dir.c_str());
  return r;
}

}  // namespace clitest
