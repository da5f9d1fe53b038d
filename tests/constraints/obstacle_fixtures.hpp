#pragma once
// Shared fixtures of the obstacle tests: states, random obstacles of every kind, meshes.
#include <cmath>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "brute_force.hpp"
#include "sbmpo/spacecraft/constraints/obstacle_field.hpp"
#include "sbmpo/spacecraft/problem.hpp"

namespace fixtures {

namespace sc = sbmpo::spacecraft;
namespace ob = sbmpo::spacecraft::obstacles;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using Eigen::Vector4d;

inline const double kPi = std::acos(-1.0);

inline std::string data_dir() {
  return (std::filesystem::path(__FILE__).parent_path().parent_path() / "data").string();
}

inline sc::State make_state(const Vector3d& r, const Vector3d& v = Vector3d::Zero(),
                            const Quaterniond& q = Quaterniond::Identity(),
                            const Vector3d& w = Vector3d::Zero()) {
  sc::State x = sc::State::Zero();
  x.segment<3>(sc::kPos) = r;
  x.segment<3>(sc::kVel) = v;
  x.segment<4>(sc::kQuat) << q.w(), q.x(), q.y(), q.z();
  x.segment<3>(sc::kOmega) = w;
  return x;
}

inline sc::State state_at(const brute::Pose& pose, const Vector3d& v = Vector3d::Zero()) {
  return make_state(pose.p, v, Quaterniond(pose.R));
}

inline Quaterniond about(const Vector3d& axis, double deg) {
  return Quaterniond(Eigen::AngleAxisd(deg * kPi / 180.0, axis.normalized()));
}
inline Vector4d wxyz(const Quaterniond& q) { return Vector4d(q.w(), q.x(), q.y(), q.z()); }

// A closed unit cube, 12 triangles (as tests/data/cube.obj).
inline std::shared_ptr<sc::TriangleMesh> cube_mesh() {
  auto m = std::make_shared<sc::TriangleMesh>();
  for (int i = 0; i < 8; ++i)
    m->vertices.emplace_back((i & 1) ? 0.5 : -0.5, (i & 2) ? 0.5 : -0.5, (i & 4) ? 0.5 : -0.5);
  const std::uint32_t f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                  {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : f) m->triangles.push_back({t[0], t[1], t[2]});
  return m;
}

// A UV sphere of radius 1 with `n` bands (2 n^2 triangles): a mesh with a real tree.
inline std::shared_ptr<sc::TriangleMesh> uv_sphere(int n) {
  auto m = std::make_shared<sc::TriangleMesh>();
  for (int i = 0; i <= n; ++i) {
    const double th = kPi * i / n;
    for (int j = 0; j < 2 * n; ++j) {
      const double ph = kPi * j / n;
      m->vertices.emplace_back(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
    }
  }
  const auto id = [n](int i, int j) { return static_cast<std::uint32_t>(i * 2 * n + (j % (2 * n))); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      m->triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m->triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

// One triangle standing in the y-z plane (a thin wall).
inline std::shared_ptr<sc::TriangleMesh> wall_triangle(double half) {
  auto m = std::make_shared<sc::TriangleMesh>();
  m->vertices = {Vector3d(0, -half, -half), Vector3d(0, half, -half), Vector3d(0, 0, half)};
  m->triangles = {{0u, 1u, 2u}};
  return m;
}

inline sc::Obstacle sphere(const Vector3d& c, double r) { return {ob::Sphere{c, r}, false}; }
inline sc::Obstacle box(const Vector3d& c, const Vector3d& size, const Quaterniond& q = Quaterniond::Identity()) {
  return {ob::Box{c, size, wxyz(q)}, false};
}
inline sc::Obstacle cylinder(const Vector3d& c, double r, double len,
                             const Quaterniond& q = Quaterniond::Identity()) {
  return {ob::Cylinder{c, r, len, wxyz(q)}, false};
}
inline sc::Obstacle mesh(std::shared_ptr<const sc::TriangleMesh> tris, const Vector3d& p,
                         const Quaterniond& q = Quaterniond::Identity(), double scale = 1.0) {
  ob::Mesh m;
  m.file = "test";
  m.triangles = std::move(tris);
  m.position_m = p;
  m.attitude = wxyz(q);
  m.scale = scale;
  return {m, false};
}

// A random obstacle of kind `kind` (0 sphere, 1 box, 2 cylinder, 3 mesh) near `c`.
inline sc::Obstacle random_obstacle(int kind, const Vector3d& c, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Quaterniond q(Eigen::Quaterniond(brute::rotation(brute::random_quaternion(rng))));
  switch (kind) {
    case 0: return sphere(c, 0.1 + u(rng));
    case 1: return box(c, Vector3d(0.05 + u(rng), 0.05 + 2 * u(rng), 0.05 + u(rng)), q);
    case 2: return cylinder(c, 0.05 + 0.8 * u(rng), 0.1 + 2 * u(rng), q);
    default: {
      static const auto ball = uv_sphere(6);
      static const auto cube = cube_mesh();
      return u(rng) < 0.5 ? mesh(cube, c, q, 0.3 + 1.5 * u(rng)) : mesh(ball, c, q, 0.3 + u(rng));
    }
  }
}

inline const char* kind_name(int kind) {
  static const char* names[] = {"sphere", "box", "cylinder", "mesh"};
  return names[kind];
}

// A field with `obstacles`, the given chaser size and margin, everything else default.
inline sc::ObstacleField make_field(const std::vector<sc::Obstacle>& obstacles, double margin = 0.0,
                                    const Vector3d& size = Vector3d::Ones(), bool eq10 = false) {
  sc::ObstacleFieldOptions o;
  o.spacecraft.size_m = size;
  o.clearance_margin_m = margin;
  o.imminent_collision = eq10;
  sc::ObstacleField f;
  const sc::ProblemError e = f.build(obstacles, o);
  if (e) throw std::runtime_error(e.field + " " + e.message);
  return f;
}

}  // namespace fixtures
