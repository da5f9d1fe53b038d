#pragma once
//! @file zoh_transfer.hpp
//! A piecewise-constant translation (target-frame acceleration a_k held over segment k, attitude
//! fixed) under a dynamics policy's linear translational model x' = A x + B a, and the
//! least-squares correction that makes it land exactly. The connector (guidance/connector.hpp)
//! lays a nominal profile on such a grid and calls correct().
//!
//! Segments come in up to kMaxPieces pieces, each cut into equal segments of h_p seconds, so
//! that only one zero-order hold (Φ(h_p), Γ(h_p)) per piece is needed (cw.hpp: closed form for
//! Hcw and FreeSpace, quadrature otherwise). The end state is
//!   x_N = Φ(T) x0 + Σ_k M_k a_k,   M_k = Φ(t_N - t_{k+1}) Γ(h_k),
//! which is exact for a linear policy (the model integrates a constant a exactly up to RK4's
//! truncation, ~1e-11 relative under HCW). correct() adds the δa_k of least
//! Σ_k h_k δb_kᵀ diag(w_k)⁻¹ δb_k (δb_k = Rᵀ δa_k: the correction in body axes, R the held
//! attitude, w_k > 0 per body axis) with Σ_k M_k δa_k = d (d = xf − x_N):
//!   δa_k = R diag(w_k / h_k) Rᵀ M_kᵀ λ,   W λ = d,   W = Σ_k M_k R diag(w_k / h_k) Rᵀ M_kᵀ,
//! a weighted ZOH controllability Gramian. With a zero nominal and unit weights this is the
//! minimum-energy ZOH sequence of cw::min_energy_controls. fit_box() then clips the body
//! components into the thrust box and corrects again with the clipped components' weights
//! lowered (a few active-set passes), which keeps a nominal at the box's edge feasible.
//!
//! Determinism: every reduction over more than three terms is written as a scalar loop in a
//! fixed order (Eigen's vectorised reductions sum in an order that depends on the SIMD width,
//! and a plan must not change with -march=native; sbmpo/config.hpp).

#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "sbmpo/params.hpp"
#include "sbmpo/spacecraft/dynamics/cw.hpp"
#include "sbmpo/spacecraft/dynamics/dynamics.hpp"

namespace sbmpo::spacecraft::detail {

//! Solve the symmetric positive definite 6x6 system W y = b in place by LDLᵀ after scaling W to
//! unit diagonal; false when a pivot falls below rcond_tol (singular or not positive definite).
inline bool solve_spd6(const double W[6][6], const double b[6], double y[6], double rcond_tol) noexcept {
  double s[6];
  for (int i = 0; i < 6; ++i) {
    if (!(W[i][i] > 0.0) || !std::isfinite(W[i][i])) return false;
    s[i] = 1.0 / std::sqrt(W[i][i]);
  }
  double L[6][6] = {}, D[6] = {};
  for (int j = 0; j < 6; ++j) {
    double d = W[j][j] * s[j] * s[j];
    for (int k = 0; k < j; ++k) d -= L[j][k] * L[j][k] * D[k];
    if (!(d > rcond_tol) || !std::isfinite(d)) return false;
    D[j] = d;
    L[j][j] = 1.0;
    for (int i = j + 1; i < 6; ++i) {
      double v = W[i][j] * s[i] * s[j];
      for (int k = 0; k < j; ++k) v -= L[i][k] * L[j][k] * D[k];
      L[i][j] = v / d;
    }
  }
  double z[6];
  for (int i = 0; i < 6; ++i) {
    double v = b[i] * s[i];
    for (int k = 0; k < i; ++k) v -= L[i][k] * z[k];
    z[i] = v;
  }
  for (int i = 0; i < 6; ++i) z[i] /= D[i];
  double ys[6];
  for (int i = 5; i >= 0; --i) {
    double v = z[i];
    for (int k = i + 1; k < 6; ++k) v -= L[k][i] * ys[k];
    ys[i] = v;
  }
  for (int i = 0; i < 6; ++i) y[i] = ys[i] * s[i];  // y = S (S W S)^-1 S b
  return true;
}

//! M v for a 3x3 M, each row summed left to right ((m0 v0 + m1 v1) + m2 v2).
inline Eigen::Vector3d mat3_vec(const Eigen::Matrix3d& M, const Eigen::Vector3d& v) noexcept {
  Eigen::Vector3d o;
  for (int i = 0; i < 3; ++i) o[i] = M(i, 0) * v[0] + M(i, 1) * v[1] + M(i, 2) * v[2];
  return o;
}
//! Mᵀ v for a 3x3 M, in the same fixed order.
inline Eigen::Vector3d mat3t_vec(const Eigen::Matrix3d& M, const Eigen::Vector3d& v) noexcept {
  Eigen::Vector3d o;
  for (int i = 0; i < 3; ++i) o[i] = M(0, i) * v[0] + M(1, i) * v[1] + M(2, i) * v[2];
  return o;
}

//! Solve the 3x3 system A x = b by Gaussian elimination with partial pivoting. False when the
//! smallest pivot is below rcond_tol times the largest entry of A (singular to working
//! precision) or the result is not finite.
inline bool solve3(const double A_in[3][3], const double b_in[3], double x[3], double rcond_tol) noexcept {
  double A[3][3], b[3], amax = 0.0;
  for (int i = 0; i < 3; ++i) {
    b[i] = b_in[i];
    for (int j = 0; j < 3; ++j) {
      A[i][j] = A_in[i][j];
      amax = std::fmax(amax, std::fabs(A[i][j]));
    }
  }
  if (!(amax > 0.0) || !std::isfinite(amax)) return false;
  for (int c = 0; c < 3; ++c) {
    int p = c;
    for (int i = c + 1; i < 3; ++i)
      if (std::fabs(A[i][c]) > std::fabs(A[p][c])) p = i;
    if (!(std::fabs(A[p][c]) > rcond_tol * amax)) return false;
    if (p != c) {
      for (int j = 0; j < 3; ++j) {
        const double t = A[c][j];
        A[c][j] = A[p][j];
        A[p][j] = t;
      }
      const double t = b[c];
      b[c] = b[p];
      b[p] = t;
    }
    for (int i = c + 1; i < 3; ++i) {
      const double f = A[i][c] / A[c][c];
      for (int j = c; j < 3; ++j) A[i][j] -= f * A[c][j];
      b[i] -= f * b[c];
    }
  }
  for (int i = 2; i >= 0; --i) {
    double v = b[i];
    for (int j = i + 1; j < 3; ++j) v -= A[i][j] * x[j];
    x[i] = v / A[i][i];
    if (!std::isfinite(x[i])) return false;
  }
  return true;
}

//! The two impulses of a transfer of duration T (the same transfer as cw::two_impulse, solved
//! with the fixed-order scalar code above).
struct Impulses {
  double dv1[3] = {0.0, 0.0, 0.0};  //!< at t = 0, m/s, target frame
  double dv2[3] = {0.0, 0.0, 0.0};  //!< at t = T
  double total_mps = 0.0;           //!< |dv1| + |dv2|
};

//! From x0 = [r0; v0] to xf = [rf; vf] in T seconds under the policy's transition():
//! v0⁺ = Φ_rv⁻¹ (rf − Φ_rr r0), dv1 = v0⁺ − v0, dv2 = vf − (Φ_vr r0 + Φ_vv v0⁺). False where
//! Φ_rv(T) is singular (HCW: n T = 2kπ and its in-plane and out-of-plane companions).
template <class Dynamics>
bool two_impulse(const Dynamics& d, const double x0[6], const double xf[6], double T_s,
                 Impulses& out) noexcept {
  if (!(T_s > 0.0) || !std::isfinite(T_s)) return false;
  const TranslationMatrix phi = d.transition(T_s);
  double A[3][3], b[3], v[3];
  for (int i = 0; i < 3; ++i) {
    b[i] = xf[i] - (phi(i, 0) * x0[0] + phi(i, 1) * x0[1] + phi(i, 2) * x0[2]);
    for (int j = 0; j < 3; ++j) A[i][j] = phi(i, 3 + j);
  }
  if (!solve3(A, b, v, 1e-9)) return false;
  double n1 = 0.0, n2 = 0.0;
  for (int i = 0; i < 3; ++i) {
    out.dv1[i] = v[i] - x0[3 + i];
    const double vT = phi(3 + i, 0) * x0[0] + phi(3 + i, 1) * x0[1] + phi(3 + i, 2) * x0[2] +
                      phi(3 + i, 3) * v[0] + phi(3 + i, 4) * v[1] + phi(3 + i, 5) * v[2];
    out.dv2[i] = xf[3 + i] - vT;
    n1 += out.dv1[i] * out.dv1[i];
    n2 += out.dv2[i] * out.dv2[i];
  }
  out.total_mps = std::sqrt(n1) + std::sqrt(n2);
  return std::isfinite(out.total_mps);
}

//! Solve the general 6x6 system A x = b by Gaussian elimination with partial pivoting (scalar
//! loops, fixed order); false when a pivot is zero or the result is not finite.
inline bool solve6(const double A_in[6][6], const double b_in[6], double x[6]) noexcept {
  double A[6][6], b[6];
  for (int i = 0; i < 6; ++i) {
    b[i] = b_in[i];
    for (int j = 0; j < 6; ++j) A[i][j] = A_in[i][j];
  }
  for (int c = 0; c < 6; ++c) {
    int p = c;
    for (int i = c + 1; i < 6; ++i)
      if (std::fabs(A[i][c]) > std::fabs(A[p][c])) p = i;
    if (!(std::fabs(A[p][c]) > 0.0)) return false;
    if (p != c) {
      for (int j = 0; j < 6; ++j) {
        const double t = A[c][j];
        A[c][j] = A[p][j];
        A[p][j] = t;
      }
      const double t = b[c];
      b[c] = b[p];
      b[p] = t;
    }
    for (int i = c + 1; i < 6; ++i) {
      const double f = A[i][c] / A[c][c];
      for (int j = c; j < 6; ++j) A[i][j] -= f * A[c][j];
      b[i] -= f * b[c];
    }
  }
  for (int i = 5; i >= 0; --i) {
    double v = b[i];
    for (int j = i + 1; j < 6; ++j) v -= A[i][j] * x[j];
    x[i] = v / A[i][i];
    if (!std::isfinite(x[i])) return false;
  }
  return true;
}

template <class Dynamics>
class ZohTransfer {
 public:
  static constexpr int kMaxPieces = 8;
  static constexpr int kMaxSegments = kMaxConnectSegments;

  void clear() noexcept {
    pieces_ = 0;
    segments_ = 0;
    total_s_ = 0.0;
  }
  //! Append a piece of duration_s cut into the fewest equal segments of at most max_segment_s,
  //! keeping the total within max_segments. False (nothing appended) when it does not fit.
  bool add_piece(double duration_s, double max_segment_s, int max_segments) noexcept {
    if (!(duration_s > 0.0) || !std::isfinite(duration_s)) return duration_s == 0.0;
    if (pieces_ >= kMaxPieces) return false;
    const double n = std::ceil(duration_s / max_segment_s - 1e-9);
    const int room = (max_segments < kMaxSegments ? max_segments : kMaxSegments) - segments_;
    if (!(n <= static_cast<double>(room))) return false;  // also NaN
    const int count = n < 1.0 ? 1 : static_cast<int>(n);
    Piece& p = piece_[pieces_++];
    p.first = segments_;
    p.count = count;
    p.h_s = duration_s / count;
    p.start_s = total_s_;
    for (int k = 0; k < count; ++k) {
      accel_[segments_ + k].setZero();
      weight_[segments_ + k].setOnes();
      piece_of_[segments_ + k] = static_cast<unsigned char>(pieces_ - 1);
    }
    segments_ += count;
    total_s_ += duration_s;
    return true;
  }

  int segments() const noexcept { return segments_; }
  double total_s() const noexcept { return total_s_; }
  double segment_s(int k) const noexcept { return piece_[piece_of_[k]].h_s; }
  double start_s(int k) const noexcept {
    const Piece& p = piece_[piece_of_[k]];
    return p.start_s + (k - p.first) * p.h_s;
  }
  Eigen::Vector3d& accel_T_mps2(int k) noexcept { return accel_[k]; }
  const Eigen::Vector3d& accel_T_mps2(int k) const noexcept { return accel_[k]; }
  //! Correction weights of segment k, per body axis (> 0; 1 by default).
  Eigen::Vector3d& weight(int k) noexcept { return weight_[k]; }
  //! The held attitude (body to T) that the body axes of the weights refer to.
  void set_attitude(const Eigen::Matrix3d& R_body_to_T) noexcept { R_ = R_body_to_T; }

  //! Φ(h_p) and Γ(h_p) of every piece.
  void discretize(const Dynamics& d) noexcept {
    for (int p = 0; p < pieces_; ++p) {
      const cw::Zoh z = cw::zoh(d, piece_[p].h_s);
      for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 6; ++j) piece_[p].phi[i][j] = z.ad(i, j);
        for (int j = 0; j < 3; ++j) piece_[p].gam[i][j] = z.bd(i, j);
      }
    }
  }

  //! End state x_N from x0 under the current accelerations.
  void predict(const double x0[6], double xN[6]) const noexcept {
    double x[6], y[6];
    for (int i = 0; i < 6; ++i) x[i] = x0[i];
    for (int k = 0; k < segments_; ++k) {
      const Piece& p = piece_[piece_of_[k]];
      const Eigen::Vector3d& a = accel_[k];
      for (int i = 0; i < 6; ++i) {
        double v = 0.0;
        for (int j = 0; j < 6; ++j) v += p.phi[i][j] * x[j];
        v += p.gam[i][0] * a[0] + p.gam[i][1] * a[1] + p.gam[i][2] * a[2];
        y[i] = v;
      }
      for (int i = 0; i < 6; ++i) x[i] = y[i];
    }
    for (int i = 0; i < 6; ++i) xN[i] = x[i];
  }

  //! Add the weighted least-squares correction for the terminal miss d (target minus end state):
  //! afterwards the end state is the target (to rounding). False when the weighted Gramian is
  //! singular (fewer than two segments, say); the accelerations are then unchanged.
  bool correct_miss(const double d[6]) noexcept {
    double W[6][6] = {}, P[6][6] = {}, T[6][6];
    for (int i = 0; i < 6; ++i) P[i][i] = 1.0;
    for (int k = segments_ - 1; k >= 0; --k) {
      const Piece& p = piece_[piece_of_[k]];
      double M[6][3], MB[6][3];
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 3; ++j) {
          double v = 0.0;
          for (int l = 0; l < 6; ++l) v += P[i][l] * p.gam[l][j];
          M[i][j] = v;
        }
      for (int i = 0; i < 6; ++i)  // M R: the effect of a body-axis acceleration
        for (int j = 0; j < 3; ++j) MB[i][j] = M[i][0] * R_(0, j) + M[i][1] * R_(1, j) + M[i][2] * R_(2, j);
      const double c0 = weight_[k][0] / p.h_s, c1 = weight_[k][1] / p.h_s, c2 = weight_[k][2] / p.h_s;
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j <= i; ++j)
          W[i][j] += c0 * MB[i][0] * MB[j][0] + c1 * MB[i][1] * MB[j][1] + c2 * MB[i][2] * MB[j][2];
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) {
          double v = 0.0;
          for (int l = 0; l < 6; ++l) v += P[i][l] * p.phi[l][j];
          T[i][j] = v;
        }
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) P[i][j] = T[i][j];
    }
    for (int i = 0; i < 6; ++i)
      for (int j = i + 1; j < 6; ++j) W[i][j] = W[j][i];
    double lambda[6];
    if (!solve_spd6(W, d, lambda, 1e-13)) return false;
    // δa_k = (w_k / h_k) Γ_kᵀ μ_k, μ_{N-1} = λ, μ_{k-1} = Φ_kᵀ μ_k.
    double mu[6], nu[6];
    for (int i = 0; i < 6; ++i) mu[i] = lambda[i];
    for (int k = segments_ - 1; k >= 0; --k) {
      const Piece& p = piece_[piece_of_[k]];
      double g[3], gb[3];
      for (int j = 0; j < 3; ++j) {
        double v = 0.0;
        for (int l = 0; l < 6; ++l) v += p.gam[l][j] * mu[l];
        g[j] = v;  // Γ_kᵀ μ_k (target axes)
      }
      for (int j = 0; j < 3; ++j)  // diag(w / h) Rᵀ Γᵀ μ (body axes)
        gb[j] = weight_[k][j] / p.h_s * (R_(0, j) * g[0] + R_(1, j) * g[1] + R_(2, j) * g[2]);
      for (int j = 0; j < 3; ++j) accel_[k][j] += R_(j, 0) * gb[0] + R_(j, 1) * gb[1] + R_(j, 2) * gb[2];
      for (int j = 0; j < 6; ++j) {
        double v = 0.0;
        for (int l = 0; l < 6; ++l) v += p.phi[l][j] * mu[l];
        nu[j] = v;
      }
      for (int j = 0; j < 6; ++j) mu[j] = nu[j];
    }
    return true;
  }

  //! Correct so that x0 lands on xf. Skipped (true) when the miss is already below
  //! (pos_tol_m, vel_tol_mps).
  bool correct(const double x0[6], const double xf[6], double pos_tol_m,
               double vel_tol_mps) noexcept {
    double xN[6], d[6];
    predict(x0, xN);
    for (int i = 0; i < 6; ++i) d[i] = xf[i] - xN[i];
    if (!miss_exceeds(d, pos_tol_m, vel_tol_mps)) return true;
    return correct_miss(d);
  }

  //! The low-rank correction for a nominal that misses only a little (a feed-forward of a
  //! reference path: the zero-order-hold residual): one constant δa1 added to every segment
  //! before the split k_s (the segment boundary nearest T/2, at t_s) and one constant δa2 to
  //! every segment from k_s on. A constant acceleration over consecutive segments is a constant
  //! over their union, whose forced response is exact, so the six unknowns solve
  //!   Φ(T − t_s) Γ(t_s) δa1 + Γ(T − t_s) δa2 = d   (d = xf − x_N)
  //! with the closed forms of cw.hpp: O(N) for the prediction and O(1) for the solve, where
  //! correct() builds an N-term Gramian. Skipped (true) when the miss is already below the
  //! tolerances; false (accelerations unchanged) with fewer than two segments or a singular
  //! system.
  bool correct_two_piece(const Dynamics& d, const double x0[6], const double xf[6],
                         double pos_tol_m, double vel_tol_mps) noexcept {
    double xN[6], miss[6];
    predict(x0, xN);
    for (int i = 0; i < 6; ++i) miss[i] = xf[i] - xN[i];
    if (!miss_exceeds(miss, pos_tol_m, vel_tol_mps)) return true;
    if (segments_ < 2) return false;
    const double half = 0.5 * total_s_;
    int ks = 1;
    double ts = start_s(1);
    for (int k = 2; k < segments_; ++k) {
      const double s = start_s(k);
      if (std::fabs(s - half) < std::fabs(ts - half)) {
        ks = k;
        ts = s;
      }
    }
    const cw::Zoh z1 = cw::zoh(d, ts), z2 = cw::zoh(d, total_s_ - ts);
    double A[6][6], y[6];
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 3; ++j) {
        double v = 0.0;
        for (int l = 0; l < 6; ++l) v += z2.ad(i, l) * z1.bd(l, j);
        A[i][j] = v;
        A[i][3 + j] = z2.bd(i, j);
      }
    if (!solve6(A, miss, y)) return false;
    for (int k = 0; k < segments_; ++k)
      for (int j = 0; j < 3; ++j) accel_[k][j] += k < ks ? y[j] : y[3 + j];
    return true;
  }

  //! max over segments and body axes of |(R^T a_k)_j| / b_j (inf for a zero bound in use).
  double box_ratio(const Eigen::Vector3d& b_mps2) const noexcept {
    double r = 0.0;
    for (int k = 0; k < segments_; ++k)
      for (int j = 0; j < 3; ++j) {
        const double ab = R_(0, j) * accel_[k][0] + R_(1, j) * accel_[k][1] + R_(2, j) * accel_[k][2];
        const double q = std::fabs(ab) / b_mps2[j];
        if (!std::isfinite(q)) return std::numeric_limits<double>::infinity();
        if (q > r) r = q;
      }
    return r;
  }

  //! Body acceleration R^T a_k within the per-axis bounds b (1e-9 relative) for every segment?
  bool within_box(const Eigen::Vector3d& b_mps2) const noexcept {
    for (int k = 0; k < segments_; ++k)
      for (int j = 0; j < 3; ++j) {
        const double ab = R_(0, j) * accel_[k][0] + R_(1, j) * accel_[k][1] + R_(2, j) * accel_[k][2];
        if (!(std::fabs(ab) <= b_mps2[j] * (1.0 + 1e-9))) return false;
      }
    return true;
  }

  //! After correct(): up to `passes` times, clip every body component into the bounds b, give
  //! the clipped components the weight `clipped_weight`, and correct the clipped sequence again.
  //! True when the sequence lands (miss below the tolerances) within the box.
  bool fit_box(const double x0[6], const double xf[6], const Eigen::Vector3d& b_mps2, int passes,
               double clipped_weight, double pos_tol_m, double vel_tol_mps) noexcept {
    for (int pass = 0; pass < passes; ++pass) {
      if (within_box(b_mps2)) return true;
      for (int k = 0; k < segments_; ++k) {
        Eigen::Vector3d ab;
        for (int j = 0; j < 3; ++j)
          ab[j] = R_(0, j) * accel_[k][0] + R_(1, j) * accel_[k][1] + R_(2, j) * accel_[k][2];
        for (int j = 0; j < 3; ++j) {
          if (std::fabs(ab[j]) > b_mps2[j]) {
            ab[j] = ab[j] > 0.0 ? b_mps2[j] : -b_mps2[j];
            weight_[k][j] = clipped_weight;
          }
        }
        for (int j = 0; j < 3; ++j) accel_[k][j] = R_(j, 0) * ab[0] + R_(j, 1) * ab[1] + R_(j, 2) * ab[2];
      }
      if (!correct(x0, xf, pos_tol_m, vel_tol_mps)) return false;
    }
    return within_box(b_mps2);
  }

  static bool miss_exceeds(const double d[6], double pos_tol_m, double vel_tol_mps) noexcept {
    const double ep = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    const double ev = d[3] * d[3] + d[4] * d[4] + d[5] * d[5];
    return !(ep <= pos_tol_m * pos_tol_m) || !(ev <= vel_tol_mps * vel_tol_mps);
  }

 private:
  struct Piece {
    int first = 0, count = 0;
    double h_s = 0.0, start_s = 0.0;
    double phi[6][6] = {};
    double gam[6][3] = {};
  };
  Piece piece_[kMaxPieces]{};
  Eigen::Vector3d accel_[kMaxSegments];
  Eigen::Vector3d weight_[kMaxSegments];
  Eigen::Matrix3d R_ = Eigen::Matrix3d::Identity();
  unsigned char piece_of_[kMaxSegments] = {};
  int pieces_ = 0, segments_ = 0;
  double total_s_ = 0.0;
};

}  // namespace sbmpo::spacecraft::detail
