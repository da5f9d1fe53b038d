#pragma once
//! @file detail/yaml_reader.hpp
//! The machinery of scenario_yaml.hpp: typed, path-naming access to a yaml-cpp tree and one
//! reader per block of the format. Every failure throws io::ScenarioError naming the key path.

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <initializer_list>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include "sbmpo/io/closed_loop.hpp"
#include "sbmpo/io/detail/yaml_truth.hpp"
#include "sbmpo/io/file_read.hpp"
#include "sbmpo/io/loaded_scenario.hpp"
#include "sbmpo/io/mesh_io.hpp"
#include "sbmpo/io/text.hpp"
#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/problem.hpp"
#include "sbmpo/spacecraft/scenarios.hpp"  // standard_tolerance(): the goal tolerance defaults

namespace sbmpo::io {

namespace detail::yaml {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

inline std::string num(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

inline const char* type_name(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "null";
    case YAML::NodeType::Scalar: return "a scalar";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Undefined: return "nothing";
  }
  return "something else";
}

//! A node as found in the YAML, with its key path.
struct Item {
  YAML::Node node;
  std::string path;
  bool found = true;  //!< false for a key that is absent from its mapping
};

inline std::string child_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}
inline std::string index_path(const std::string& parent, std::size_t i) {
  return parent + "[" + std::to_string(i) + "]";
}

//! Typed access to the YAML tree; every failure throws ScenarioError naming the key path.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    throw ScenarioError(file_, path, message);
  }

  //! `it` is a mapping (null counts as empty) whose keys are all in `allowed`, none repeated.
  void expect_map(const Item& it, std::initializer_list<const char*> allowed) const {
    if (it.node.IsNull()) return;
    const std::string where = it.path.empty() ? std::string("(top level)") : it.path;
    if (!it.node.IsMap()) fail(where, std::string("expected a mapping, got ") + type_name(it.node));
    std::set<std::string> seen;
    for (const auto& kv : it.node) {
      if (!kv.first.IsScalar())
        fail(where, "keys must be plain names, got " + std::string(type_name(kv.first)));
      const std::string key = kv.first.Scalar();
      const std::string path = child_path(it.path, key);
      if (!seen.insert(key).second) fail(path, "key '" + key + "' is given more than once");
      if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; }) !=
          allowed.end())
        continue;
      std::vector<std::string> names(allowed.begin(), allowed.end());
      const std::string best = closest_match(key, names);
      std::string msg = "unknown key '" + key + "'";
      if (!best.empty()) {
        msg += " (did you mean '" + best + "'?)";
      } else {
        msg += " (expected one of:";
        for (const char* a : allowed) msg += std::string(" ") + a;
        msg += ")";
      }
      fail(path, msg);
    }
  }

  //! The child `key` of mapping `it`; `found` is false when absent.
  Item child(const Item& it, const char* key) const {
    Item c;
    c.path = child_path(it.path, key);
    c.found = false;
    if (it.node.IsMap()) {
      for (const auto& kv : it.node)
        if (kv.first.IsScalar() && kv.first.Scalar() == key) {
          c.node = kv.second;
          c.found = true;
        }
    }
    return c;
  }
  static bool present(const Item& it) { return it.found; }

  Item require(const Item& it, const char* key) const {
    Item c = child(it, key);
    if (!present(c)) fail(c.path, "required key is missing");
    return c;
  }

  double number(const Item& it) const {
    if (!it.node.IsScalar()) fail(it.path, std::string("expected a number, got ") + type_name(it.node));
    if (it.node.Tag() == "!")
      fail(it.path, "expected a number, got the quoted string \"" + it.node.Scalar() + "\"");
    const std::string s = it.node.Scalar();
    std::string lower = s;
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    if (lower == ".nan" || lower == "nan") fail(it.path, "must be a finite number, got " + s);
    for (const char* inf : {".inf", "+.inf", "-.inf", "inf", "+inf", "-inf", "infinity",
                            "-infinity", "+infinity"})
      if (lower == inf) fail(it.path, "must be a finite number, got " + s);
    if (s.empty()) fail(it.path, "expected a number, got an empty value");
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end == s.c_str() || *end != '\0') fail(it.path, "expected a number, got '" + s + "'");
    if (errno == ERANGE && !std::isfinite(v))
      fail(it.path, "must be a finite number, got " + s + " (out of range)");
    if (!std::isfinite(v)) fail(it.path, "must be a finite number, got " + s);
    return v;
  }
  double positive(const Item& it) const {
    const double v = number(it);
    if (!(v > 0.0)) fail(it.path, "must be positive, got " + num(v));
    return v;
  }
  double non_negative(const Item& it) const {
    const double v = number(it);
    if (v < 0.0) fail(it.path, "must be zero or positive, got " + num(v));
    return v;
  }
  std::int64_t integer(const Item& it, std::int64_t lo, std::int64_t hi) const {
    if (!it.node.IsScalar() || it.node.Tag() == "!")
      fail(it.path, std::string("expected an integer, got ") +
                        (it.node.IsScalar() ? "a quoted string" : type_name(it.node)));
    const std::string s = it.node.Scalar();
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (s.empty() || end == s.c_str() || *end != '\0')
      fail(it.path, "expected an integer, got '" + s + "'");
    if (errno == ERANGE || v < lo || v > hi)
      fail(it.path, "must be between " + std::to_string(lo) + " and " + std::to_string(hi) +
                        ", got " + s);
    return v;
  }
  std::uint64_t unsigned64(const Item& it) const {
    if (!it.node.IsScalar() || it.node.Tag() == "!")
      fail(it.path, "expected a non-negative integer, got " +
                        std::string(it.node.IsScalar() ? "a quoted string" : type_name(it.node)));
    const std::string s = it.node.Scalar();
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos)
      fail(it.path, "expected a non-negative integer, got '" + s + "'");
    errno = 0;
    const unsigned long long v = std::strtoull(s.c_str(), nullptr, 10);
    if (errno == ERANGE) fail(it.path, "must be below 2^64, got " + s);
    return v;
  }
  bool boolean(const Item& it) const {
    if (it.node.IsScalar() && it.node.Tag() != "!") {
      const std::string s = it.node.Scalar();
      if (s == "true" || s == "True" || s == "TRUE" || s == "yes" || s == "on") return true;
      if (s == "false" || s == "False" || s == "FALSE" || s == "no" || s == "off") return false;
      fail(it.path, "expected true or false, got '" + s + "'");
    }
    fail(it.path, std::string("expected true or false, got ") + type_name(it.node));
  }
  std::string string(const Item& it) const {
    if (!it.node.IsScalar()) fail(it.path, std::string("expected a string, got ") + type_name(it.node));
    return it.node.Scalar();
  }
  //! One of `choices`, with a did-you-mean suggestion otherwise.
  std::string choice(const Item& it, std::initializer_list<const char*> choices) const {
    const std::string s = string(it);
    for (const char* c : choices)
      if (s == c) return s;
    const std::string best = closest_match(s, std::vector<std::string>(choices.begin(), choices.end()));
    std::string msg = "unknown value '" + s + "'";
    if (!best.empty()) msg += " (did you mean '" + best + "'?)";
    msg += "; expected one of:";
    for (const char* c : choices) msg += std::string(" ") + c;
    fail(it.path, msg);
  }
  //! A list of exactly n finite numbers.
  Eigen::VectorXd vector(const Item& it, int n) const {
    if (!it.node.IsSequence())
      fail(it.path, "expected a list of " + std::to_string(n) + " numbers, got " + type_name(it.node));
    if (it.node.size() != static_cast<std::size_t>(n))
      fail(it.path, "expected a list of " + std::to_string(n) + " numbers, got " +
                        std::to_string(it.node.size()) + (it.node.size() == 1 ? " element" : " elements"));
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i)
      v[i] = number(Item{it.node[static_cast<std::size_t>(i)], index_path(it.path, static_cast<std::size_t>(i))});
    return v;
  }
  Eigen::Vector3d vec3(const Item& it) const { return vector(it, 3); }
  Eigen::Vector3d positive_vec3(const Item& it) const {
    const Eigen::Vector3d v = vec3(it);
    for (int i = 0; i < 3; ++i)
      if (!(v[i] > 0.0)) fail(index_path(it.path, static_cast<std::size_t>(i)), "must be positive, got " + num(v[i]));
    return v;
  }
  //! Unit quaternion [w, x, y, z]; |q| within 1e-6 of 1 is normalised, anything else rejected.
  spacecraft::Quat quaternion(const Item& it) const {
    const Eigen::VectorXd v = vector(it, 4);
    const double n = v.norm();
    if (n < 1e-12) fail(it.path, "quaternion is zero; expected a unit quaternion [w, x, y, z]");
    if (std::abs(n - 1.0) > 1e-6)
      fail(it.path, "quaternion norm is " + num(n) +
                        "; expected a unit quaternion [w, x, y, z] (norm within 1e-6 of 1)");
    return spacecraft::Quat(v[0], v[1], v[2], v[3]) / n;
  }
  //! `attitude_euler_deg` or `attitude_quaternion` of block `it`; identity when neither.
  //! `key` receives the key used (for mapping Problem::validate fields back).
  spacecraft::Quat attitude(const Item& it, std::string* key = nullptr) const {
    const Item e = child(it, "attitude_euler_deg");
    const Item q = child(it, "attitude_quaternion");
    if (present(e) && present(q))
      fail(it.path, "give either attitude_euler_deg or attitude_quaternion, not both");
    if (present(q)) {
      if (key) *key = q.path;
      return quaternion(q);
    }
    if (present(e)) {
      if (key) *key = e.path;
      const Eigen::Vector3d a = vec3(e);
      for (int i = 0; i < 3; ++i)
        if (!(std::fabs(a[i]) <= 360.0))
          fail(index_path(e.path, static_cast<std::size_t>(i)),
               "must be within [-360, 360] deg, got " + num(a[i]));
      return spacecraft::quat_from_euler_zyx_rad(a[0] * kDeg, a[1] * kDeg, a[2] * kDeg);
    }
    return spacecraft::quat_identity();
  }
  //! Angle in degrees within (lo, hi] converted to radians.
  double degrees(const Item& it, double lo, double hi) const {
    const double v = number(it);
    if (!(v > lo) || !(v <= hi))
      fail(it.path, "must be in (" + num(lo) + ", " + num(hi) + "] deg, got " + num(v));
    return v * kDeg;
  }
  const std::string& file() const noexcept { return file_; }

 private:
  std::string file_;
};

//! Maps Problem::validate()'s generic field names to the key the file used.
using Aliases = std::map<std::string, std::string>;

inline Eigen::Matrix3d read_inertia(const Reader& rd, const Item& it) {
  if (it.node.IsSequence() && it.node.size() == 3 && it.node[0].IsSequence()) {
    Eigen::Matrix3d J;
    for (int r = 0; r < 3; ++r) {
      const Item row{it.node[static_cast<std::size_t>(r)], index_path(it.path, static_cast<std::size_t>(r))};
      J.row(r) = rd.vec3(row).transpose();
    }
    const double scale = J.cwiseAbs().maxCoeff();
    for (int r = 0; r < 3; ++r)
      for (int c = r + 1; c < 3; ++c)
        if (std::abs(J(r, c) - J(c, r)) > 1e-9 * std::max(scale, 1e-300))
          rd.fail(it.path, "inertia matrix is not symmetric: [" + std::to_string(r) + "][" +
                               std::to_string(c) + "] = " + num(J(r, c)) + " but [" +
                               std::to_string(c) + "][" + std::to_string(r) + "] = " + num(J(c, r)));
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(J, Eigen::EigenvaluesOnly);
    if (es.info() != Eigen::Success)
      rd.fail(it.path, "the eigen-decomposition of the inertia matrix failed (entries of very "
                       "different magnitudes?)");
    const Eigen::Vector3d ev = es.eigenvalues();  // ascending
    if (!ev.allFinite())
      rd.fail(it.path, "the eigen-decomposition of the inertia matrix failed (non-finite eigenvalues)");
    if (!(ev[0] > 0.0))
      rd.fail(it.path, "inertia matrix is not positive definite (smallest eigenvalue " + num(ev[0]) + ")");
    if (ev[0] + ev[1] < ev[2] * (1.0 - 1e-9))
      rd.fail(it.path, "principal moments " + num(ev[0]) + ", " + num(ev[1]) + ", " + num(ev[2]) +
                           " violate the rigid-body triangle inequality J1 + J2 >= J3");
    return J;
  }
  if (it.node.IsSequence() && it.node.size() != 3)
    rd.fail(it.path, "expected 3 principal moments or a 3x3 list of lists, got " +
                         std::to_string(it.node.size()) + " elements");
  const Eigen::Vector3d d = rd.positive_vec3(it);
  Eigen::Vector3d s = d;
  std::sort(s.data(), s.data() + 3);
  if (s[0] + s[1] < s[2] * (1.0 - 1e-9))
    rd.fail(it.path, "principal moments " + num(d[0]) + ", " + num(d[1]) + ", " + num(d[2]) +
                         " violate the rigid-body triangle inequality J1 + J2 >= J3");
  return d.asDiagonal();
}

inline void read_spacecraft(const Reader& rd, const Item& it, spacecraft::SpacecraftParams& sc) {
  if (!Reader::present(it) || it.node.IsNull()) return;
  rd.expect_map(it, {"mass", "inertia", "size", "max_thrust", "max_torque"});
  if (const Item c = rd.child(it, "mass"); Reader::present(c)) sc.mass_kg = rd.positive(c);
  if (const Item c = rd.child(it, "inertia"); Reader::present(c)) sc.inertia_kgm2 = read_inertia(rd, c);
  if (const Item c = rd.child(it, "size"); Reader::present(c)) sc.size_m = rd.positive_vec3(c);
  if (const Item c = rd.child(it, "max_thrust"); Reader::present(c)) sc.max_thrust_N = rd.positive_vec3(c);
  if (const Item c = rd.child(it, "max_torque"); Reader::present(c)) sc.max_torque_Nm = rd.positive_vec3(c);
}

//! A start or goal state block into the 13-state `x` (layout of state.hpp).
inline void read_state(const Reader& rd, const Item& it, bool is_goal, spacecraft::State& x,
                       Aliases& aliases) {
  namespace sc = spacecraft;
  if (!it.node.IsMap()) rd.fail(it.path, std::string("expected a mapping, got ") + type_name(it.node));
  if (is_goal)
    rd.expect_map(it, {"position", "velocity", "attitude_euler_deg", "attitude_quaternion",
                       "angular_velocity_deg_s", "angular_velocity_rad_s", "tolerance"});
  else
    rd.expect_map(it, {"position", "velocity", "attitude_euler_deg", "attitude_quaternion",
                       "angular_velocity_deg_s", "angular_velocity_rad_s"});
  x = sc::State::Zero();
  x.segment<3>(sc::kPos) = rd.vec3(rd.require(it, "position"));
  if (const Item v = rd.child(it, "velocity"); Reader::present(v)) x.segment<3>(sc::kVel) = rd.vec3(v);
  std::string att_key;
  x.segment<4>(sc::kQuat) = rd.attitude(it, &att_key);
  if (!att_key.empty()) aliases[it.path + ".attitude"] = att_key;
  const Item wd = rd.child(it, "angular_velocity_deg_s");
  const Item wr = rd.child(it, "angular_velocity_rad_s");
  if (Reader::present(wd) && Reader::present(wr))
    rd.fail(it.path, "give either angular_velocity_deg_s or angular_velocity_rad_s, not both");
  if (Reader::present(wd)) {
    x.segment<3>(sc::kOmega) = rd.vec3(wd) * kDeg;
    aliases[it.path + ".angular_velocity"] = wd.path;
  }
  if (Reader::present(wr)) {
    x.segment<3>(sc::kOmega) = rd.vec3(wr);
    aliases[it.path + ".angular_velocity"] = wr.path;
  }
}

inline void read_tolerance(const Reader& rd, const Item& it, spacecraft::GoalRegion::Tolerance& t) {
  if (!Reader::present(it) || it.node.IsNull()) return;
  rd.expect_map(it, {"position", "velocity", "attitude_deg", "angular_velocity_deg_s"});
  if (const Item c = rd.child(it, "position"); Reader::present(c)) t.position_m = rd.positive(c);
  if (const Item c = rd.child(it, "velocity"); Reader::present(c)) t.velocity_mps = rd.positive(c);
  if (const Item c = rd.child(it, "attitude_deg"); Reader::present(c)) {
    const double deg = rd.positive(c);
    if (deg > 180.0) rd.fail(c.path, "must be at most 180 degrees, got " + num(deg));
    t.attitude_rad = deg * kDeg;
  }
  if (const Item c = rd.child(it, "angular_velocity_deg_s"); Reader::present(c))
    t.angular_velocity_radps = rd.positive(c) * kDeg;
}

inline void read_dynamics(const Reader& rd, const Item& it, spacecraft::DynamicsChoice& d,
                          Aliases& aliases) {
  using Model = spacecraft::DynamicsChoice::Model;
  if (!Reader::present(it) || it.node.IsNull()) return;
  rd.expect_map(it, {"model", "mean_motion_rad_s", "orbit_altitude_km", "gravity_gradient"});
  const std::string model = rd.choice(rd.require(it, "model"), {"free_space", "hcw"});
  const Item n = rd.child(it, "mean_motion_rad_s");
  const Item h = rd.child(it, "orbit_altitude_km");
  const Item gg = rd.child(it, "gravity_gradient");
  if (model == "free_space") {
    d.model = Model::FreeSpace;
    for (const Item* k : {&n, &h, &gg})
      if (Reader::present(*k)) rd.fail(k->path, "applies only with model: hcw");
    return;
  }
  d.model = Model::Hcw;
  if (Reader::present(n) && Reader::present(h))
    rd.fail(it.path, "give either mean_motion_rad_s or orbit_altitude_km, not both");
  if (!Reader::present(n) && !Reader::present(h))
    rd.fail(it.path, "model hcw needs mean_motion_rad_s or orbit_altitude_km");
  if (Reader::present(n)) {
    d.mean_motion_radps = rd.positive(n);
  } else {
    const double alt = rd.number(h);
    if (!(alt > 0.0) || !(alt <= 1e6))
      rd.fail(h.path, "must be in (0, 1e6] km above the Earth's equatorial radius, got " + num(alt));
    d.mean_motion_radps = spacecraft::mean_motion_for_altitude_radps(alt);
    aliases["dynamics.mean_motion_rad_s"] = h.path;
  }
  if (Reader::present(gg)) d.gravity_gradient = rd.boolean(gg);
}

//! Mesh files already read in this scenario, by identity (one copy per file).
struct MeshCache {
  std::vector<std::pair<FileId, std::shared_ptr<const spacecraft::TriangleMesh>>> loaded;
};

inline std::string lower_extension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return ext;
}

inline std::string resolve(const std::string& directory, const std::string& p) {
  if (p.empty() || p[0] == '/' || directory.empty()) return p;
  return directory + "/" + p;
}

inline spacecraft::Obstacle read_obstacle(const Reader& rd, const Item& it, const std::string& directory,
                                          const ReadOptions& opt, LoadedScenario& out, MeshCache& cache,
                                          Aliases& aliases) {
  namespace ob = spacecraft::obstacles;
  if (!it.node.IsMap() || it.node.size() != 1)
    rd.fail(it.path, "expected a mapping with exactly one of: sphere, box, cylinder, mesh");
  rd.expect_map(it, {"sphere", "box", "cylinder", "mesh"});
  spacecraft::Obstacle o;
  const std::string kind = it.node.begin()->first.Scalar();
  const Item b = rd.child(it, kind.c_str());
  if (!b.node.IsMap()) rd.fail(b.path, std::string("expected a mapping, got ") + type_name(b.node));
  if (const Item t = rd.child(b, "target"); Reader::present(t)) o.target_body = rd.boolean(t);
  std::string att_key;
  if (kind == "sphere") {
    rd.expect_map(b, {"center", "radius", "target"});
    ob::Sphere s;
    s.center_m = rd.vec3(rd.require(b, "center"));
    s.radius_m = rd.positive(rd.require(b, "radius"));
    o.shape = s;
  } else if (kind == "box") {
    rd.expect_map(b, {"center", "size", "attitude_euler_deg", "attitude_quaternion", "target"});
    ob::Box s;
    s.center_m = rd.vec3(rd.require(b, "center"));
    s.size_m = rd.positive_vec3(rd.require(b, "size"));
    s.attitude = rd.attitude(b, &att_key);
    o.shape = s;
  } else if (kind == "cylinder") {
    rd.expect_map(b, {"center", "radius", "length", "attitude_euler_deg", "attitude_quaternion", "target"});
    ob::Cylinder s;
    s.center_m = rd.vec3(rd.require(b, "center"));
    s.radius_m = rd.positive(rd.require(b, "radius"));
    s.length_m = rd.positive(rd.require(b, "length"));
    s.attitude = rd.attitude(b, &att_key);
    o.shape = s;
  } else {
    rd.expect_map(b, {"file", "position", "attitude_euler_deg", "attitude_quaternion", "scale", "target"});
    ob::Mesh s;
    const Item f = rd.require(b, "file");
    s.file = rd.string(f);
    if (s.file.empty()) rd.fail(f.path, "mesh file name is empty");
    if (const Item p = rd.child(b, "position"); Reader::present(p)) s.position_m = rd.vec3(p);
    s.attitude = rd.attitude(b, &att_key);
    if (const Item sc = rd.child(b, "scale"); Reader::present(sc)) s.scale = rd.positive(sc);
    const std::string ext = lower_extension(s.file);
    if (ext != "stl" && ext != "obj")
      rd.fail(f.path, "mesh file '" + s.file + "' is not a .stl or .obj file");
    const std::string path = resolve(directory, s.file);
    std::string bytes;
    FileId id;
    const std::string err = read_capped(path, opt.max_mesh_bytes, InputKind::RegularFile, bytes, &id);
    if (!err.empty()) rd.fail(f.path, "cannot read mesh file '" + path + "': " + err);
    out.meshes.push_back(MeshInput{f.path, path, id});
    for (const auto& [cid, mesh] : cache.loaded)
      if (cid == id) s.triangles = mesh;
    if (!s.triangles) {
      if (bytes.empty()) rd.fail(f.path, "cannot read mesh file '" + path + "': it is empty");
      auto mesh = std::make_shared<spacecraft::TriangleMesh>();
      const std::string perr = ext == "stl" ? spacecraft::parse_stl(bytes, path, *mesh)
                                            : spacecraft::parse_obj(bytes, path, *mesh);
      if (!perr.empty()) rd.fail(f.path, perr);
      s.triangles = mesh;
      cache.loaded.emplace_back(id, s.triangles);
    }
    o.shape = s;
  }
  if (!att_key.empty()) aliases[b.path + ".attitude"] = att_key;
  return o;
}

//! `{center, semi_axes_m, axes}`: axes (optional) lists the directions (T) of the three semi-axes,
//! orthonormal to 1e-6 after normalising each.
inline spacecraft::KeepOutZone read_keep_out_ellipsoid(const Reader& rd, const Item& b) {
  if (!b.node.IsMap()) rd.fail(b.path, std::string("expected a mapping, got ") + type_name(b.node));
  rd.expect_map(b, {"center", "semi_axes_m", "axes"});
  const Eigen::Vector3d c = rd.vec3(rd.require(b, "center"));
  const Eigen::Vector3d e = rd.positive_vec3(rd.require(b, "semi_axes_m"));
  Eigen::Matrix3d ax = Eigen::Matrix3d::Identity();
  if (const Item x = rd.child(b, "axes"); Reader::present(x)) {
    if (!x.node.IsSequence() || x.node.size() != 3)
      rd.fail(x.path, "expected a list of 3 directions (one per semi-axis, target frame)");
    for (std::size_t k = 0; k < 3; ++k) {
      const Eigen::Vector3d d = rd.vec3(Item{x.node[k], index_path(x.path, k)});
      if (!(d.norm() > 1e-12)) rd.fail(index_path(x.path, k), "must be a non-zero direction");
      ax.col(static_cast<int>(k)) = d.normalized();
    }
    if (!(ax.transpose() * ax - Eigen::Matrix3d::Identity()).isZero(1e-6))
      rd.fail(x.path, "the three directions must be mutually perpendicular");
  }
  return spacecraft::KeepOutZone::ellipsoid(c, e, ax);
}

inline void read_approach(const Reader& rd, const Item& it, spacecraft::ApproachRules& a) {
  if (!Reader::present(it) || it.node.IsNull()) return;
  rd.expect_map(it, {"port", "cone", "closing_speed", "keep_out_sphere", "keep_out_ellipsoid", "keep_out", "plume",
                     "passive_safety", "capture"});
  a.enabled = true;
  const Item port = rd.require(it, "port");
  if (!port.node.IsMap()) rd.fail(port.path, std::string("expected a mapping, got ") + type_name(port.node));
  rd.expect_map(port, {"position", "axis"});
  a.port_position_m = rd.vec3(rd.require(port, "position"));
  const Item ax = rd.require(port, "axis");
  const Eigen::Vector3d axis = rd.vec3(ax);
  const double n = axis.norm();
  if (!(n > 1e-12) || !std::isfinite(n)) rd.fail(ax.path, "must be a non-zero direction");
  a.port_axis = axis / n;
  const auto block = [&](const char* key, std::initializer_list<const char*> keys) {
    Item b = rd.child(it, key);
    if (!Reader::present(b)) return b;
    if (!b.node.IsMap()) rd.fail(b.path, std::string("expected a mapping, got ") + type_name(b.node));
    rd.expect_map(b, keys);
    return b;
  };
  if (const Item b = block("cone", {"half_angle_deg", "range_m", "apex_offset_m"}); Reader::present(b)) {
    a.cone.enabled = true;
    a.cone.half_angle_rad = rd.degrees(rd.require(b, "half_angle_deg"), 0.0, 89.999);
    a.cone.range_m = rd.positive(rd.require(b, "range_m"));
    if (const Item o = rd.child(b, "apex_offset_m"); Reader::present(o)) a.cone.apex_offset_m = rd.non_negative(o);
  }
  if (const Item b = block("closing_speed", {"per_m", "floor_mps"}); Reader::present(b)) {
    a.closing_speed.enabled = true;
    a.closing_speed.per_s = rd.non_negative(rd.require(b, "per_m"));
    a.closing_speed.floor_mps = rd.positive(rd.require(b, "floor_mps"));
  }
  if (const Item b = block("keep_out_sphere", {"center", "radius_m"}); Reader::present(b)) {
    a.keep_out.enabled = true;
    a.keep_out.center_m = rd.vec3(rd.require(b, "center"));
    a.keep_out.radius_m = rd.positive(rd.require(b, "radius_m"));
  }
  if (const Item b = block("keep_out_ellipsoid", {"center", "semi_axes_m", "axes"}); Reader::present(b))
    a.keep_out_zones.push(read_keep_out_ellipsoid(rd, b));
  if (const Item l = rd.child(it, "keep_out"); Reader::present(l) && !l.node.IsNull()) {
    if (!l.node.IsSequence()) rd.fail(l.path, std::string("expected a list of zones, got ") + type_name(l.node));
    for (std::size_t i = 0; i < l.node.size(); ++i) {
      const Item z{l.node[i], index_path(l.path, i)};
      if (!z.node.IsMap() || z.node.size() != 1)
        rd.fail(z.path, "expected one of {sphere: {center, radius_m}} or {ellipsoid: {center, semi_axes_m, axes}}");
      rd.expect_map(z, {"sphere", "ellipsoid"});
      spacecraft::KeepOutZone zone;
      if (const Item sph = rd.child(z, "sphere"); Reader::present(sph)) {
        if (!sph.node.IsMap()) rd.fail(sph.path, std::string("expected a mapping, got ") + type_name(sph.node));
        rd.expect_map(sph, {"center", "radius_m"});
        zone = spacecraft::KeepOutZone::sphere(rd.vec3(rd.require(sph, "center")), rd.positive(rd.require(sph, "radius_m")));
      } else {
        zone = read_keep_out_ellipsoid(rd, rd.child(z, "ellipsoid"));
      }
      if (!a.keep_out_zones.push(zone))
        rd.fail(z.path, "more than " + std::to_string(spacecraft::kMaxKeepOutZones) + " keep-out zones");
    }
  }
  if (const Item b = block("capture", {"lateral_m", "angle_deg", "closing_speed_min_mps", "closing_speed_max_mps"});
      Reader::present(b)) {
    a.capture.enabled = true;
    a.capture.lateral_m = rd.positive(rd.require(b, "lateral_m"));
    a.capture.angle_rad = rd.degrees(rd.require(b, "angle_deg"), 0.0, 180.0);
    a.capture.closing_speed_min_mps = rd.non_negative(rd.require(b, "closing_speed_min_mps"));
    const Item mx = rd.require(b, "closing_speed_max_mps");
    a.capture.closing_speed_max_mps = rd.positive(mx);
    if (!(a.capture.closing_speed_max_mps > a.capture.closing_speed_min_mps))
      rd.fail(mx.path, "must be above closing_speed_min_mps");
  }
  if (const Item b = block("plume", {"range_m", "half_angle_deg"}); Reader::present(b)) {
    a.plume.enabled = true;
    a.plume.range_m = rd.positive(rd.require(b, "range_m"));
    const Item h = rd.require(b, "half_angle_deg");
    const double deg = rd.number(h);
    if (!(deg >= 0.0) || !(deg < 180.0)) rd.fail(h.path, "must be in [0, 180) deg, got " + num(deg));
    a.plume.half_angle_rad = deg * kDeg;
  }
  if (const Item b = block("passive_safety", {"horizon_s", "velocity_error_mps"}); Reader::present(b)) {
    a.passive_safety.enabled = true;
    a.passive_safety.horizon_s = rd.positive(rd.require(b, "horizon_s"));
    if (const Item e = rd.child(b, "velocity_error_mps"); Reader::present(e)) {
      a.passive_safety.velocity_error_mps = rd.non_negative(e);
      if (!(a.passive_safety.velocity_error_mps <= 1.0)) rd.fail(e.path, "must be at most 1 m/s");
    }
    if (!a.any_zone())
      rd.fail(b.path, "needs a keep-out zone (approach.keep_out_sphere, keep_out_ellipsoid or keep_out: the region "
                      "free drift must avoid)");
  }
}

inline ClosedLoopSettings read_closed_loop(const Reader& rd, const Item& it) {
  ClosedLoopSettings c;
  if (it.node.IsNull()) return c;
  rd.expect_map(it, {"runs", "seed", "replan_every_s", "replan_budget_s", "replan_budget_expansions", "replan_goal_scale",
                     "replan_improve_iterations", "control_rate_hz", "thrust_reserve", "abort_horizon_s",
                     "certify_clearance_fraction", "approach_margin", "dispersions", "truth", "thrusters"});
  if (const Item k = rd.child(it, "runs"); Reader::present(k)) c.runs = static_cast<int>(rd.integer(k, 1, 1000000));
  if (const Item k = rd.child(it, "seed"); Reader::present(k)) c.seed = rd.unsigned64(k);
  if (const Item k = rd.child(it, "replan_every_s"); Reader::present(k)) c.replan_every_s = rd.positive(k);
  if (const Item k = rd.child(it, "replan_budget_s"); Reader::present(k)) c.replan_budget_s = rd.positive(k);
  if (const Item k = rd.child(it, "replan_goal_scale"); Reader::present(k)) c.replan_goal_scale = rd.positive(k);
  if (const Item k = rd.child(it, "replan_improve_iterations"); Reader::present(k))
    c.replan_improve_iterations = static_cast<int>(rd.integer(k, 0, 2000000000));
  if (const Item k = rd.child(it, "replan_budget_expansions"); Reader::present(k))
    c.replan_budget_expansions = static_cast<int>(rd.integer(k, 0, 100000000));
  if (const Item k = rd.child(it, "control_rate_hz"); Reader::present(k)) c.control_rate_hz = rd.non_negative(k);
  if (const Item k = rd.child(it, "thrust_reserve"); Reader::present(k)) c.thrust_reserve = rd.non_negative(k);
  if (const Item k = rd.child(it, "abort_horizon_s"); Reader::present(k)) c.abort_horizon_s = rd.positive(k);
  if (const Item k = rd.child(it, "certify_clearance_fraction"); Reader::present(k))
    c.certify_clearance_fraction = rd.non_negative(k);
  if (const Item k = rd.child(it, "approach_margin"); Reader::present(k)) {
    c.approach_margin = rd.non_negative(k);
    if (!(c.approach_margin <= 0.5)) rd.fail(k.path, "must be in [0, 0.5], got " + num(c.approach_margin));
  }
  const Item d = rd.child(it, "dispersions");
  if (Reader::present(d) && !d.node.IsNull()) {
    auto& ds = c.dispersions;
    struct Key {
      const char* name;
      double* field;
    };
    const Key keys[] = {
        {"start_position_m", &ds.start_position_m},
        {"start_velocity_mps", &ds.start_velocity_mps},
        {"start_attitude_deg", &ds.start_attitude_deg},
        {"start_angular_velocity_deg_s", &ds.start_angular_velocity_deg_s},
        {"navigation_position_m", &ds.navigation_position_m},
        {"navigation_velocity_mps", &ds.navigation_velocity_mps},
        {"navigation_attitude_deg", &ds.navigation_attitude_deg},
        {"navigation_angular_velocity_deg_s", &ds.navigation_angular_velocity_deg_s},
        {"thrust_scale", &ds.thrust_scale},
        {"thrust_misalignment_deg", &ds.thrust_misalignment_deg},
        {"torque_scale", &ds.torque_scale},
    };
    rd.expect_map(d, {"start_position_m", "start_velocity_mps", "start_attitude_deg",
                      "start_angular_velocity_deg_s", "navigation_position_m",
                      "navigation_velocity_mps", "navigation_attitude_deg",
                      "navigation_angular_velocity_deg_s", "thrust_scale",
                      "thrust_misalignment_deg", "torque_scale", "navigation_correlation_s",
                      "navigation_bias", "navigation_range_reference_m", "navigation_range_floor"});
    for (const Key& k : keys)
      if (const Item v = rd.child(d, k.name); Reader::present(v)) *k.field = rd.non_negative(v);
  }
  read_closed_loop_truth(rd, it, c);
  if (const char* bad = c.validate()) {
    const std::string key = bad;
    const Item v = rd.child(key.rfind("dispersions.", 0) == 0 ? d : it,
                            key.rfind("dispersions.", 0) == 0 ? key.c_str() + 12 : key.c_str());
    rd.fail(child_path(it.path, key), "must be at most " + num(ClosedLoopSettings::limit(key)) +
                                          (Reader::present(v) ? ", got " + num(rd.number(v)) : std::string()));
  }
  return c;
}

inline void read_planner(const Reader& rd, const Item& it, spacecraft::RendezvousSettings& p,
                         Aliases& aliases) {
  using spacecraft::Objective;
  using spacecraft::SamplerKind;
  if (!Reader::present(it) || it.node.IsNull()) return;
  rd.expect_map(it, {"objective", "step_s", "samples_per_expansion", "sampler", "corner_samples",
                     "seed", "grid", "max_iterations", "max_nodes", "time_budget_s",
                     "heuristic_weight", "imminent_collision", "clearance_m",
                     "goal_check_on_generation", "analytic_connection", "connect_every",
                     "improve_iterations", "improve_gap", "improve_until_time_budget", "restart_on_improvement",
                     "final_weight", "guided_samples", "aim_offset", "min_step_s", "step_fraction",
                     "grid_coarsening_m", "max_grid_level", "heuristic_assume_aligned", "heuristic_local_widening",
                     "distance_time_weight_mps", "fuel_time_weight_mps2", "synchronize_axes",
                     "connect_max_distance_m", "cruise_speed_mps", "substeps",
                     "max_angular_rate_deg_s", "obstacle_bound", "obstacle_bound_cell_m",
                     "obstacle_bound_max_cells"});
  if (const Item c = rd.child(it, "objective"); Reader::present(c)) {
    const std::string s = rd.choice(c, {"min_time", "min_distance", "min_fuel", "min_propellant"});
    p.objective = s == "min_time" ? Objective::MinTime : s == "min_distance" ? Objective::MinDistance
                : s == "min_fuel" ? Objective::MinFuel : Objective::MinPropellant;
  }
  if (const Item c = rd.child(it, "step_s"); Reader::present(c)) p.step_s = rd.positive(c);
  if (const Item c = rd.child(it, "samples_per_expansion"); Reader::present(c))
    p.samples_per_expansion = static_cast<int>(rd.integer(c, 1, 100000));
  if (const Item c = rd.child(it, "sampler"); Reader::present(c)) {
    const std::string s = rd.choice(c, {"uniform", "halton", "corners+uniform"});
    p.sampler = s == "uniform" ? SamplerKind::Uniform : s == "halton" ? SamplerKind::Halton : SamplerKind::CornersUniform;
  }
  if (const Item c = rd.child(it, "corner_samples"); Reader::present(c))
    p.corner_samples = static_cast<int>(rd.integer(c, 0, 64));
  if (const Item c = rd.child(it, "seed"); Reader::present(c)) p.seed = rd.unsigned64(c);
  if (const Item g = rd.child(it, "grid"); Reader::present(g) && !g.node.IsNull()) {
    rd.expect_map(g, {"position_m", "velocity_mps", "attitude_deg", "attitude_rad",
                      "angular_velocity_deg_s", "angular_velocity_rad_s"});
    if (const Item c = rd.child(g, "position_m"); Reader::present(c)) p.grid_position_m = rd.positive(c);
    if (const Item c = rd.child(g, "velocity_mps"); Reader::present(c)) p.grid_velocity_mps = rd.positive(c);
    const Item ad = rd.child(g, "attitude_deg"), ar = rd.child(g, "attitude_rad");
    if (Reader::present(ad) && Reader::present(ar)) rd.fail(g.path, "give either attitude_deg or attitude_rad, not both");
    // A rotation by theta moves the quaternion components by about theta / 2.
    if (Reader::present(ad)) p.grid_quaternion = 0.5 * rd.positive(ad) * kDeg;
    if (Reader::present(ar)) {
      p.grid_quaternion = 0.5 * rd.positive(ar);
      aliases["planner.grid.attitude_deg"] = ar.path;
    }
    const Item wd = rd.child(g, "angular_velocity_deg_s"), wr = rd.child(g, "angular_velocity_rad_s");
    if (Reader::present(wd) && Reader::present(wr))
      rd.fail(g.path, "give either angular_velocity_deg_s or angular_velocity_rad_s, not both");
    if (Reader::present(wd)) p.grid_angular_velocity_radps = rd.positive(wd) * kDeg;
    if (Reader::present(wr)) {
      p.grid_angular_velocity_radps = rd.positive(wr);
      aliases["planner.grid.angular_velocity_deg_s"] = wr.path;
    }
  }
  if (const Item c = rd.child(it, "max_iterations"); Reader::present(c))
    p.max_iterations = static_cast<int>(rd.integer(c, 1, 2000000000));
  if (const Item c = rd.child(it, "max_nodes"); Reader::present(c))
    p.max_nodes = static_cast<int>(rd.integer(c, 2, 100000000));
  if (const Item c = rd.child(it, "time_budget_s"); Reader::present(c)) p.time_budget_s = rd.non_negative(c);
  if (const Item c = rd.child(it, "heuristic_weight"); Reader::present(c)) p.heuristic_weight = rd.non_negative(c);
  if (const Item c = rd.child(it, "imminent_collision"); Reader::present(c)) p.imminent_collision = rd.boolean(c);
  if (const Item c = rd.child(it, "clearance_m"); Reader::present(c)) p.clearance_m = rd.non_negative(c);
  if (const Item c = rd.child(it, "goal_check_on_generation"); Reader::present(c))
    p.goal_check_on_generation = rd.boolean(c);
  if (const Item c = rd.child(it, "analytic_connection"); Reader::present(c)) p.analytic_connection = rd.boolean(c);
  if (const Item c = rd.child(it, "connect_every"); Reader::present(c))
    p.connect_every = static_cast<int>(rd.integer(c, 1, 2000000000));
  if (const Item c = rd.child(it, "improve_gap"); Reader::present(c)) p.improve_gap = rd.non_negative(c);
  if (const Item c = rd.child(it, "improve_iterations"); Reader::present(c))
    p.improve_iterations = static_cast<int>(rd.integer(c, 0, 2000000000));
  if (const Item c = rd.child(it, "improve_until_time_budget"); Reader::present(c))
    p.improve_until_time_budget = rd.boolean(c);
  if (const Item c = rd.child(it, "restart_on_improvement"); Reader::present(c))
    p.restart_on_improvement = rd.boolean(c);
  if (const Item c = rd.child(it, "final_weight"); Reader::present(c)) p.final_weight = rd.non_negative(c);
  if (const Item c = rd.child(it, "guided_samples"); Reader::present(c))
    p.guided_samples = static_cast<int>(rd.integer(c, 0, 64));
  if (const Item c = rd.child(it, "aim_offset"); Reader::present(c)) p.aim_offset = rd.non_negative(c);
  if (const Item c = rd.child(it, "min_step_s"); Reader::present(c)) p.min_step_s = rd.positive(c);
  if (const Item c = rd.child(it, "step_fraction"); Reader::present(c)) p.step_fraction = rd.non_negative(c);
  if (const Item c = rd.child(it, "grid_coarsening_m"); Reader::present(c))
    p.grid_coarsening_m = rd.non_negative(c);
  if (const Item c = rd.child(it, "max_grid_level"); Reader::present(c))
    p.max_grid_level = static_cast<int>(rd.integer(c, 0, 30));
  if (const Item c = rd.child(it, "heuristic_assume_aligned"); Reader::present(c))
    p.heuristic_assume_aligned = rd.boolean(c);
  if (const Item c = rd.child(it, "heuristic_local_widening"); Reader::present(c))
    p.heuristic_local_widening = rd.boolean(c);
  if (const Item c = rd.child(it, "distance_time_weight_mps"); Reader::present(c))
    p.distance_time_weight_mps = rd.non_negative(c);
  if (const Item c = rd.child(it, "fuel_time_weight_mps2"); Reader::present(c))
    p.fuel_time_weight_mps2 = rd.non_negative(c);
  if (const Item c = rd.child(it, "synchronize_axes"); Reader::present(c)) p.synchronize_axes = rd.boolean(c);
  if (const Item c = rd.child(it, "connect_max_distance_m"); Reader::present(c))
    p.connect_max_distance_m = rd.positive(c);
  if (const Item c = rd.child(it, "cruise_speed_mps"); Reader::present(c)) p.cruise_speed_mps = rd.non_negative(c);
  if (const Item c = rd.child(it, "substeps"); Reader::present(c))
    p.model.substeps = static_cast<int>(rd.integer(c, 1, 4096));
  if (const Item c = rd.child(it, "max_angular_rate_deg_s"); Reader::present(c))
    p.model.max_angular_rate_radps = rd.positive(c) * kDeg;
  if (const Item c = rd.child(it, "obstacle_bound"); Reader::present(c)) p.obstacle_bound = rd.boolean(c);
  if (const Item c = rd.child(it, "obstacle_bound_cell_m"); Reader::present(c))
    p.obstacle_bound_cell_m = rd.non_negative(c);
  if (const Item c = rd.child(it, "obstacle_bound_max_cells"); Reader::present(c))
    p.obstacle_bound_max_cells = static_cast<int>(rd.integer(c, 8, 67108864));
  if (p.sampler == SamplerKind::CornersUniform && p.corner_samples > p.samples_per_expansion)
    rd.fail(child_path(it.path, "corner_samples"),
            "must not exceed samples_per_expansion (" + std::to_string(p.samples_per_expansion) +
                "), got " + std::to_string(p.corner_samples));
}

//! Check 6 of the file comment: a goal the limits cannot reach at full acceleration.
inline void check_reach(const Reader& rd, const spacecraft::Problem& pr) {
  namespace sc = spacecraft;
  const double a_max = pr.spacecraft.max_thrust_N.norm() / pr.spacecraft.mass_kg;
  const auto& p = pr.planner;
  // The path depth is at most max_iterations (each step needs its parent expanded) and at most
  // max_nodes - 1.
  const double horizon_s = p.step_s * static_cast<double>(std::min<std::int64_t>(p.max_iterations, p.max_nodes - 1));
  const double dr = std::max(0.0, (pr.goal.position_m - pr.start.segment<3>(sc::kPos)).norm() - pr.goal.tolerance.position_m);
  const double dv = std::max(0.0, (pr.goal.velocity_mps - pr.start.segment<3>(sc::kVel)).norm() - pr.goal.tolerance.velocity_mps);
  const double v0 = pr.start.segment<3>(sc::kVel).norm();
  const double t_pos = dr <= 0.0 ? 0.0 : (-v0 + std::sqrt(v0 * v0 + 2.0 * a_max * dr)) / a_max;
  const double t_min = std::max(t_pos, dv / a_max);
  if (t_min > horizon_s)
    rd.fail("goal", "the goal is out of reach within the planner limits: with at most " + num(a_max) +
                        " m/s^2 it takes at least " + num(t_min) +
                        " s, but step_s * min(max_iterations, max_nodes - 1) allows " + num(horizon_s) + " s");
}

//! Counts documents without building them. yaml-cpp 0.7's LoadAll never returns on some
//! malformed streams (its parser keeps reporting empty documents, found by scripts/fuzz.sh), so
//! the count stops at `cap`.
class DocumentCounter : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

//! Number of YAML documents in `text`, counted up to `cap`. Throws YAML::Exception on syntax.
inline int count_documents(const std::string& text, int cap) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentCounter counter;
  int n = 0;
  while (n < cap && parser.HandleNextDocument(counter)) ++n;
  return n;
}

inline std::string stem_of(const std::string& file) {
  std::string stem = file.substr(file.find_last_of('/') == std::string::npos ? 0 : file.find_last_of('/') + 1);
  const auto dot = stem.find_last_of('.');
  if (dot != std::string::npos && dot > 0) stem = stem.substr(0, dot);
  return stem;
}

}  // namespace detail::yaml

}  // namespace sbmpo::io
