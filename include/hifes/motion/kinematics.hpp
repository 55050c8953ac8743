// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief A small serial kinematic chain: revolute, prismatic and fixed joints with URDF origins
/// (xyz, fixed-axis rpy), axes and limits; forward kinematics and the geometric Jacobian.

#include <hifes/detail/extern_template.hpp>
#include <hifes/errors.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace hifes {

/// @brief How a joint moves: about its axis, along it, or not at all.
enum class JointType : std::uint8_t { Revolute, Prismatic, Fixed };

/// @brief One joint: parent -> child transform `origin * motion(q)`, as URDF.
template <typename Scalar>
struct Joint {
  /// @brief A 3-vector of the scalar type.
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  std::string name;                   ///< the joint's name (as in the URDF)
  JointType type = JointType::Fixed;  ///< Revolute, Prismatic or Fixed
  Vector3 xyz = Vector3::Zero();      ///< origin translation (m)
  Vector3 rpy = Vector3::Zero();      ///< origin fixed-axis roll, pitch, yaw (rad)
  /// If set, the origin rotation instead of rpy (exact where rpy is near gimbal lock).
  std::optional<Eigen::Quaternion<Scalar>> rotation;
  Vector3 axis = Vector3::UnitZ();  ///< in the joint (child) frame, unit
  Scalar lower = 0;                 ///< lower limit (rad or m); ignored for Fixed
  Scalar upper = 0;                 ///< upper limit (rad or m); ignored for Fixed
};

/// @brief URDF rpy (fixed axes X, then Y, then Z) as a rotation: Rz(yaw) Ry(pitch) Rx(roll).
template <typename Scalar>
[[nodiscard]] Eigen::Matrix<Scalar, 3, 3> rpy_to_matrix(const Eigen::Matrix<Scalar, 3, 1>& rpy) {
  using A = Eigen::AngleAxis<Scalar>;
  using V = Eigen::Matrix<Scalar, 3, 1>;
  return (A(rpy.z(), V::UnitZ()) * A(rpy.y(), V::UnitY()) * A(rpy.x(), V::UnitX())).toRotationMatrix();
}

/// @brief Most movable joints in one Chain: its work arrays live on the stack.
inline constexpr int max_chain_dof = 32;

/// @brief A serial chain from a root frame to a tip frame.
///
/// Invariant: every movable joint has a unit axis and lower <= upper; dof() counts the movable
/// joints (at most max_chain_dof), and joint vectors are in chain order.
template <typename Scalar>
class Chain {
 public:
  /// @brief A 3-vector of the scalar type.
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  /// @brief A 3 x 3 matrix of the scalar type.
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  /// @brief A rigid transform of the scalar type.
  using Isometry = Eigen::Transform<Scalar, 3, Eigen::Isometry>;
  /// @brief A vector of joint values (dof() of them).
  using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  /// @brief The 6 x dof() geometric Jacobian (linear rows first).
  using Jacobian = Eigen::Matrix<Scalar, 6, Eigen::Dynamic>;

  Chain() = default;
  /// @throws InvalidArgument on a zero axis, lower > upper, or a non-finite number.
  Chain(std::string root, std::string tip, std::vector<Joint<Scalar>> joints)
      : root_(std::move(root)), tip_(std::move(tip)), joints_(std::move(joints)) {
    for (auto& j : joints_) {
      HIFES_REQUIRE(j.xyz.allFinite() && j.rpy.allFinite() && j.axis.allFinite(),
                    "joint '" + j.name + "' has a non-finite number");
      origin_.push_back(Isometry::Identity());
      origin_.back().linear() =
          j.rotation ? j.rotation->normalized().toRotationMatrix() : rpy_to_matrix<Scalar>(j.rpy);
      origin_.back().translation() = j.xyz;
      if (j.type == JointType::Fixed) continue;
      HIFES_REQUIRE(j.axis.norm() > Scalar(1e-9), "joint '" + j.name + "' has a zero axis");
      HIFES_REQUIRE(std::isfinite(j.lower) && std::isfinite(j.upper) && j.lower <= j.upper,
                    "joint '" + j.name + "' needs finite limits with lower <= upper");
      j.axis.normalize();
      ++dof_;
    }
    HIFES_REQUIRE(dof_ <= max_chain_dof,
                  "a chain has at most " + std::to_string(max_chain_dof) + " movable joints");
  }

  /// @brief The number of moving joints.
  [[nodiscard]] int dof() const noexcept { return dof_; }
  /// @brief Every joint, fixed ones included, from the base.
  [[nodiscard]] const std::vector<Joint<Scalar>>& joints() const noexcept { return joints_; }
  /// @brief The link the chain starts from.
  [[nodiscard]] const std::string& root() const noexcept { return root_; }
  /// @brief The link at the chain's end.
  [[nodiscard]] const std::string& tip() const noexcept { return tip_; }
  /// @brief Lower and upper limits of the movable joints, in chain order.
  [[nodiscard]] VectorX lower() const { return limits(true); }
  /// @brief The upper limits of the moving joints.
  [[nodiscard]] VectorX upper() const { return limits(false); }
  /// @brief True when every entry of @p q is finite and inside its limits.
  [[nodiscard]] bool within_limits(const VectorX& q) const {
    if (q.size() != dof_ || !q.allFinite()) return false;
    return (q.array() >= lower().array()).all() && (q.array() <= upper().array()).all();
  }

  /// @brief The tip pose in the root frame, root_T_tip.
  /// @throws InvalidArgument if q.size() != dof() or q is not finite.
  [[nodiscard]] Isometry forward(const VectorX& q) const {
    check(q, "forward");
    return forward_unchecked(q, nullptr);
  }

  /// @brief The geometric Jacobian at the tip, in the root frame: rows 0-2 linear, 3-5 angular.
  [[nodiscard]] Jacobian jacobian(const VectorX& q) const {
    check(q, "jacobian");
    Jacobian J(6, dof_);
    forward_unchecked(q, &J);
    return J;
  }

  /// @brief Forward kinematics and Jacobian together (the IK inner loop), unchecked sizes.
  /// Defined below the class, not inline, so that a unit of the compiled mode (where
  /// `Chain<double>` is an `extern template`) does not instantiate it.
  Isometry forward_unchecked(const VectorX& q, Jacobian* J) const;

 private:
  void check(const VectorX& q, const char* where) const {
    if (q.size() != dof_) {
      detail::fail_precondition(
          where, "expected " + std::to_string(dof_) + " joint values, got " + std::to_string(q.size()));
    }
    if (!q.allFinite()) detail::fail_precondition(where, "joint values must be finite");
  }
  VectorX limits(bool lo) const {
    VectorX v(dof_);
    int k = 0;
    for (const auto& j : joints_)
      if (j.type != JointType::Fixed) v[k++] = lo ? j.lower : j.upper;
    return v;
  }
  std::string root_, tip_;
  std::vector<Joint<Scalar>> joints_;
  std::vector<Isometry> origin_;
  int dof_ = 0;
};

template <typename Scalar>
typename Chain<Scalar>::Isometry Chain<Scalar>::forward_unchecked(const VectorX& q, Jacobian* J) const {
  Isometry T = Isometry::Identity();
  int k = 0;
  // axes and origins of movable joints, in the root frame
  Eigen::Matrix<Scalar, 3, Eigen::Dynamic, 0, 3, max_chain_dof> axes(3, dof_), points(3, dof_);
  JointType types[max_chain_dof];
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const auto& j = joints_[i];
    T = T * origin_[i];
    if (j.type == JointType::Fixed) continue;
    const Vector3 a = T.linear() * j.axis;
    axes.col(k) = a;
    points.col(k) = T.translation();
    if (j.type == JointType::Revolute) {
      T.linear() = T.linear() * Eigen::AngleAxis<Scalar>(q[k], j.axis).toRotationMatrix();
    } else {
      T.translation() += a * q[k];
    }
    types[k] = j.type;
    ++k;
  }
  if (J != nullptr) {
    J->resize(6, dof_);
    for (int c = 0; c < dof_; ++c) {
      if (types[c] == JointType::Revolute) {
        J->template block<3, 1>(0, c) = axes.col(c).cross(T.translation() - points.col(c));
        J->template block<3, 1>(3, c) = axes.col(c);
      } else {
        J->template block<3, 1>(0, c) = axes.col(c);
        J->template block<3, 1>(3, c).setZero();
      }
    }
  }
  return T;
}

// The compiled mode (detail/extern_template.hpp).
HIFES_EXTERN_TEMPLATE(class Chain<double>)

}  // namespace hifes
