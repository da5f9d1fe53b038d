//! @file output.cpp
//! Trajectory CSV, JSON and human summaries, scene JSON, atomic writes. See output.hpp.

#include "output.hpp"

#include <Eigen/Geometry>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ostream>
#include <sstream>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace sbmpo::cli {

const char* const kTrajectoryHeader =
    "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,ux,uy,uz,taux,tauy,tauz";

namespace {

constexpr double kRad2Deg = 180.0 / 3.14159265358979323846;

std::string g17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

Eigen::Quaterniond quat_of(const StateVec& x) {
  return Eigen::Quaterniond(x[6], x[7], x[8], x[9]);
}

std::string errno_text(int e) { return std::strerror(e); }

std::string directory_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

}  // namespace

TrajectoryMetrics compute_metrics(const Trajectory& t, const Scenario& s) {
  TrajectoryMetrics m;
  if (t.states.empty()) return m;
  for (std::size_t i = 1; i < t.states.size(); ++i)
    m.path_length_m += (t.states[i].segment<3>(0) - t.states[i - 1].segment<3>(0)).norm();
  m.duration_s = t.times_s.back() - t.times_s.front();
  for (std::size_t i = 0; i < t.controls.size() && i + 1 < t.times_s.size(); ++i)
    m.delta_v_mps += t.controls[i].segment<3>(0).norm() / s.spacecraft.mass_kg *
                     (t.times_s[i + 1] - t.times_s[i]);
  const StateVec& last = t.states.back();
  m.position_error_m = (last.segment<3>(0) - s.goal.position_m).norm();
  m.velocity_error_mps = (last.segment<3>(3) - s.goal.velocity_mps).norm();
  const Eigen::Quaterniond q = quat_of(last).normalized();
  m.attitude_error_deg = q.angularDistance(s.goal.attitude) * kRad2Deg;
  m.angular_velocity_error_deg_s =
      (last.segment<3>(10) - s.goal.angular_velocity_radps).norm() * kRad2Deg;
  return m;
}

void write_trajectory_csv(std::ostream& os, const Trajectory& t) {
  os << kTrajectoryHeader << '\n';
  std::string line;
  for (std::size_t i = 0; i < t.states.size(); ++i) {
    line = g17(i < t.times_s.size() ? t.times_s[i] : 0.0);
    for (int k = 0; k < 13; ++k) {
      line += ',';
      line += g17(t.states[i][k]);
    }
    const ControlVec u = i < t.controls.size() ? t.controls[i] : ControlVec::Zero();
    for (int k = 0; k < 6; ++k) {
      line += ',';
      line += g17(u[k]);
    }
    os << line << '\n';
  }
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += ch;  // UTF-8 passes through unchanged
        }
    }
  }
  return out + "\"";
}

std::string json_number(double v) { return std::isfinite(v) ? g17(v) : std::string("null"); }

void write_summary_json(std::ostream& os, const SummaryInfo& i) {
  const TrajectoryMetrics& m = i.metrics;
  os << "{\n"
     << "  \"scenario\": " << json_string(i.scenario_file) << ",\n"
     << "  \"name\": " << json_string(i.name) << ",\n"
     << "  \"status\": " << json_string(i.status) << ",\n"
     << "  \"solved\": " << (i.solved ? "true" : "false") << ",\n"
     << "  \"objective\": " << json_string(i.objective) << ",\n"
     << "  \"cost\": " << json_number(i.cost) << ",\n"
     << "  \"path_length_m\": " << json_number(m.path_length_m) << ",\n"
     << "  \"duration_s\": " << json_number(m.duration_s) << ",\n"
     << "  \"delta_v_mps\": " << json_number(m.delta_v_mps) << ",\n"
     << "  \"final_error\": {\n"
     << "    \"position_m\": " << json_number(m.position_error_m) << ",\n"
     << "    \"velocity_mps\": " << json_number(m.velocity_error_mps) << ",\n"
     << "    \"attitude_deg\": " << json_number(m.attitude_error_deg) << ",\n"
     << "    \"angular_velocity_deg_s\": " << json_number(m.angular_velocity_error_deg_s) << "\n"
     << "  },\n"
     << "  \"waypoints\": " << i.waypoints << ",\n"
     << "  \"iterations\": " << i.iterations << ",\n"
     << "  \"nodes\": " << i.nodes << ",\n"
     << "  \"planning_time_s\": " << json_number(i.planning_time_s) << ",\n"
     << "  \"seed\": " << i.seed << "\n"
     << "}\n";
}

std::string human_summary(const SummaryInfo& i) {
  const TrajectoryMetrics& m = i.metrics;
  std::ostringstream os;
  os << i.name << ": ";
  if (i.solved)
    os << "solved (" << i.objective << ")";
  else
    os << "no solution within the limits (" << i.status << "); the best partial path";
  os << " is " << fixed(m.path_length_m, 2) << " m long and lasts " << fixed(m.duration_s, 1)
     << " s with a delta-v of " << fixed(m.delta_v_mps, 4) << " m/s over " << i.waypoints
     << " waypoints. Final errors against the goal: position " << fixed(m.position_error_m, 3)
     << " m, velocity " << fixed(m.velocity_error_mps, 4) << " m/s, attitude "
     << fixed(m.attitude_error_deg, 2) << " deg, angular rate "
     << fixed(m.angular_velocity_error_deg_s, 3) << " deg/s. The search expanded "
     << i.iterations << " vertices and stored " << i.nodes << " nodes in "
     << fixed(i.planning_time_s, 3) << " s (seed " << i.seed << ").";
  return os.str();
}

void write_scene_json(std::ostream& os, const Scenario& s) {
  auto vec = [](const Eigen::Vector3d& v) {
    return "[" + json_number(v[0]) + ", " + json_number(v[1]) + ", " + json_number(v[2]) + "]";
  };
  auto quat = [](const Eigen::Quaterniond& q) {
    return "[" + json_number(q.w()) + ", " + json_number(q.x()) + ", " + json_number(q.y()) +
           ", " + json_number(q.z()) + "]";
  };
  os << "{\n  \"name\": " << json_string(s.name) << ",\n";
  os << "  \"spacecraft_size_m\": " << vec(s.spacecraft.size_m) << ",\n";
  os << "  \"start\": {\"position\": " << vec(s.start.position_m)
     << ", \"quaternion\": " << quat(s.start.attitude) << "},\n";
  os << "  \"goal\": {\"position\": " << vec(s.goal.position_m)
     << ", \"quaternion\": " << quat(s.goal.attitude)
     << ", \"tolerance_m\": " << json_number(s.tolerance.position_m) << "},\n";
  os << "  \"obstacles\": [";
  for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
    const Obstacle& o = s.obstacles[k];
    os << (k ? ",\n    " : "\n    ") << "{\"kind\": " << json_string(to_string(o.kind))
       << ", \"center\": " << vec(o.center_m) << ", \"quaternion\": " << quat(o.attitude);
    switch (o.kind) {
      case Obstacle::Kind::Sphere: os << ", \"radius\": " << json_number(o.radius_m); break;
      case Obstacle::Kind::Box: os << ", \"size\": " << vec(o.size_m); break;
      case Obstacle::Kind::Cylinder:
        os << ", \"radius\": " << json_number(o.radius_m)
           << ", \"length\": " << json_number(o.length_m);
        break;
      case Obstacle::Kind::Mesh:
        os << ", \"file\": " << json_string(o.mesh_path) << ", \"scale\": " << json_number(o.scale);
        break;
    }
    os << "}";
  }
  os << (s.obstacles.empty() ? "]\n" : "\n  ]\n") << "}\n";
}

std::string make_temp_beside(const std::string& base) {
  std::string templ = base + ".tmp.XXXXXX";
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  const int fd = ::mkstemp(buf.data());
  if (fd < 0)
    throw OutputError("cannot create a temporary file beside '" + base + "': " + errno_text(errno));
  ::close(fd);
  return std::string(buf.data());
}

void commit_temp(const std::string& tmp, const std::string& path) {
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::chmod(tmp.c_str(), 0666 & ~mask);  // mkstemp made it 0600
  const int fd = ::open(tmp.c_str(), O_RDONLY);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int e = errno;
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    throw OutputError("cannot write '" + path + "': " + errno_text(e));
  }
  ::close(fd);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw OutputError("cannot write '" + path + "': " + errno_text(e));
  }
  // Make the rename itself durable.
  const int dfd = ::open(directory_of(path).c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& fill) {
  std::ostringstream content;
  fill(content);
  const std::string data = content.str();

  std::string templ = path + ".tmp.XXXXXX";
  std::vector<char> name(templ.begin(), templ.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) throw OutputError("cannot write '" + path + "': " + errno_text(errno));
  const std::string tmp(name.data());
  std::size_t off = 0;
  while (off < data.size()) {
    const ssize_t n = ::write(fd, data.data() + off, data.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      throw OutputError("cannot write '" + path + "': " + errno_text(e));
    }
    off += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw OutputError("cannot write '" + path + "': " + errno_text(e));
  }
  commit_temp(tmp, path);  // permissions, fsync, rename, fsync of the directory
}

bool remove_stale(const std::string& path, std::string* error) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return true;  // nothing there
  if (S_ISDIR(st.st_mode)) {
    if (error) *error = "'" + path + "' is a directory";
    return false;
  }
  if (::unlink(path.c_str()) != 0) {
    if (error) *error = "cannot remove the stale output '" + path + "': " + errno_text(errno);
    return false;
  }
  return true;
}

}  // namespace sbmpo::cli
