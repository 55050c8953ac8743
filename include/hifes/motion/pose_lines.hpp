// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Batch kinematics over text, one line in and one line out (`hifes fk`, `hifes ik`):
/// joint vectors to poses and poses to joint vectors, for tools and comparisons with other
/// solvers. Blank lines are skipped; a bad line is a ParseError at its line and column.
///
/// - FK in: the chain's n joint angles (rad). Out: `px py pz qw qx qy qz` (m; unit quaternion
///   with qw >= 0), 12 decimals.
/// - IK in: `px py pz qw qx qy qz` (a unit quaternion, within 1e-6), or `px py pz` with
///   IkOptions::position_only. Out: `ok|fail q1 .. qn position_error rotation_error`, the
///   joints with 12 decimals, the errors as %.3e. The seed is zero.

#include <hifes/detail/extern_template.hpp>
#include <hifes/errors.hpp>
#include <hifes/input.hpp>
#include <hifes/motion/ik.hpp>
#include <hifes/motion/kinematics.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

namespace hifes {

/// @brief FK of every line of @p in (the chain's joints), a pose per line on @p out.
/// @throws ParseError at a line that is not dof() finite numbers, or has a joint outside its
///         limits; LimitError at a line over input_limits::kinematics.
HIFES_INLINE void fk_lines(std::istream& in, std::ostream& out, const Chain<double>& chain,
                           const std::string& source = "<stdin>")
#if HIFES_BODIES
{
  const auto n = static_cast<std::size_t>(chain.dof());
  for_each_number_line(in, source, n, std::to_string(n) + " joint angles in radians",
                       [&](const std::vector<double>& v, std::size_t no) {
                         const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(v.data(), chain.dof());
                         if (!chain.within_limits(q))
                           detail::fail_parse(source, no, 1, "expected joints inside their limits");
                         const auto T = chain.forward(q);
                         Eigen::Quaterniond qt(T.linear());
                         if (qt.w() < 0) qt.coeffs() *= -1;
                         char buf[256];
                         std::snprintf(buf, sizeof buf, "%.12f %.12f %.12f %.12f %.12f %.12f %.12f\n",
                                       T.translation().x(), T.translation().y(), T.translation().z(), qt.w(),
                                       qt.x(), qt.y(), qt.z());
                         out << buf;
                       });
}
#else
    ;
#endif

/// @brief IK of every line of @p in (a pose, or a position with IkOptions::position_only),
/// from the zero seed with @p opt; the answer per line on @p out.
/// @throws ParseError at a line of the wrong count, a non-finite number or a quaternion that
///         is not of unit norm; LimitError at a line over input_limits::kinematics.
HIFES_INLINE void ik_lines(std::istream& in, std::ostream& out, const Chain<double>& chain,
                           const IkOptions& opt = {}, const std::string& source = "<stdin>")
#if HIFES_BODIES
{
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(chain.dof());
  const char* what = opt.position_only ? "px py pz" : "px py pz qw qx qy qz";
  for_each_number_line(
      in, source, opt.position_only ? 3 : 7, what, [&](const std::vector<double>& v, std::size_t no) {
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
        if (!opt.position_only) {
          const Eigen::Quaterniond qt(v[3], v[4], v[5], v[6]);
          if (std::abs(qt.norm() - 1.0) > 1e-6) {
            detail::fail_parse(source, no, 1,
                               "expected a unit quaternion, found norm " + detail::format_number(qt.norm()));
          }
          T.linear() = qt.toRotationMatrix();
        }
        const auto r = solve_ik(chain, T, zero, opt);
        char buf[64];
        out << (r.ok() ? "ok" : "fail");
        for (int j = 0; j < chain.dof(); ++j) {
          std::snprintf(buf, sizeof buf, " %.12f", r.q[j]);
          out << buf;
        }
        std::snprintf(buf, sizeof buf, " %.3e %.3e\n", r.position_error, r.rotation_error);
        out << buf;
      });
}
#else
    ;
#endif

}  // namespace hifes
