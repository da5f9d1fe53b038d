// Outputs that never harm a file, and inputs that cannot hang or flood the tool: each case as a
// user (careless, hostile, or root on a shared cluster) would try it, through the real binary.

#include <gtest/gtest.h>

#include <grp.h>
#include <pwd.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_test_util.hpp"

namespace {

using clitest::exists;
using clitest::no_temporaries;
using clitest::ScratchDir;
using clitest::slurp;
using clitest::Spawn;
using clitest::spawn;
using clitest::spit;

const char* const kMinimal = "start:\n  position: [-20, 10, 5]\ngoal:\n  position: [0, 0, 0]\n";
const char* const kHeader = "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,ux,uy,uz,taux,tauy,tauz\n";

const char* const kSlow = clitest::kSlowScenario;

struct stat stat_of(const std::string& p) {
  struct stat st {};
  ::lstat(p.c_str(), &st);
  return st;
}

Spawn in_dir(const ScratchDir& d, std::vector<std::string> args) {
  Spawn s;
  s.cwd = d.path;
  s.args = std::move(args);
  return s;
}

// ---- devices, descriptors, FIFOs, links, folders ----

TEST(CliFiles, DevNullIsWrittenThroughNeverReplaced) {
  ScratchDir d;
  spit(d.file("s.yaml"), kMinimal);
  const struct stat before = stat_of("/dev/null");
  const auto r = spawn(in_dir(d, {"s.yaml", "--out", "/dev/null", "--summary", "/dev/null", "--quiet"}));
  EXPECT_EQ(r.code, 0) << r.err;
  const struct stat after = stat_of("/dev/null");
  EXPECT_TRUE(S_ISCHR(after.st_mode)) << "/dev/null must stay a character device";
  EXPECT_EQ(after.st_ino, before.st_ino);
  EXPECT_EQ(after.st_rdev, before.st_rdev);
  EXPECT_TRUE(no_temporaries("/dev"));
}

TEST(CliFiles, DevStdoutRedirectedToAFileIsWrittenThroughItsDescriptor) {
  ScratchDir d;
  spit(d.file("s.yaml"), kMinimal);
  spit(d.file("cap.txt"), "");
  const struct stat before = stat_of(d.file("cap.txt"));
  Spawn s = in_dir(d, {"s.yaml", "--out", "/dev/stdout", "--quiet"});
  s.stdout_path = d.file("cap.txt");
  const auto r = spawn(s);
  EXPECT_EQ(r.code, 0) << r.err;
  const struct stat after = stat_of(d.file("cap.txt"));
  EXPECT_EQ(after.st_ino, before.st_ino) << "the redirected file was replaced, not written";
  const std::string cap = slurp(d.file("cap.txt"));
  EXPECT_EQ(cap.rfind(kHeader, 0), 0u) << cap.substr(0, 200);
  EXPECT_NE(r.err.find("s: solved"), std::string::npos)
      << "the human summary moves to stderr when stdout carries an output: " << r.err;
  EXPECT_TRUE(no_temporaries(d.path));
}

TEST(CliFiles, DashIsStandardOutput) {
  ScratchDir d;
  spit(d.file("s.yaml"), kMinimal);
  const auto r = spawn(in_dir(d, {"s.yaml", "--out", "-", "--quiet"}));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind(kHeader, 0), 0u);
  EXPECT_FALSE(exists(d.file("-")));
  EXPECT_NE(r.err.find("solved"), std::string::npos);
}

TEST(CliFiles, FifoIsWrittenThrough) {
  ScratchDir d;
  spit(d.file("s.yaml"), kMinimal);
  ASSERT_EQ(::mkfifo(d.file("out.fifo").c_str(), 0644), 0);
  std::string got;
  std::thread reader([&] { got = slurp(d.file("out.fifo")); });
  const auto r = spawn(in_dir(d, {"s.yaml", "--out", "out.fifo", "--quiet"}));
  reader.join();
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(got.rfind(kHeader, 0), 0u);
  EXPECT_TRUE(S_ISFIFO(stat_of(d.file("out.fifo")).st_mode)) << "the FIFO was replaced";
  EXPECT_TRUE(no_temporaries(d.path));
}

TEST(CliFiles, SymlinkWritesItsTargetThroughATemporaryBesideIt) {
  ScratchDir d;
  spit(d.file("s.yaml"), kMinimal);
  ASSERT_EQ(::mkdir(d.file("real").c_str(), 0755), 0);
  spit(d.file("real/target.csv"), "old\n");
  ASSERT_EQ(::symlink("real/target.csv", d.file("link.csv").c_str()), 0);
  ASSERT_EQ(::symlink("real/new.csv", d.file("dangling.csv").c_str()), 0);
  auto r = spawn(in_dir(d, {"s.yaml", "--out", "link.csv", "--summary", "dangling.csv", "--quiet"}));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(S_ISLNK(stat_of(d.file("link.csv")).st_mode)) << "the link itself must stay a link";
  EXPECT_EQ(slurp(d.file("real/target.csv")).rfind(kHeader, 0), 0u);
  EXPECT_TRUE(S_ISLNK(stat_of(d.file("dangling.csv")).st_mode));
  EXPECT_EQ(slurp(d.file("real/new.csv")).rfind("{", 0), 0u) << "a dangling link creates its target";
  EXPECT_TRUE(no_temporaries(d.path));
  EXPECT_TRUE(no_temporaries(d.file("real")));
  for (const std::string& n : clitest::list_dir(d.file("real"))) ::unlink(d.file("real/" + n).c_str());
}

TEST(CliFiles, DirectoryIsAnErrorBeforePlanning) {
  ScratchDir d;
  spit(d.file("slow.yaml"), kSlow);
  ASSERT_EQ(::mkdir(d.file("adir").c_str(), 0755), 0);
  const auto r = spawn(in_dir(d, {"slow.yaml", "--out", "adir", "--quiet"}));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "sbmpo-plan: cannot write 'adir': it is a directory\n");
  EXPECT_LT(r.seconds, 1.0) << "checked before the plan's budget, not after";
}

TEST(CliFiles, BadOutputPathFailsInMillisecondsNotAfterThePlan) {
  ScratchDir d;
  spit(d.file("slow.yaml"), kSlow);
  spit(d.file("keep.csv"), "keep\n");
  const auto r = spawn(in_dir(d, {"slow.yaml", "--out", "keep.csv", "--summary", "no/such/dir/s.json", "--quiet"}));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "sbmpo-plan: cannot write 'no/such/dir/s.json': folder 'no/such/dir': No such file or directory\n");
  EXPECT_LT(r.seconds, 1.0);
  EXPECT_EQ(slurp(d.file("keep.csv")), "keep\n");
  std::printf("[ measured ] bad output path rejected in %.1f ms\n", 1e3 * r.seconds);
}

TEST(CliFiles, ReadOnlyFolderIsRefusedBeforePlanning) {
  // Root writes into a 0555 folder (the kernel lets it), so the user case runs as 'nobody'.
  const passwd* nobody = ::getpwnam("nobody");
  if (::geteuid() == 0 && nobody == nullptr) GTEST_SKIP() << "no user 'nobody'";
  ScratchDir d;
  ASSERT_EQ(::chmod(d.path.c_str(), 0755), 0);
  spit(d.file("slow.yaml"), kSlow);
  ASSERT_EQ(::chmod(d.file("slow.yaml").c_str(), 0644), 0);
  ASSERT_EQ(::mkdir(d.file("ro").c_str(), 0555), 0);
  Spawn s = in_dir(d, {"slow.yaml", "--out", "ro/out.csv", "--quiet"});
  if (::geteuid() == 0) {
    s.uid = static_cast<int>(nobody->pw_uid);
    s.gid = static_cast<int>(nobody->pw_gid);
  }
  const auto r = spawn(s);
  if (r.code == 126 || r.code == 125) GTEST_SKIP() << "'nobody' cannot run the test binary here";
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "sbmpo-plan: cannot write 'ro/out.csv': cannot create a file in 'ro': Permission denied\n");
  EXPECT_LT(r.seconds, 1.0);
  EXPECT_TRUE(clitest::list_dir(d.file("ro")).empty());
}

// ---- no output is an input or another output ----

TEST(CliFiles, SameFileSpelledTwoWaysIsAClash) {
  ScratchDir d;
  spit(d.file("s.yaml"), kMinimal);
  ASSERT_EQ(::mkdir(d.file("sub").c_str(), 0755), 0);
  auto r = spawn(in_dir(d, {"s.yaml", "--out", "a.csv", "--summary", "./a.csv", "--quiet"}));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.substr(0, r.err.find('\n')), "sbmpo-plan: --out 'a.csv' and --summary './a.csv' name the same file");
  EXPECT_FALSE(exists(d.file("a.csv")));
  spit(d.file("b.csv"), "b\n");  // existing: compared by inode
  r = spawn(in_dir(d, {"s.yaml", "--out", "b.csv", "--plot", "sub/../b.csv", "--quiet"}));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.substr(0, r.err.find('\n')), "sbmpo-plan: --out 'b.csv' and --plot 'sub/../b.csv' name the same file");
  EXPECT_EQ(slurp(d.file("b.csv")), "b\n");
  ASSERT_EQ(::link(d.file("b.csv").c_str(), d.file("hard.csv").c_str()), 0);  // a hard link too
  r = spawn(in_dir(d, {"s.yaml", "--out", "hard.csv", "--summary", "b.csv", "--quiet"}));
  EXPECT_EQ(r.code, 2);
  r = spawn(in_dir(d, {"s.yaml", "--out", "./s.yaml", "--quiet"}));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.substr(0, r.err.find('\n')), "sbmpo-plan: --out './s.yaml' would overwrite the scenario 's.yaml'");
  EXPECT_EQ(slurp(d.file("s.yaml")), kMinimal);
}

TEST(CliFiles, OutputThatIsAMeshIsAClash) {
  ScratchDir d;
  spit(d.file("m.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  spit(d.file("s.yaml"), std::string(kMinimal) + "obstacles:\n  - mesh: {file: m.obj, position: [30, 30, 30]}\n");
  const auto r = spawn(in_dir(d, {"s.yaml", "--summary", "m.obj", "--quiet"}));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.substr(0, r.err.find('\n')),
            "sbmpo-plan: --summary 'm.obj' would overwrite the mesh './m.obj' (obstacles[0].mesh.file)");
  EXPECT_EQ(slurp(d.file("m.obj")), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
}

// ---- inputs that must fail fast ----

TEST(CliFiles, DevZeroScenarioFailsFast) {
  ScratchDir d;
  const auto r = spawn(in_dir(d, {"/dev/zero", "--out", "z.csv", "--quiet"}));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "/dev/zero: cannot read scenario file: it is larger than 16 MiB\n");
  EXPECT_LT(r.seconds, 2.0);
  std::printf("[ measured ] /dev/zero scenario rejected in %.1f ms\n", 1e3 * r.seconds);
}

TEST(CliFiles, DevZeroAndFifoMeshesAreRefusedAtOnce) {
  ScratchDir d;
  ASSERT_EQ(::symlink("/dev/zero", d.file("zero.stl").c_str()), 0);
  ASSERT_EQ(::mkfifo(d.file("pipe.obj").c_str(), 0644), 0);
  spit(d.file("z.yaml"), std::string(kMinimal) + "obstacles:\n  - mesh: {file: zero.stl, position: [30, 0, 0]}\n");
  spit(d.file("f.yaml"), std::string(kMinimal) + "obstacles:\n  - mesh: {file: pipe.obj, position: [30, 0, 0]}\n");
  Spawn s = in_dir(d, {"z.yaml", "--quiet"});
  s.timeout_s = 10.0;
  auto r = spawn(s);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "z.yaml: obstacles[0].mesh.file: cannot read mesh file './zero.stl': it is a character device, not a regular file\n");
  EXPECT_LT(r.seconds, 1.0);
  s.args = {"f.yaml", "--quiet"};
  r = spawn(s);
  EXPECT_NE(r.code, -9) << "a FIFO mesh blocked the reader";
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "f.yaml: obstacles[0].mesh.file: cannot read mesh file './pipe.obj': it is a FIFO, not a regular file\n");
  EXPECT_LT(r.seconds, 1.0);
}

TEST(CliFiles, MultiDocumentYamlIsAnError) {
  ScratchDir d;
  spit(d.file("m.yaml"), std::string(kMinimal) + "---\n" + kMinimal);
  const auto r = spawn(in_dir(d, {"m.yaml", "--quiet"}));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "m.yaml: (top level): the file holds more than one YAML document (separated by '---'); a scenario is exactly one\n");
  EXPECT_FALSE(exists(d.file("m.csv")));
}

TEST(CliFiles, StdinScenarioNeedsOutAndNeverWritesDevStdinCsv) {
  ScratchDir d;
  spit(d.file("s.yaml"), kMinimal);
  for (const std::string& name : {std::string("-"), std::string("/dev/stdin")}) {
    Spawn s = in_dir(d, {name, "--quiet"});
    s.stdin_path = d.file("s.yaml");
    auto r = spawn(s);
    EXPECT_EQ(r.code, 2) << name;
    EXPECT_EQ(r.err.substr(0, r.err.find('\n')),
              "sbmpo-plan: the scenario '" + name +
                  "' is read from a stream: give --out F.csv (or --out - for standard output)");
    EXPECT_FALSE(exists("/dev/stdin.csv"));
    s.args = {name, "--out", "o.csv", "--summary", "o.json", "--quiet"};
    r = spawn(s);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(slurp(d.file("o.csv")).rfind(kHeader, 0), 0u);
    EXPECT_NE(slurp(d.file("o.json")).find("\"scenario\": \"" + name + "\""), std::string::npos);
  }
}

// ---- signals ----

TEST(CliFiles, SigintMidPlanExits130AndLeavesEverythingAsItWas) {
  ScratchDir d;
  spit(d.file("slow.yaml"), kSlow);
  spit(d.file("out.csv"), "earlier\n");
  for (const int sig : {SIGINT, SIGTERM}) {
    Spawn s = in_dir(d, {"slow.yaml", "--out", "out.csv", "--summary", "s.json", "--partial", "--quiet"});
    s.signal_after_s = 4.0;  // during the search (the pool takes about 3 s on the CI machine)
    s.signal = sig;
    const auto r = spawn(s);
    EXPECT_EQ(r.code, 128 + sig);
    EXPECT_LT(r.seconds, 5.5) << "the signal must end the run at once";
    EXPECT_EQ(slurp(d.file("out.csv")), "earlier\n");
    EXPECT_FALSE(exists(d.file("s.json")));
    EXPECT_TRUE(no_temporaries(d.path));
  }
}

TEST(CliFiles, SigintDuringBatchKeepsTheFinishedRows) {
  ScratchDir d;
  spit(d.file("a.yaml"), kMinimal);
  spit(d.file("slow.yaml"), kSlow);
  spit(d.file("res.csv"), "earlier\n");
  Spawn s = in_dir(d, {"batch", "a.yaml", "slow.yaml", "--out", "res.csv", "--quiet"});
  // Signal once the first row is in the (temporary) results file, while slow.yaml runs.
  s.signal_when = [&] {
    for (const std::string& n : clitest::list_dir(d.path))
      if (n.rfind(".sbmpo-", 0) == 0 && slurp(d.file(n)).find("\na.yaml,a,solved,") != std::string::npos) return true;
    return false;
  };
  const auto r = spawn(s);
  EXPECT_EQ(r.code, 130);
  const std::string res = slurp(d.file("res.csv"));
  EXPECT_EQ(res.rfind("scenario,name,status,", 0), 0u) << res;
  EXPECT_NE(res.find("\na.yaml,a,solved,"), std::string::npos) << "the finished row was lost: " << res;
  EXPECT_EQ(res.find("slow.yaml"), std::string::npos);
  EXPECT_EQ(res.back(), '\n') << "rows are whole";
  EXPECT_TRUE(no_temporaries(d.path));
}

// ---- ownership and mode ----

TEST(CliFiles, ReplacedOutputKeepsModeAndOwner) {
  ScratchDir d;
  spit(d.file("s.yaml"), kMinimal);
  spit(d.file("mine.csv"), "old\n");
  ASSERT_EQ(::chmod(d.file("mine.csv").c_str(), 0640), 0);
  auto r = spawn(in_dir(d, {"s.yaml", "--out", "mine.csv", "--quiet"}));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(stat_of(d.file("mine.csv")).st_mode & 07777, 0640u);
  EXPECT_EQ(slurp(d.file("mine.csv")).rfind(kHeader, 0), 0u);
  if (::geteuid() != 0) return;
  // As root: a 0600 file owned by another user must not become a 0644 file owned by root.
  const passwd* nobody = ::getpwnam("nobody");
  if (nobody == nullptr) GTEST_SKIP() << "no user 'nobody'";
  spit(d.file("theirs.json"), "{}\n");
  ASSERT_EQ(::chmod(d.file("theirs.json").c_str(), 0600), 0);
  ASSERT_EQ(::chown(d.file("theirs.json").c_str(), nobody->pw_uid, nobody->pw_gid), 0);
  r = spawn(in_dir(d, {"s.yaml", "--out", "o.csv", "--summary", "theirs.json", "--quiet"}));
  EXPECT_EQ(r.code, 0) << r.err;
  const struct stat st = stat_of(d.file("theirs.json"));
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  EXPECT_EQ(st.st_uid, nobody->pw_uid);
  EXPECT_EQ(st.st_gid, nobody->pw_gid);
  EXPECT_NE(slurp(d.file("theirs.json")).find("\"solved\": true"), std::string::npos);
}

TEST(CliFiles, ReadOnlyOrForeignFilesAreRefusedForOrdinaryUsers) {
  // As an ordinary user (nobody when the tests run as root): a read-only file of one's own and a
  // file of another user are not replaced behind their owner's back; refused before planning.
  const passwd* nobody = ::getpwnam("nobody");
  if (::geteuid() == 0 && nobody == nullptr) GTEST_SKIP() << "no user 'nobody'";
  ScratchDir d;
  ASSERT_EQ(::chmod(d.path.c_str(), 0777), 0);
  spit(d.file("slow.yaml"), kSlow);
  ASSERT_EQ(::chmod(d.file("slow.yaml").c_str(), 0644), 0);
  spit(d.file("ro.csv"), "keep\n");
  spit(d.file("root.csv"), "root's\n");
  Spawn s = in_dir(d, {"slow.yaml", "--out", "ro.csv", "--quiet"});
  if (::geteuid() == 0) {
    ASSERT_EQ(::chown(d.file("ro.csv").c_str(), nobody->pw_uid, nobody->pw_gid), 0);
    s.uid = static_cast<int>(nobody->pw_uid);
    s.gid = static_cast<int>(nobody->pw_gid);
  }
  ASSERT_EQ(::chmod(d.file("ro.csv").c_str(), 0444), 0);
  auto r = spawn(s);
  if (r.code == 126 || r.code == 125) GTEST_SKIP() << "'nobody' cannot run the test binary here";
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "sbmpo-plan: cannot write 'ro.csv': it is read-only\n");
  EXPECT_LT(r.seconds, 1.0);
  EXPECT_EQ(slurp(d.file("ro.csv")), "keep\n");
  if (::geteuid() != 0) return;
  s.args = {"slow.yaml", "--out", "root.csv", "--quiet"};
  r = spawn(s);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "sbmpo-plan: cannot write 'root.csv': it is owned by user 0 and replacing it would change its "
                   "owner; remove it or write elsewhere\n");
  EXPECT_EQ(slurp(d.file("root.csv")), "root's\n");
}

// ---- what reaches the terminal and the JSON ----

TEST(CliFiles, NamesWithEscapeBytesAreSanitisedOnTheTerminal) {
  ScratchDir d;
  spit(d.file("e.yaml"), "name: \"evil\\e]0;owned\\a\\e[2J\"\n" + std::string(kMinimal));
  auto r = spawn(in_dir(d, {"e.yaml", "--out", "e.csv", "--quiet"}));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.find('\x1b'), std::string::npos) << "raw ESC reached the terminal";
  EXPECT_EQ(r.out.find('\a'), std::string::npos);
  EXPECT_EQ(r.out.rfind("evil\\x1B]0;owned\\x07\\x1B[2J: solved", 0), 0u) << r.out;
  // An error that echoes a user key.
  spit(d.file("k.yaml"), std::string(kMinimal) + "\"bad\\e[31mkey\": 1\n");
  r = spawn(in_dir(d, {"k.yaml", "--quiet"}));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos);
  EXPECT_NE(r.err.find("unknown key 'bad\\x1B[31mkey'"), std::string::npos) << r.err;
  // And a file name given on the command line.
  r = spawn(in_dir(d, {"no\x1b[31mpe.yaml", "--out", "x.csv", "--quiet"}));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << r.err;
}

TEST(CliFiles, InvalidUtf8NameGivesValidJson) {
  ScratchDir d;
  spit(d.file("u.yaml"), "name: \"caf\\xe9 \xff\"\n" + std::string(kMinimal));
  // yaml-cpp may refuse the raw byte: then the error is one sanitised line, exit 2.
  const auto r = spawn(in_dir(d, {"u.yaml", "--out", "u.csv", "--summary", "u.json", "--quiet"}));
  if (r.code == 2) {
    EXPECT_EQ(r.err.find('\xff'), std::string::npos) << r.err;
    spit(d.file("u.yaml"), "name: bad\xc3(name\n" + std::string(kMinimal));
  }
  const auto r2 = spawn(in_dir(d, {"u.yaml", "--out", "u.csv", "--summary", "u.json", "--quiet"}));
  ASSERT_EQ(r2.code, 0) << r2.err;
  const std::string text = slurp(d.file("u.json"));
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(text)) << "the summary must be valid UTF-8 JSON";
  EXPECT_NE(j["name"].get<std::string>().find("\xEF\xBF\xBD"), std::string::npos) << "U+FFFD replaces the bad byte";
}

// ---- plot and memory failures are one clear line ----

TEST(CliFiles, PlotFailureIsOneLineNotATraceback) {
  ScratchDir d;
  spit(d.file("s.yaml"), kMinimal);
  spit(d.file("fakepy"),
       "#!/bin/sh\necho 'Traceback (most recent call last):' >&2\necho '  File \"x.py\", line 1' >&2\n"
       "echo \"ModuleNotFoundError: No module named 'matplotlib'\" >&2\nexit 1\n");
  ASSERT_EQ(::chmod(d.file("fakepy").c_str(), 0755), 0);
  Spawn s = in_dir(d, {"s.yaml", "--out", "p.csv", "--plot", "p.png", "--quiet"});
  s.env = {"SBMPO_PYTHON=" + d.file("fakepy")};
  const auto r = spawn(s);
  EXPECT_EQ(r.code, 2);
  // Found before planning (issue 18): nothing is written, the CSV neither.
  EXPECT_EQ(r.err, "sbmpo-plan: cannot draw 'p.png': " + d.file("fakepy") +
                       " cannot import matplotlib: ModuleNotFoundError: No module named 'matplotlib'\n");
  EXPECT_FALSE(exists(d.file("p.png")));
  EXPECT_FALSE(exists(d.file("p.csv")));
  EXPECT_TRUE(no_temporaries(d.path));
}

TEST(CliFiles, OutOfMemoryIsReportedAsSuchNotAsInvalid) {
  ScratchDir d;
  spit(d.file("big.yaml"), std::string(kMinimal) + "planner: {max_nodes: 100000000}\n");
  Spawn s = in_dir(d, {"big.yaml", "--out", "b.csv", "--quiet"});
  s.address_space_bytes = 2LL << 30;  // 2 GiB: the node pool for 1e8 nodes does not fit
  auto r = spawn(s);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "sbmpo-plan: big.yaml: planner.max_nodes: out of memory allocating the planner for "
                   "100000000 nodes; lower planner.max_nodes\n");
  s.args = {"batch", "big.yaml", "--out", "res.csv", "--quiet"};
  r = spawn(s);
  EXPECT_EQ(r.code, 2);
  const std::string res = slurp(d.file("res.csv"));
  EXPECT_NE(res.find("\nbig.yaml,big,out_of_memory,"), std::string::npos) << res;
  EXPECT_EQ(res.find(",invalid,"), std::string::npos);
}

TEST(CliFiles, LoadingCountsAgainstTheTimeBudget) {
  // A mesh that takes longer to read and build than the whole budget: the planner then gets
  // (almost) nothing left and stops on time_limit instead of planning for the full budget.
  ScratchDir d;
  std::string obj;
  obj.reserve(24u << 20);
  const int n = 200;  // a 200 x 200 grid far from the path: 80k triangles
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      obj += "v " + std::to_string(1000 + i * 0.01) + " " + std::to_string(j * 0.01) + " 0\n";
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int a = i * (n + 1) + j + 1;
      obj += "f " + std::to_string(a) + " " + std::to_string(a + 1) + " " + std::to_string(a + n + 1) + "\n";
      obj += "f " + std::to_string(a + 1) + " " + std::to_string(a + n + 2) + " " + std::to_string(a + n + 1) + "\n";
    }
  spit(d.file("grid.obj"), obj);
  spit(d.file("b.yaml"), std::string(kSlow).substr(0, std::string(kSlow).find("planner:")) +
                             "  - mesh: {file: grid.obj}\nplanner: {time_budget_s: 0.05}\n");
  const auto r = spawn(in_dir(d, {"b.yaml", "--summary", "b.json", "--quiet"}));
  EXPECT_EQ(r.code, 1) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(d.file("b.json")));
  EXPECT_EQ(j["status"], "time_limit");
  EXPECT_LT(j["planning_time_s"].get<double>(), 0.02) << "the plan got the whole budget despite the load";
  std::printf("[ measured ] load + plan %.3f s, planning %.4f s of a 0.05 s budget\n", r.seconds,
              j["planning_time_s"].get<double>());
}

TEST(CliUsage, HelpListsEveryOptionAndUnknownOptionsSuggest) {
  ScratchDir d;
  auto r = spawn(in_dir(d, {"--help"}));
  EXPECT_EQ(r.code, 0);
  for (const char* o : {"--out", "--summary", "--plot", "--partial", "--quiet", "--seed", "--version", "batch"})
    EXPECT_NE(r.out.find(o), std::string::npos) << o;
  r = spawn(in_dir(d, {"batch", "--help"}));
  EXPECT_EQ(r.code, 0);
  for (const char* o : {"--jobs", "--shard", "--out", "--quiet", "--seed"}) EXPECT_NE(r.out.find(o), std::string::npos) << o;
  r = spawn(in_dir(d, {"batch", "x.yaml", "--jbos", "2"}));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.substr(0, r.err.find('\n')), "sbmpo-plan: unknown batch option '--jbos' (did you mean '--jobs'?)");
  r = spawn(in_dir(d, {"x.yaml", "--out"}));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind("sbmpo-plan: ", 0), 0u) << r.err;
}

}  // namespace
