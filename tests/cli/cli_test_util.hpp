#pragma once
// Helpers shared by the CLI tests: a scratch directory, and running sbmpo-plan with its
// stdout and stderr captured.

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <dirent.h>
#include <fcntl.h>
#include <spawn.h>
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

//! A fresh directory under /tmp, removed (with its files) at destruction.
struct ScratchDir {
  std::string path;
  ScratchDir() {
    char templ[] = "/tmp/sbmpo-cli-test.XXXXXX";
    path = ::mkdtemp(templ);
  }
  ~ScratchDir() {
    for (const std::string& n : list_dir(path)) {
      const std::string p = path + "/" + n;
      if (::unlink(p.c_str()) != 0) {
        for (const std::string& m : list_dir(p)) ::unlink((p + "/" + m).c_str());
        ::rmdir(p.c_str());
      }
    }
    ::rmdir(path.c_str());
  }
  std::string file(const std::string& name) const { return path + "/" + name; }
};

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
