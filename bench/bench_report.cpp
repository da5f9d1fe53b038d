#include "bench_report.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace bench {

Machine machine() {
  Machine m;
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      ++m.cores;
      if (m.cpu_model.empty()) {
        const auto colon = line.find(':');
        if (colon != std::string::npos) m.cpu_model = line.substr(colon + 2);
      }
    }
  }
  if (m.cpu_model.empty()) m.cpu_model = "unknown CPU";
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) == 0) m.hostname = host;
  if (m.hostname.empty()) m.hostname = "unknown";
  return m;
}

namespace {
std::string run_command(const std::string& cmd) {
  std::string out;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[256];
    while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
    pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}
}  // namespace

std::string git_commit(const std::string& source_dir) {
  const std::string q = "'" + source_dir + "'";
  std::string c = run_command("git -C " + q + " rev-parse --short HEAD 2>/dev/null");
  if (c.empty()) return "unknown";
  if (!run_command("git -C " + q + " status --porcelain -- . 2>/dev/null").empty()) c += "-dirty";
  return c;
}

std::string now_string() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M", std::localtime(&t));
  return buf;
}

std::string now_iso() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", std::localtime(&t));
  return buf;
}

bool replace_markdown_section(const std::string& path, const std::string& key,
                              const std::string& body) {
  std::string text;
  {
    std::ifstream in(path);
    if (in) {
      std::stringstream ss;
      ss << in.rdbuf();
      text = ss.str();
    }
  }
  const std::string begin = "<!-- BEGIN " + key + " -->";
  const std::string end = "<!-- END " + key + " -->";
  std::string block = begin + "\n" + body;
  if (!block.empty() && block.back() != '\n') block += '\n';
  block += end + "\n";
  const auto b = text.find(begin);
  const auto e = b == std::string::npos ? std::string::npos : text.find(end, b);
  if (b != std::string::npos && e != std::string::npos) {
    std::size_t stop = e + end.size();
    if (stop < text.size() && text[stop] == '\n') ++stop;
    text.replace(b, stop - b, block);
  } else {
    if (!text.empty() && text.back() != '\n') text += '\n';
    if (!text.empty()) text += '\n';
    text += block;
  }
  std::ofstream out(path, std::ios::trunc);
  out << text;
  return static_cast<bool>(out);
}

bool write_ompl_log(const std::string& path, const LogExperiment& e, const std::string& version) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) return false;
  const Machine m = machine();
  out << version << '\n';
  out << "Experiment " << e.name << '\n';
  out << "Running on " << m.hostname << '\n';
  out << "Starting at " << now_iso() << '\n';
  out << "<<<|\n" << e.setup;
  if (!e.setup.empty() && e.setup.back() != '\n') out << '\n';
  out << "|>>>\n";
  out << "<<<|\n" << m.cpu_model << " (" << m.cores << " logical CPUs)\n|>>>\n";
  out << e.seed << " is the random seed\n";
  out << e.time_limit_s << " seconds per run\n";
  out << e.memory_limit_mb << " MB per run\n";
  out << e.runs_per_planner << " runs per planner\n";
  out << e.total_time_s << " seconds spent to collect the data\n";
  // The planner status enum, in the order of ompl::base::PlannerStatus::StatusType.
  out << "1 enum type\n";
  out << "status|Unknown status|Invalid start|Invalid goal|Unrecognized goal type|Timeout|"
         "Approximate solution|Exact solution|Crash|Abort\n";
  out << e.planners.size() << " planners\n";
  for (const LogPlanner& p : e.planners) {
    out << p.name << '\n';
    out << p.common.size() << " common properties\n";
    for (const auto& kv : p.common) out << kv.first << " = " << kv.second << '\n';
    out << p.properties.size() << " properties for each run\n";
    for (const auto& prop : p.properties) out << prop << '\n';
    out << p.runs.size() << " runs\n";
    for (const auto& run : p.runs) {
      for (std::size_t i = 0; i < p.properties.size(); ++i)
        out << (i < run.size() ? run[i] : std::string()) << "; ";
      out << '\n';
    }
    out << ".\n";
  }
  return static_cast<bool>(out);
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string format(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  va_list ap2;
  va_copy(ap2, ap);
  const int n = std::vsnprintf(nullptr, 0, fmt, ap);
  va_end(ap);
  std::string s(n > 0 ? static_cast<std::size_t>(n) : 0u, '\0');
  if (n > 0) std::vsnprintf(&s[0], s.size() + 1, fmt, ap2);
  va_end(ap2);
  return s;
}

bool make_dirs(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  return std::filesystem::is_directory(path, ec);
}

bool publish_section(const std::string& key, const std::string& body, bool update_source) {
  const std::string dir = std::string(SBMPO_BENCH_BINARY_DIR) + "/results";
  if (!make_dirs(dir)) return false;
  const std::string path = dir + "/" + key + ".md";
  {
    std::ofstream out(path, std::ios::trunc);
    out << body;
    if (!out) return false;
  }
  std::printf("results written to %s\n", path.c_str());
  if (!update_source) return true;
  const std::string results = std::string(SBMPO_BENCH_SOURCE_DIR) + "/RESULTS.md";
  if (!replace_markdown_section(results, key, body)) return false;
  std::printf("section '%s' of %s updated\n", key.c_str(), results.c_str());
  return true;
}

}  // namespace bench
