// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Inverse kinematics for a Chain: a joint-limit-respecting Levenberg-Marquardt solver
/// (Sugihara's damping, an active set for joints at their limits, deterministic restarts), for a
/// full pose or a position only.

#include <hifes/detail/extern_template.hpp>
#include <hifes/detail/random.hpp>
#include <hifes/errors.hpp>
#include <hifes/motion/kinematics.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace hifes {

/// @brief Why the solver stopped.
enum class IkStatus : std::uint8_t { Converged, MaxIterations, TimeBudget };

/// @brief The name of an IkStatus as reports and JSON print it.
[[nodiscard]] constexpr const char* to_string(IkStatus s) noexcept {
  return s == IkStatus::Converged       ? "converged"
         : s == IkStatus::MaxIterations ? "max-iterations"
                                        : "time-budget";
}

/// @brief Options of solve_ik().
struct IkOptions {
  bool position_only = false;        ///< solve for the position of the tip only (3 of the 6 pose coordinates)
  double position_tolerance = 1e-6;  ///< m: converged below this...
  double rotation_tolerance = 1e-5;  ///< rad: ...and this (full pose only)
  double rotation_weight = 0.25;     ///< m per rad in the error norm (an arm-length scale)
  int iterations_per_attempt = 15;   ///< then restart (tests/bench/bench_ik.cpp measured 15 to 40)
  int max_iterations = 3000;         ///< over all attempts
  /// Wall-clock bound (s); <= 0 for none, the default: with it the answer can depend on the
  /// machine's load, so only max_iterations bounds a solve unless you ask.
  double time_budget_s = 0.0;
  std::uint64_t seed = 1;  ///< restarts draw from this; same seed, same answer
};

/// @brief The answer: joints always inside their limits; ok() only when Converged.
template <typename Scalar>
struct [[nodiscard]] IkResult {
  IkStatus status = IkStatus::MaxIterations;   ///< Converged, or why not
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> q;  ///< the joint values found (the best, when not converged)
  Scalar position_error = std::numeric_limits<Scalar>::infinity();  ///< m
  Scalar rotation_error = std::numeric_limits<Scalar>::infinity();  ///< rad (0 for position only)
  int iterations = 0;  ///< damped least-squares iterations over all starts
  int restarts = 0;    ///< random restarts used
  /// @brief True when the solver converged within its tolerances.
  [[nodiscard]] bool ok() const noexcept { return status == IkStatus::Converged; }
};

namespace detail {
/// Solves H x = g in place (x holds g on entry) for a symmetric positive definite H of size n,
/// by Cholesky without pivoting; H's lower triangle is overwritten by the factor. The damped
/// normal equations of solve_ik() are positive definite (lambda > 0). Plain loops: Eigen's
/// LDLT would cost seconds of compile time in every unit that uses IK, for an 8 x 8 system.
template <typename Scalar, typename Matrix, typename Vector>
void cholesky_solve(Matrix& H, Vector& x, int n) {
  using std::sqrt;
  // On the coefficients themselves (column-major, H(i, j) = h[j * ld + i]): the same operations
  // in the same order as through Eigen's operator(), which a build without inlining (the
  // sanitizer tests at -O1, a user's debug build) calls a function for each.
  static_assert(!Matrix::IsRowMajor, "cholesky_solve: a column-major matrix");
  Scalar* const h = H.data();
  Scalar* const v = x.data();
  const std::ptrdiff_t ld = H.outerStride();
  const auto at = [h, ld](int i, int j) -> Scalar& { return h[j * ld + i]; };
  for (int j = 0; j < n; ++j) {
    Scalar d = at(j, j);
    for (int k = 0; k < j; ++k) d -= at(j, k) * at(j, k);
    d = sqrt(d);
    at(j, j) = d;
    for (int i = j + 1; i < n; ++i) {
      Scalar s = at(i, j);
      for (int k = 0; k < j; ++k) s -= at(i, k) * at(j, k);
      at(i, j) = s / d;
    }
  }
  for (int i = 0; i < n; ++i) {  // L y = g
    for (int k = 0; k < i; ++k) v[i] -= at(i, k) * v[k];
    v[i] /= at(i, i);
  }
  for (int i = n - 1; i >= 0; --i) {  // L^T x = y
    for (int k = i + 1; k < n; ++k) v[i] -= at(k, i) * v[k];
    v[i] /= at(i, i);
  }
}

template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> rotation_error_vector(const Eigen::Matrix<Scalar, 3, 3>& target,
                                                  const Eigen::Matrix<Scalar, 3, 3>& R) {
  const Eigen::AngleAxis<Scalar> aa(Eigen::Matrix<Scalar, 3, 3>(target * R.transpose()));
  return aa.axis() * aa.angle();
}
/// The checks of solve_ik()'s input. @throws InvalidArgument on a seed of the wrong size,
/// non-finite input, or a non-orthonormal rotation.
template <typename Scalar>
void check_ik_input(const Chain<Scalar>& chain, const Eigen::Transform<Scalar, 3, Eigen::Isometry>& target,
                    const typename Chain<Scalar>::VectorX& seed, const IkOptions& opt) {
  const int n = chain.dof();
  HIFES_REQUIRE(seed.size() == n,
                "expected a seed of " + std::to_string(n) + " joints, got " + std::to_string(seed.size()));
  HIFES_REQUIRE(seed.allFinite(), "the seed must be finite");
  HIFES_REQUIRE(target.matrix().allFinite(), "the target pose must be finite");
  HIFES_REQUIRE(opt.position_only ||
                    (target.linear().transpose() * target.linear() - Eigen::Matrix<Scalar, 3, 3>::Identity())
                            .cwiseAbs()
                            .maxCoeff() < Scalar(1e-6),
                "the target rotation must be orthonormal");
}

/// One damped least-squares step of solve_ik(): @p dq = (Ja^T Ja + lambda I)^-1 Ja^T e, where Ja
/// is the weighted Jacobian @p Jw (m rows, n joints) less the columns of the joints at a limit
/// whose step would leave it: those are frozen and the step solved again, at most twice. @p Ja,
/// @p H and @p dqn are the caller's work space.
template <typename Scalar, typename MatrixMN, typename MatrixNN, typename VectorM, typename VectorN,
          typename VectorX>
void damped_step(const MatrixMN& Jw, const VectorM& e, Scalar lambda, const VectorX& q, const VectorX& lo,
                 const VectorX& hi, int m, int n, MatrixMN& Ja, MatrixNN& H, VectorN& dqn, VectorX& dq) {
  Ja = Jw;
  // The products on the coefficients themselves (column-major, as cholesky_solve()).
  static_assert(!MatrixMN::IsRowMajor && !MatrixNN::IsRowMajor, "damped_step: column-major matrices");
  const Scalar* const a = Ja.data();
  const Scalar* const ev = e.data();
  Scalar* const hv = H.data();
  const std::ptrdiff_t lda = Ja.outerStride(), ldh = H.outerStride();
  for (int pass = 0; pass < 2; ++pass) {
    for (int i = 0; i < n; ++i) {  // H = Ja^T Ja + lambda I (lower triangle), dqn = Ja^T e
      const Scalar* const ai = a + i * lda;
      for (int j = 0; j <= i; ++j) {
        const Scalar* const aj = a + j * lda;
        Scalar h = i == j ? lambda : Scalar(0);
        for (int k = 0; k < m; ++k) h += ai[k] * aj[k];
        hv[j * ldh + i] = h;
      }
      Scalar g = 0;
      for (int k = 0; k < m; ++k) g += ai[k] * ev[k];
      dqn[i] = g;
    }
    cholesky_solve<Scalar>(H, dqn, n);
    dq = dqn;
    bool froze = false;
    for (int i = 0; i < n; ++i) {
      if ((q[i] >= hi[i] && dq[i] > 0) || (q[i] <= lo[i] && dq[i] < 0)) {
        if (Ja.col(i).squaredNorm() > 0) Ja.col(i).setZero(), froze = true;
      }
    }
    if (!froze) break;
  }
}

}  // namespace detail

/// @brief Solves for joints that put the chain's tip at @p target (root frame).
///
/// From @p seed (clamped into the limits), Levenberg-Marquardt steps dq = (J^T J + lambda I)^-1 J^T e
/// with lambda = E + 1e-6 (E the squared error over two: Sugihara 2011), the rotation rows weighted
/// by rotation_weight; a joint at a limit whose step points outwards is frozen for that step, and
/// every step is clamped into the limits, so joints never leave them. An attempt that has not
/// converged in iterations_per_attempt restarts from a uniform random in-limit configuration
/// drawn from options.seed. With position_only, only the position is solved (the tip's
/// orientation is free).
/// @throws InvalidArgument on a seed of the wrong size, non-finite input, or a non-orthonormal rotation.
template <typename Scalar>
IkResult<Scalar> solve_ik(const Chain<Scalar>& chain,
                          const Eigen::Transform<Scalar, 3, Eigen::Isometry>& target,
                          const typename Chain<Scalar>::VectorX& seed, const IkOptions& opt = {}) {
  using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  constexpr int N = max_chain_dof;
  using MatrixMN = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, 6, N>;
  using MatrixNN = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, N, N>;
  using VectorN = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, N, 1>;
  using VectorM = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 6, 1>;
  using std::abs;
  const int n = chain.dof();
  detail::check_ik_input(chain, target, seed, opt);
  const VectorX lo = chain.lower(), hi = chain.upper();
  const int m = opt.position_only ? 3 : 6;
  const Scalar w = static_cast<Scalar>(opt.rotation_weight);
  detail::Rng rng(opt.seed);
  const auto start = std::chrono::steady_clock::now();
  IkResult<Scalar> best;
  best.q = seed.cwiseMax(lo).cwiseMin(hi);
  VectorX q = best.q;
  typename Chain<Scalar>::Jacobian J;
  MatrixMN Jw(m, n), Ja(m, n);
  MatrixNN H(n, n);
  VectorM e(m);
  VectorN dqn(n);
  VectorX dq(n), qn(n);
  const auto error = [&](const VectorX& x, typename Chain<Scalar>::Jacobian* jac, Scalar& pe, Scalar& re) {
    const auto T = chain.forward_unchecked(x, jac);
    const Eigen::Matrix<Scalar, 3, 1> ep = target.translation() - T.translation();
    e.template head<3>() = ep;
    pe = ep.norm();
    re = 0;
    if (!opt.position_only) {
      const Eigen::Matrix<Scalar, 3, 1> er =
          detail::rotation_error_vector<Scalar>(target.linear(), T.linear());
      e.template tail<3>() = w * er;
      re = er.norm();
    }
    return Scalar(0.5) * e.squaredNorm();
  };
  const auto record = [&](const VectorX& x, Scalar pe, Scalar re) {
    const Scalar cost = pe + w * re;
    if (cost < best.position_error + w * best.rotation_error)
      best.q = x, best.position_error = pe, best.rotation_error = re;
  };
  int total = 0;
  const auto converged = [&](Scalar pe, Scalar re) {
    return pe < Scalar(opt.position_tolerance) && re < Scalar(opt.rotation_tolerance);
  };
  // The answer: with @p at, the solution found there; else the best point seen.
  const auto finish = [&](IkStatus status, const VectorX* at = nullptr, Scalar pe = 0, Scalar re = 0) {
    if (at != nullptr) best.q = *at, best.position_error = pe, best.rotation_error = re;
    best.status = status;
    best.iterations = total;
    return best;
  };
  // The attempts and their restarts. Their exits share q, the error and the best point seen,
  // which keeps this one function of about 90 lines (the checks and the step are their own).
  for (int attempt = 0;; ++attempt) {
    best.restarts = attempt;
    Scalar pe = 0, re = 0;
    Scalar E = error(q, &J, pe, re);
    record(q, pe, re);
    for (int it = 0; it < opt.iterations_per_attempt; ++it) {
      if (converged(pe, re)) return finish(IkStatus::Converged, &q, pe, re);
      if (++total > opt.max_iterations) return finish(IkStatus::MaxIterations);
      Jw = J.topRows(m);
      if (!opt.position_only) Jw.bottomRows(3) *= w;
      Scalar lambda = E + Scalar(1e-6);
      bool improved = false;
      for (int tries = 0; tries < 6 && !improved; ++tries) {
        detail::damped_step(Jw, e, lambda, q, lo, hi, m, n, Ja, H, dqn, dq);
        qn = (q + dq).cwiseMax(lo).cwiseMin(hi);
        Scalar pn = 0, rn = 0;
        const Scalar En = error(qn, nullptr, pn, rn);
        if (En < E) {
          q = qn;
          improved = true;
        } else {
          lambda *= 8;
        }
      }
      if (!improved) break;  // stuck: restart
      E = error(q, &J, pe, re);
      record(q, pe, re);
    }
    if (converged(pe, re)) return finish(IkStatus::Converged, &q, pe, re);
    if (opt.time_budget_s > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > opt.time_budget_s) {
      return finish(IkStatus::TimeBudget);
    }
    if (total >= opt.max_iterations) return finish(IkStatus::MaxIterations);
    for (int i = 0; i < n; ++i) q[i] = lo[i] + static_cast<Scalar>(rng.uniform()) * (hi[i] - lo[i]);
  }
}

/// @brief Position-only IK: the tip's origin at @p target (root frame), its orientation free.
template <typename Scalar>
IkResult<Scalar> solve_ik_position(const Chain<Scalar>& chain, const Eigen::Matrix<Scalar, 3, 1>& target,
                                   const typename Chain<Scalar>::VectorX& seed, IkOptions opt = {}) {
  opt.position_only = true;
  Eigen::Transform<Scalar, 3, Eigen::Isometry> T = Eigen::Transform<Scalar, 3, Eigen::Isometry>::Identity();
  T.translation() = target;
  return solve_ik(chain, T, seed, opt);
}

// The compiled mode (detail/extern_template.hpp).
HIFES_EXTERN_TEMPLATE(IkResult<double> solve_ik<double>(const Chain<double>&,
                                                        const Eigen::Transform<double, 3, Eigen::Isometry>&,
                                                        const Chain<double>::VectorX&, const IkOptions&))

}  // namespace hifes
