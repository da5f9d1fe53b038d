//! @file scenario.cpp
//! Parsing and validation of sbmpo-plan scenario files. See scenario.hpp and the README.
//!
//! Checks, in the order they run (the first failure is reported):
//!   1. the file can be opened and read;
//!   2. the YAML is well formed (reported as FILE:LINE:COL);
//!   3. structure: the top level and every block is a mapping with known keys (unknown keys get a
//!      "did you mean" suggestion within edit distance 2, or 1/3 of the key's length), no key is
//!      repeated, required keys are present, numbers are numbers, vectors have 3 (quaternions 4)
//!      elements, nothing is NaN or Inf;
//!   4. values: mass, inertia, sizes, bounds, tolerances, step, grid cells, radii, lengths and
//!      scales are positive; the inertia is symmetric positive definite and a rigid body's
//!      (principal moments obey the triangle inequality); quaternions are unit within 1e-6
//!      (then normalised); mesh files exist and are readable;
//!   5. consistency with the obstacles: the start, and the whole goal region, do not overlap a
//!      sphere, box or cylinder (centre closer to its surface than half the spacecraft's
//!      smallest edge plus the clearance). Meshes go through ParseOptions::mesh_collides when set;
//!   6. detectable unreachability: (a) with imminent-collision checking on, a start (or goal)
//!      velocity toward an obstacle above the eq. (10) stopping speed sqrt(2 a d), with a the
//!      largest acceleration |max_thrust|/mass; (b) a goal farther (in position or in velocity)
//!      than the largest acceleration can cover in the longest trajectory the limits allow,
//!      step_s * min(max_iterations, max_nodes - 1): the bound |dr| - tol <= |v0| T + a T^2 / 2
//!      and |dv| - tol <= a T. Rotation is not bounded this way, because the gyroscopic term of
//!      a non-isotropic inertia gives no simple lower bound on the time.

#include "scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include <sys/stat.h>

namespace sbmpo::cli {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

std::string format_error(const std::string& file, const std::string& key_path,
                         const std::string& message, int line, int column) {
  std::ostringstream os;
  os << file;
  if (line > 0) os << ':' << line << ':' << column;
  os << ": ";
  if (!key_path.empty()) os << key_path << ": ";
  os << message;
  return os.str();
}

//! Shortest round-trip text of a double, for messages.
std::string num(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

const char* type_name(const YAML::Node& n) {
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

std::string child_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}
std::string index_path(const std::string& parent, std::size_t i) {
  return parent + "[" + std::to_string(i) + "]";
}

//! All parsing helpers share the file name for their errors.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    throw ScenarioError(file_, path, message);
  }

  //! Check that `it` is a mapping (null counts as empty) whose keys are all in `allowed`, none
  //! repeated. Unknown keys get a did-you-mean suggestion.
  void expect_map(const Item& it, std::initializer_list<const char*> allowed) const {
    if (it.node.IsNull()) return;
    if (!it.node.IsMap())
      fail(it.path.empty() ? std::string("(top level)") : it.path,
           std::string("expected a mapping, got ") + type_name(it.node));
    std::set<std::string> seen;
    for (const auto& kv : it.node) {
      if (!kv.first.IsScalar())
        fail(it.path.empty() ? std::string("(top level)") : it.path,
             "keys must be plain names, got " + std::string(type_name(kv.first)));
      const std::string key = kv.first.Scalar();
      const std::string path = child_path(it.path, key);
      if (!seen.insert(key).second) fail(path, "key '" + key + "' is given more than once");
      bool known = false;
      for (const char* a : allowed) known = known || key == a;
      if (known) continue;
      std::string best;
      std::size_t best_d = std::numeric_limits<std::size_t>::max();
      for (const char* a : allowed) {
        const std::size_t d = edit_distance(key, a);
        if (d < best_d) {
          best_d = d;
          best = a;
        }
      }
      const std::size_t limit = std::max<std::size_t>(2, key.size() / 3);
      std::string msg = "unknown key '" + key + "'";
      if (!best.empty() && best_d <= limit) {
        msg += " (did you mean '" + best + "'?)";
      } else {
        msg += " (expected one of:";
        for (const char* a : allowed) msg += std::string(" ") + a;
        msg += ")";
      }
      fail(path, msg);
    }
  }

  //! The child `key` of mapping `it`; its node is undefined (not present) when absent.
  Item child(const Item& it, const char* key) const {
    Item c;
    c.path = child_path(it.path, key);
    c.found = false;
    if (it.node.IsMap()) {
      // Look the key up without inserting (const access).
      const YAML::Node& parent = it.node;
      for (const auto& kv : parent)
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
    if (!it.node.IsScalar())
      fail(it.path, std::string("expected a number, got ") + type_name(it.node));
    if (it.node.Tag() == "!")
      fail(it.path, "expected a number, got the quoted string \"" + it.node.Scalar() + "\"");
    const std::string s = it.node.Scalar();
    std::string lower = s;
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    if (lower == ".nan" || lower == "nan")
      fail(it.path, "must be a finite number, got " + s);
    if (lower == ".inf" || lower == "+.inf" || lower == "-.inf" || lower == "inf" ||
        lower == "+inf" || lower == "-inf" || lower == "infinity" || lower == "-infinity" ||
        lower == "+infinity")
      fail(it.path, "must be a finite number, got " + s);
    if (s.empty()) fail(it.path, "expected a number, got an empty value");
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end == s.c_str() || *end != '\0')
      fail(it.path, "expected a number, got '" + s + "'");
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
    if (!it.node.IsScalar())
      fail(it.path, std::string("expected a string, got ") + type_name(it.node));
    return it.node.Scalar();
  }

  //! One of `choices`, with a did-you-mean suggestion otherwise.
  std::string choice(const Item& it, std::initializer_list<const char*> choices) const {
    const std::string s = string(it);
    std::string best;
    std::size_t best_d = std::numeric_limits<std::size_t>::max();
    for (const char* c : choices) {
      if (s == c) return s;
      const std::size_t d = edit_distance(s, c);
      if (d < best_d) {
        best_d = d;
        best = c;
      }
    }
    std::string msg = "unknown value '" + s + "'";
    if (best_d <= std::max<std::size_t>(2, s.size() / 3)) msg += " (did you mean '" + best + "'?)";
    msg += "; expected one of:";
    for (const char* c : choices) msg += std::string(" ") + c;
    fail(it.path, msg);
  }

  //! A list of exactly n finite numbers.
  Eigen::VectorXd vector(const Item& it, int n) const {
    if (!it.node.IsSequence())
      fail(it.path, "expected a list of " + std::to_string(n) + " numbers, got " +
                        type_name(it.node));
    if (it.node.size() != static_cast<std::size_t>(n))
      fail(it.path, "expected a list of " + std::to_string(n) + " numbers, got " +
                        std::to_string(it.node.size()) +
                        (it.node.size() == 1 ? " element" : " elements"));
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i)
      v[i] = number(Item{it.node[static_cast<std::size_t>(i)], index_path(it.path, i)});
    return v;
  }
  Eigen::Vector3d vec3(const Item& it) const { return vector(it, 3); }
  Eigen::Vector3d positive_vec3(const Item& it) const {
    const Eigen::Vector3d v = vec3(it);
    for (int i = 0; i < 3; ++i)
      if (!(v[i] > 0.0)) fail(index_path(it.path, i), "must be positive, got " + num(v[i]));
    return v;
  }

  //! Unit quaternion [w, x, y, z]; |q| within 1e-6 of 1 is normalised, anything else rejected.
  Eigen::Quaterniond quaternion(const Item& it) const {
    const Eigen::VectorXd v = vector(it, 4);
    const double n = v.norm();
    if (n < 1e-12) fail(it.path, "quaternion is zero; expected a unit quaternion [w, x, y, z]");
    if (std::abs(n - 1.0) > 1e-6)
      fail(it.path, "quaternion norm is " + num(n) +
                        "; expected a unit quaternion [w, x, y, z] (norm within 1e-6 of 1)");
    Eigen::Quaterniond q(v[0], v[1], v[2], v[3]);
    q.normalize();
    return q;
  }

  //! `attitude_euler_deg` or `attitude_quaternion` of block `it`; identity when neither.
  Eigen::Quaterniond attitude(const Item& it) const {
    const Item e = child(it, "attitude_euler_deg");
    const Item q = child(it, "attitude_quaternion");
    if (present(e) && present(q))
      fail(it.path, "give either attitude_euler_deg or attitude_quaternion, not both");
    if (present(q)) return quaternion(q);
    if (present(e)) {
      const Eigen::Vector3d a = vec3(e) * kDeg;
      return quaternion_from_euler_zyx(a[0], a[1], a[2]);
    }
    return Eigen::Quaterniond::Identity();
  }

 private:
  std::string file_;
};

Eigen::Matrix3d read_inertia(const Reader& rd, const Item& it) {
  if (it.node.IsSequence() && it.node.size() == 3 && it.node[0].IsSequence()) {
    Eigen::Matrix3d J;
    for (int r = 0; r < 3; ++r) {
      const Item row{it.node[static_cast<std::size_t>(r)], index_path(it.path, r)};
      J.row(r) = rd.vec3(row).transpose();
    }
    const double scale = J.cwiseAbs().maxCoeff();
    for (int r = 0; r < 3; ++r)
      for (int c = r + 1; c < 3; ++c)
        if (std::abs(J(r, c) - J(c, r)) > 1e-9 * std::max(scale, 1e-300))
          rd.fail(it.path, "inertia matrix is not symmetric: [" + std::to_string(r) + "][" +
                               std::to_string(c) + "] = " + num(J(r, c)) + " but [" +
                               std::to_string(c) + "][" + std::to_string(r) + "] = " +
                               num(J(c, r)));
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(J);
    const Eigen::Vector3d ev = es.eigenvalues();  // ascending
    if (!(ev[0] > 0.0))
      rd.fail(it.path, "inertia matrix is not positive definite (smallest eigenvalue " +
                           num(ev[0]) + ")");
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

StateSpec read_state(const Reader& rd, const Item& it, bool is_goal) {
  if (!it.node.IsMap())
    rd.fail(it.path, std::string("expected a mapping, got ") + type_name(it.node));
  if (is_goal)
    rd.expect_map(it, {"position", "velocity", "attitude_euler_deg", "attitude_quaternion",
                       "angular_velocity_deg_s", "angular_velocity_rad_s", "tolerance"});
  else
    rd.expect_map(it, {"position", "velocity", "attitude_euler_deg", "attitude_quaternion",
                       "angular_velocity_deg_s", "angular_velocity_rad_s"});
  StateSpec s;
  s.position_m = rd.vec3(rd.require(it, "position"));
  if (const Item v = rd.child(it, "velocity"); Reader::present(v)) s.velocity_mps = rd.vec3(v);
  s.attitude = rd.attitude(it);
  const Item wd = rd.child(it, "angular_velocity_deg_s");
  const Item wr = rd.child(it, "angular_velocity_rad_s");
  if (Reader::present(wd) && Reader::present(wr))
    rd.fail(it.path, "give either angular_velocity_deg_s or angular_velocity_rad_s, not both");
  if (Reader::present(wd)) s.angular_velocity_radps = rd.vec3(wd) * kDeg;
  if (Reader::present(wr)) s.angular_velocity_radps = rd.vec3(wr);
  return s;
}

GoalTolerance read_tolerance(const Reader& rd, const Item& it) {
  GoalTolerance t;
  if (!Reader::present(it) || it.node.IsNull()) return t;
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
  return t;
}

SpacecraftSpec read_spacecraft(const Reader& rd, const Item& it) {
  SpacecraftSpec sc;
  if (!Reader::present(it) || it.node.IsNull()) return sc;
  rd.expect_map(it, {"mass", "inertia", "size", "max_thrust", "max_torque"});
  if (const Item c = rd.child(it, "mass"); Reader::present(c)) sc.mass_kg = rd.positive(c);
  if (const Item c = rd.child(it, "inertia"); Reader::present(c)) sc.inertia_kgm2 = read_inertia(rd, c);
  if (const Item c = rd.child(it, "size"); Reader::present(c)) sc.size_m = rd.positive_vec3(c);
  if (const Item c = rd.child(it, "max_thrust"); Reader::present(c))
    sc.max_thrust_N = rd.positive_vec3(c);
  if (const Item c = rd.child(it, "max_torque"); Reader::present(c))
    sc.max_torque_Nm = rd.positive_vec3(c);
  return sc;
}

bool has_mesh_extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos) return false;
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return ext == "stl" || ext == "obj";
}

std::string resolve(const std::string& directory, const std::string& p) {
  if (p.empty() || p[0] == '/' || directory.empty()) return p;
  return directory + "/" + p;
}

Obstacle read_obstacle(const Reader& rd, const Item& it, const std::string& directory) {
  if (!it.node.IsMap() || it.node.size() != 1)
    rd.fail(it.path, "expected a mapping with exactly one of: sphere, box, cylinder, mesh");
  rd.expect_map(it, {"sphere", "box", "cylinder", "mesh"});
  Obstacle o;
  const std::string kind = it.node.begin()->first.Scalar();
  const Item b = rd.child(it, kind.c_str());
  o.key_path = b.path;
  if (!b.node.IsMap())
    rd.fail(b.path, std::string("expected a mapping, got ") + type_name(b.node));
  if (kind == "sphere") {
    o.kind = Obstacle::Kind::Sphere;
    rd.expect_map(b, {"center", "radius"});
    o.center_m = rd.vec3(rd.require(b, "center"));
    o.radius_m = rd.positive(rd.require(b, "radius"));
  } else if (kind == "box") {
    o.kind = Obstacle::Kind::Box;
    rd.expect_map(b, {"center", "size", "attitude_euler_deg", "attitude_quaternion"});
    o.center_m = rd.vec3(rd.require(b, "center"));
    o.size_m = rd.positive_vec3(rd.require(b, "size"));
    o.attitude = rd.attitude(b);
  } else if (kind == "cylinder") {
    o.kind = Obstacle::Kind::Cylinder;
    rd.expect_map(b, {"center", "radius", "length", "attitude_euler_deg", "attitude_quaternion"});
    o.center_m = rd.vec3(rd.require(b, "center"));
    o.radius_m = rd.positive(rd.require(b, "radius"));
    o.length_m = rd.positive(rd.require(b, "length"));
    o.attitude = rd.attitude(b);
  } else {
    o.kind = Obstacle::Kind::Mesh;
    rd.expect_map(b, {"file", "position", "attitude_euler_deg", "attitude_quaternion", "scale"});
    const Item f = rd.require(b, "file");
    o.mesh_file = rd.string(f);
    if (o.mesh_file.empty()) rd.fail(f.path, "mesh file name is empty");
    o.mesh_path = resolve(directory, o.mesh_file);
    if (const Item p = rd.child(b, "position"); Reader::present(p)) o.center_m = rd.vec3(p);
    o.attitude = rd.attitude(b);
    if (const Item s = rd.child(b, "scale"); Reader::present(s)) o.scale = rd.positive(s);
    if (!has_mesh_extension(o.mesh_file))
      rd.fail(f.path, "mesh file '" + o.mesh_file + "' is not a .stl or .obj file");
    std::ifstream in(o.mesh_path, std::ios::binary);
    if (!in) {
      const int e = errno;
      rd.fail(f.path, "cannot read mesh file '" + o.mesh_path + "': " +
                          (e != 0 ? std::strerror(e) : "cannot open"));
    }
    char c = 0;
    if (!in.get(c)) rd.fail(f.path, "cannot read mesh file '" + o.mesh_path + "': it is empty or unreadable");
  }
  return o;
}

PlannerSettings read_planner(const Reader& rd, const Item& it) {
  PlannerSettings p;
  if (!Reader::present(it) || it.node.IsNull()) return p;
  rd.expect_map(it, {"objective", "step_s", "samples_per_expansion", "sampler", "corner_samples",
                     "seed", "grid", "max_iterations", "max_nodes", "time_budget_s",
                     "heuristic_weight", "imminent_collision", "clearance_m",
                     "goal_check_on_generation", "analytic_connection", "connect_every",
                     "improve_iterations"});
  if (const Item c = rd.child(it, "objective"); Reader::present(c)) {
    const std::string s = rd.choice(c, {"min_time", "min_distance", "min_fuel"});
    p.objective = s == "min_time" ? Objective::MinTime
                  : s == "min_distance" ? Objective::MinDistance
                                        : Objective::MinFuel;
  }
  if (const Item c = rd.child(it, "step_s"); Reader::present(c)) p.step_s = rd.positive(c);
  if (const Item c = rd.child(it, "samples_per_expansion"); Reader::present(c))
    p.samples_per_expansion = static_cast<int>(rd.integer(c, 1, 100000));
  if (const Item c = rd.child(it, "sampler"); Reader::present(c)) {
    const std::string s = rd.choice(c, {"uniform", "halton", "corners+uniform"});
    p.sampler = s == "uniform" ? SamplerKind::Uniform
                : s == "halton" ? SamplerKind::Halton
                                : SamplerKind::CornersUniform;
  }
  if (const Item c = rd.child(it, "corner_samples"); Reader::present(c))
    p.corner_samples = static_cast<int>(rd.integer(c, 0, 64));
  if (const Item c = rd.child(it, "seed"); Reader::present(c)) p.seed = rd.unsigned64(c);
  if (const Item g = rd.child(it, "grid"); Reader::present(g) && !g.node.IsNull()) {
    rd.expect_map(g, {"position_m", "velocity_mps", "attitude_deg", "attitude_rad",
                      "angular_velocity_deg_s", "angular_velocity_rad_s"});
    if (const Item c = rd.child(g, "position_m"); Reader::present(c)) p.grid_position_m = rd.positive(c);
    if (const Item c = rd.child(g, "velocity_mps"); Reader::present(c))
      p.grid_velocity_mps = rd.positive(c);
    const Item ad = rd.child(g, "attitude_deg"), ar = rd.child(g, "attitude_rad");
    if (Reader::present(ad) && Reader::present(ar))
      rd.fail(g.path, "give either attitude_deg or attitude_rad, not both");
    // A rotation by theta moves the quaternion components by about theta / 2.
    if (Reader::present(ad)) p.grid_quaternion = 0.5 * rd.positive(ad) * kDeg;
    if (Reader::present(ar)) p.grid_quaternion = 0.5 * rd.positive(ar);
    const Item wd = rd.child(g, "angular_velocity_deg_s"), wr = rd.child(g, "angular_velocity_rad_s");
    if (Reader::present(wd) && Reader::present(wr))
      rd.fail(g.path, "give either angular_velocity_deg_s or angular_velocity_rad_s, not both");
    if (Reader::present(wd)) p.grid_angular_velocity_radps = rd.positive(wd) * kDeg;
    if (Reader::present(wr)) p.grid_angular_velocity_radps = rd.positive(wr);
  }
  if (const Item c = rd.child(it, "max_iterations"); Reader::present(c))
    p.max_iterations = static_cast<int>(rd.integer(c, 1, 2000000000));
  if (const Item c = rd.child(it, "max_nodes"); Reader::present(c))
    p.max_nodes = static_cast<int>(rd.integer(c, 2, 100000000));
  if (const Item c = rd.child(it, "time_budget_s"); Reader::present(c))
    p.time_budget_s = rd.non_negative(c);
  if (const Item c = rd.child(it, "heuristic_weight"); Reader::present(c))
    p.heuristic_weight = rd.non_negative(c);
  if (const Item c = rd.child(it, "imminent_collision"); Reader::present(c))
    p.imminent_collision = rd.boolean(c);
  if (const Item c = rd.child(it, "clearance_m"); Reader::present(c))
    p.clearance_m = rd.non_negative(c);
  if (const Item c = rd.child(it, "goal_check_on_generation"); Reader::present(c))
    p.goal_check_on_generation = rd.boolean(c);
  if (const Item c = rd.child(it, "analytic_connection"); Reader::present(c))
    p.analytic_connection = rd.boolean(c);
  if (const Item c = rd.child(it, "connect_every"); Reader::present(c))
    p.connect_every = static_cast<int>(rd.integer(c, 1, 2000000000));
  if (const Item c = rd.child(it, "improve_iterations"); Reader::present(c))
    p.improve_iterations = static_cast<int>(rd.integer(c, 0, 2000000000));
  if (p.sampler == SamplerKind::CornersUniform && p.corner_samples > p.samples_per_expansion)
    rd.fail(child_path(it.path, "corner_samples"),
            "must not exceed samples_per_expansion (" + std::to_string(p.samples_per_expansion) +
                "), got " + std::to_string(p.corner_samples));
  return p;
}

//! Distance from `p` to the nearest point of `o` along the direction of travel, and the speed
//! component toward it, for the eq. (10) check.
double speed_toward(const Obstacle& o, const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
  // Direction toward the obstacle: the negative gradient of the signed distance, by central
  // differences (exact enough for the check, and shape-agnostic).
  const double h = 1e-6;
  Eigen::Vector3d g;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[i] = h;
    g[i] = (signed_distance(o, p + e) - signed_distance(o, p - e)) / (2 * h);
  }
  if (g.norm() < 1e-12) return 0.0;
  return -v.dot(g.normalized());
}

void check_consistency(const Reader& rd, const Scenario& s, const ParseOptions& opt) {
  const double r_in = 0.5 * s.spacecraft.size_m.minCoeff();
  const double margin = r_in + s.planner.clearance_m;
  const double a_max = s.spacecraft.max_thrust_N.norm() / s.spacecraft.mass_kg;

  for (const Obstacle& o : s.obstacles) {
    if (o.kind == Obstacle::Kind::Mesh) {
      if (opt.mesh_collides) {
        if (opt.mesh_collides(o, s.start.position_m, s.spacecraft.size_m, s.planner.clearance_m))
          rd.fail("start.position", "the start overlaps obstacle " + o.key_path + " (mesh '" +
                                        o.mesh_file + "')");
        if (opt.mesh_collides(o, s.goal.position_m, s.spacecraft.size_m, s.planner.clearance_m))
          rd.fail("goal.position", "the goal overlaps obstacle " + o.key_path + " (mesh '" +
                                       o.mesh_file + "')");
      }
      continue;
    }
    const double ds = signed_distance(o, s.start.position_m);
    if (ds < margin)
      rd.fail("start.position",
              "the start is inside obstacle " + o.key_path + ": its centre is " + num(ds) +
                  " m from the obstacle's surface, less than half the spacecraft's smallest edge "
                  "plus clearance_m (" + num(margin) + " m)");
    const double dg = signed_distance(o, s.goal.position_m);
    if (dg + s.tolerance.position_m < margin)
      rd.fail("goal.position",
              "the goal is inside obstacle " + o.key_path + ": its centre is " + num(dg) +
                  " m from the obstacle's surface, so no point within the position tolerance is "
                  "farther than half the spacecraft's smallest edge plus clearance_m (" +
                  num(margin) + " m)");
    if (s.planner.imminent_collision) {
      // Eq. (10): v_max = sqrt(2 a d), d the free distance to the obstacle.
      const double d0 = std::max(0.0, ds - margin);
      const double v0 = speed_toward(o, s.start.position_m, s.start.velocity_mps);
      const double vmax0 = std::sqrt(2.0 * a_max * d0);
      if (v0 > vmax0 + 1e-12)
        rd.fail("start.velocity", "the start moves toward obstacle " + o.key_path + " at " +
                                      num(v0) + " m/s, above the eq. (10) stopping speed " +
                                      num(vmax0) + " m/s: an imminent collision");
      const double d1 = std::max(0.0, dg - margin) + s.tolerance.position_m;
      const double v1 = speed_toward(o, s.goal.position_m, s.goal.velocity_mps) -
                        s.tolerance.velocity_mps;
      const double vmax1 = std::sqrt(2.0 * a_max * d1);
      if (v1 > vmax1 + 1e-12)
        rd.fail("goal.velocity", "the goal moves toward obstacle " + o.key_path + " at " +
                                     num(v1 + s.tolerance.velocity_mps) +
                                     " m/s, above the eq. (10) stopping speed " + num(vmax1) +
                                     " m/s, so the imminent-collision check rejects it");
    }
  }

  // Longest trajectory the limits allow: the path depth is at most max_iterations (each step
  // needs its parent expanded) and at most max_nodes - 1.
  const double horizon_s =
      s.planner.step_s *
      static_cast<double>(std::min<std::int64_t>(s.planner.max_iterations, s.planner.max_nodes - 1));
  const double dr = std::max(0.0, (s.goal.position_m - s.start.position_m).norm() - s.tolerance.position_m);
  const double dv = std::max(0.0, (s.goal.velocity_mps - s.start.velocity_mps).norm() - s.tolerance.velocity_mps);
  const double v0 = s.start.velocity_mps.norm();
  // Smallest T with v0 T + a T^2 / 2 >= dr, and with a T >= dv.
  const double t_pos = dr <= 0.0 ? 0.0 : (-v0 + std::sqrt(v0 * v0 + 2.0 * a_max * dr)) / a_max;
  const double t_vel = dv / a_max;
  const double t_min = std::max(t_pos, t_vel);
  if (t_min > horizon_s)
    rd.fail("goal", "the goal is out of reach within the planner limits: with at most " +
                        num(a_max) + " m/s^2 it takes at least " + num(t_min) +
                        " s, but step_s * min(max_iterations, max_nodes - 1) allows " +
                        num(horizon_s) + " s");
}

}  // namespace

ScenarioError::ScenarioError(std::string file, std::string key_path, std::string message, int line,
                             int column)
    : std::runtime_error(format_error(file, key_path, message, line, column)),
      file_(std::move(file)),
      key_path_(std::move(key_path)),
      message_(std::move(message)),
      line_(line),
      column_(column) {}

const char* to_string(Objective o) noexcept {
  switch (o) {
    case Objective::MinTime: return "min_time";
    case Objective::MinDistance: return "min_distance";
    case Objective::MinFuel: return "min_fuel";
  }
  return "unknown";
}

const char* to_string(SamplerKind s) noexcept {
  switch (s) {
    case SamplerKind::Uniform: return "uniform";
    case SamplerKind::Halton: return "halton";
    case SamplerKind::CornersUniform: return "corners+uniform";
  }
  return "unknown";
}

const char* to_string(Obstacle::Kind k) noexcept {
  switch (k) {
    case Obstacle::Kind::Sphere: return "sphere";
    case Obstacle::Kind::Box: return "box";
    case Obstacle::Kind::Cylinder: return "cylinder";
    case Obstacle::Kind::Mesh: return "mesh";
  }
  return "unknown";
}

Eigen::Matrix<double, 13, 1> StateSpec::vector() const {
  Eigen::Matrix<double, 13, 1> x;
  x.segment<3>(0) = position_m;
  x.segment<3>(3) = velocity_mps;
  x[6] = attitude.w();
  x[7] = attitude.x();
  x[8] = attitude.y();
  x[9] = attitude.z();
  x.segment<3>(10) = angular_velocity_radps;
  return x;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

Eigen::Quaterniond quaternion_from_euler_zyx(double yaw_rad, double pitch_rad, double roll_rad) {
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX());
  return q.normalized();
}

double signed_distance(const Obstacle& o, const Eigen::Vector3d& p) {
  // Into the obstacle's own frame: attitude maps obstacle axes into the target frame.
  const Eigen::Vector3d l = o.attitude.conjugate() * (p - o.center_m);
  switch (o.kind) {
    case Obstacle::Kind::Sphere: return l.norm() - o.radius_m;
    case Obstacle::Kind::Box: {
      const Eigen::Vector3d q = l.cwiseAbs() - 0.5 * o.size_m;
      const double outside = q.cwiseMax(0.0).norm();
      const double inside = std::min(q.maxCoeff(), 0.0);
      return outside + inside;
    }
    case Obstacle::Kind::Cylinder: {
      const double dr = std::hypot(l.x(), l.y()) - o.radius_m;
      const double dz = std::abs(l.z()) - 0.5 * o.length_m;
      const double outside = std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
      return outside + std::min(std::max(dr, dz), 0.0);
    }
    case Obstacle::Kind::Mesh: break;
  }
  return std::numeric_limits<double>::infinity();
}

Scenario parse_scenario(const std::string& yaml_text, const std::string& file,
                        const std::string& directory, const ParseOptions& options) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    const int line = e.mark.is_null() ? 0 : e.mark.line + 1;
    const int col = e.mark.is_null() ? 0 : e.mark.column + 1;
    throw ScenarioError(file, "", "YAML syntax error: " + e.msg, line, col);
  }
  const Reader rd(file);
  try {
    Scenario s;
    s.file = file;
    s.directory = directory;
    const Item top{root, ""};
    if (!root.IsMap())
      rd.fail("(top level)", std::string("expected a mapping with at least start and goal, got ") +
                                 type_name(root));
    rd.expect_map(top, {"name", "spacecraft", "start", "goal", "obstacles", "planner"});
    if (const Item n = rd.child(top, "name"); Reader::present(n)) s.name = rd.string(n);
    if (s.name.empty()) {
      std::string stem = file.substr(file.find_last_of('/') == std::string::npos
                                         ? 0
                                         : file.find_last_of('/') + 1);
      const auto dot = stem.find_last_of('.');
      if (dot != std::string::npos && dot > 0) stem = stem.substr(0, dot);
      s.name = stem;
    }
    s.spacecraft = read_spacecraft(rd, rd.child(top, "spacecraft"));
    s.start = read_state(rd, rd.require(top, "start"), false);
    const Item goal = rd.require(top, "goal");
    s.goal = read_state(rd, goal, true);
    s.tolerance = read_tolerance(rd, rd.child(goal, "tolerance"));
    if (const Item obs = rd.child(top, "obstacles"); Reader::present(obs) && !obs.node.IsNull()) {
      if (!obs.node.IsSequence())
        rd.fail(obs.path, std::string("expected a list of obstacles, got ") + type_name(obs.node));
      for (std::size_t i = 0; i < obs.node.size(); ++i)
        s.obstacles.push_back(read_obstacle(rd, Item{obs.node[i], index_path(obs.path, i)}, directory));
    }
    s.planner = read_planner(rd, rd.child(top, "planner"));
    check_consistency(rd, s, options);
    return s;
  } catch (const ScenarioError&) {
    throw;
  } catch (const YAML::Exception& e) {
    // Should not happen (every access is checked first), but never let it escape untyped.
    throw ScenarioError(file, "", "invalid scenario: " + e.msg);
  }
}

Scenario load_scenario(const std::string& path, const ParseOptions& options) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw ScenarioError(path, "", "cannot open scenario file: it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int e = errno;
    throw ScenarioError(path, "", std::string("cannot open scenario file: ") +
                                      (e != 0 ? std::strerror(e) : "unknown error"));
  }
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw ScenarioError(path, "", "cannot read scenario file");
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? std::string(".") : path.substr(0, slash);
  return parse_scenario(buf.str(), path, slash == 0 ? std::string("/") : dir, options);
}

}  // namespace sbmpo::cli
