// SPDX-License-Identifier: BSD-3-Clause
#include "helpers.hpp"

#include <hifes/detail/random.hpp>
#include <hifes/motion/aero.hpp>
#include <hifes/motion/kinematics.hpp>

using Catch::Matchers::WithinAbs;

namespace {
template <typename M1, typename M2>
double max_abs(const M1& a, const M2& b) {
  return static_cast<double>((a - b).cwiseAbs().maxCoeff());
}
}  // namespace

template class hifes::Chain<float>;
template class hifes::Chain<double>;

TEST_CASE("Aero right hand at the zero pose is the sum of the URDF offsets", "[kinematics]") {
  const auto c = hifes::aero_arm(hifes::Arm::Right);
  REQUIRE(c.dof() == 8);
  CHECK(c.root() == "body_link");
  CHECK(c.tip() == "r_hand_link");
  const auto T = c.forward(Eigen::VectorXd::Zero(8));
  // x: -0.01815 + 0.035 - 0.035; y: -0.1342 - 0.059778 + 0.010; z: 0.3049 + 0.028046 - 0.127 - 0.1625 - 0.070
  // - 0.1955 - 0.04
  CHECK(max_abs(T.translation(), Eigen::Vector3d(-0.01815, -0.183978, -0.262054)) < 1e-12);
  CHECK(max_abs(T.linear(), Eigen::Matrix3d::Identity()) < 1e-12);
  const auto l = hifes::aero_arm(hifes::Arm::Left).forward(Eigen::VectorXd::Zero(8));
  CHECK(max_abs(l.translation(), Eigen::Vector3d(-0.01815, 0.18398, -0.262054)) < 1e-12);
}

TEST_CASE("Aero grasp frame and a bent elbow, computed by hand", "[kinematics]") {
  const auto g = hifes::aero_arm(hifes::Arm::Right, hifes::Tip::Grasp).forward(Eigen::VectorXd::Zero(8));
  // grasp offset (0, 0.03, -0.08) in the hand frame, then rpy (0, 1.5708, 0)
  CHECK(max_abs(g.translation(), Eigen::Vector3d(-0.01815, -0.153978, -0.342054)) < 1e-12);
  CHECK_THAT(g.linear()(0, 2), WithinAbs(std::sin(1.5708), 1e-12));
  CHECK_THAT(g.linear()(2, 0), WithinAbs(-std::sin(1.5708), 1e-12));
  // Elbow at -pi/2 about y: the forearm offsets (-0.035, 0, -0.3055) below the elbow turn into
  // (0.3055, 0, -0.035); the elbow sits at (0.01685, -0.183978, 0.043446).
  Eigen::VectorXd q = Eigen::VectorXd::Zero(8);
  q[3] = -M_PI / 2;
  const auto T = hifes::aero_arm(hifes::Arm::Right).forward(q);
  CHECK(max_abs(T.translation(), Eigen::Vector3d(0.32235, -0.183978, 0.008446)) < 1e-12);
  // The shoulder pitch axis is tilted 10 degrees: pitching the straight arm moves it sideways.
  Eigen::VectorXd p = Eigen::VectorXd::Zero(8);
  p[0] = -0.5;
  const auto P = hifes::aero_arm(hifes::Arm::Right).forward(p);
  CHECK(std::abs(P.translation().y() - (-0.183978)) > 1e-3);
}

TEST_CASE("a chain built from code: a planar two-link arm and a slider", "[kinematics]") {
  std::vector<hifes::Joint<double>> js(3);
  const auto joint = [](const char* n, hifes::JointType t, Eigen::Vector3d xyz, Eigen::Vector3d axis,
                        double lo, double hi) {
    hifes::Joint<double> j;
    j.name = n, j.type = t, j.xyz = xyz, j.axis = axis, j.lower = lo, j.upper = hi;
    return j;
  };
  js[0] = joint("j1", hifes::JointType::Revolute, {0, 0, 0}, {0, 0, 1}, -3, 3);
  js[1] = joint("j2", hifes::JointType::Revolute, {1, 0, 0}, {0, 0, 2}, -3, 3);  // axis normalised
  js[2] = joint("tool", hifes::JointType::Fixed, {0.5, 0, 0}, {0, 0, 1}, 0, 0);
  const hifes::Chain<double> c("base", "tool", js);
  const auto T = c.forward(Eigen::Vector2d(M_PI / 2, -M_PI / 2));
  CHECK(max_abs(T.translation(), Eigen::Vector3d(0.5, 1.0, 0)) < 1e-12);
  std::vector<hifes::Joint<double>> slide(1);
  slide[0] = joint("s", hifes::JointType::Prismatic, {0, 0, 1}, {1, 0, 0}, 0, 1);
  const hifes::Chain<double> p("base", "s", slide);
  CHECK(max_abs(p.forward(Eigen::VectorXd::Constant(1, 0.25)).translation(), Eigen::Vector3d(0.25, 0, 1)) <
        1e-15);
  Eigen::Matrix<double, 6, 1> col;
  col << 1, 0, 0, 0, 0, 0;
  CHECK(max_abs(p.jacobian(Eigen::VectorXd::Constant(1, 0.25)).col(0), col) < 1e-15);
}

TEMPLATE_TEST_CASE("the geometric Jacobian matches finite differences", "[kinematics]", float, double) {
  using S = TestType;
  using VX = Eigen::Matrix<S, Eigen::Dynamic, 1>;
  const auto c = hifes::aero_arm<S>(hifes::Arm::Left, hifes::Tip::Grasp);
  hifes::detail::Rng rng(7);
  const bool is_float = std::is_same<S, float>::value;
  const S h = is_float ? S(1e-2) : S(1e-6);
  const double tol = is_float ? 5e-3 : 1e-7;
  for (int trial = 0; trial < 100; ++trial) {
    VX q(8);
    for (int j = 0; j < 8; ++j) q[j] = static_cast<S>(rng.uniform(c.lower()[j], c.upper()[j]));
    const auto J = c.jacobian(q);
    const auto T = c.forward(q);
    for (int j = 0; j < 8; ++j) {
      VX qp = q, qm = q;
      qp[j] += h, qm[j] -= h;
      const auto Tp = c.forward(qp), Tm = c.forward(qm);
      const Eigen::Matrix<S, 3, 1> dp = (Tp.translation() - Tm.translation()) / (2 * h);
      const Eigen::Matrix<S, 3, 3> dR = (Tp.linear() - Tm.linear()) / (2 * h);
      const Eigen::Matrix<S, 3, 3> W = dR * T.linear().transpose();  // skew(omega)
      const Eigen::Matrix<S, 3, 1> w(W(2, 1), W(0, 2), W(1, 0));
      CHECK(max_abs(J.col(j).template head<3>(), dp) < tol);
      CHECK(max_abs(J.col(j).template tail<3>(), w) < tol);
    }
  }
}

TEST_CASE("kinematics rejects bad input clearly", "[kinematics][errors]") {
  const auto c = hifes::aero_arm(hifes::Arm::Right);
  CHECK_THROWS_AS(c.forward(Eigen::VectorXd::Zero(7)), hifes::InvalidArgument);
  CHECK_THROWS_AS(c.forward(Eigen::VectorXd::Constant(8, std::nan(""))), hifes::InvalidArgument);
  CHECK_THROWS_AS(c.jacobian(Eigen::VectorXd::Zero(9)), hifes::InvalidArgument);
  std::vector<hifes::Joint<double>> bad(1);
  bad[0].name = "j";
  bad[0].type = hifes::JointType::Revolute;
  bad[0].axis = {0, 0, 0};
  bad[0].lower = -1;
  bad[0].upper = 1;
  CHECK_THROWS_AS(hifes::Chain<double>("a", "b", bad), hifes::InvalidArgument);
  bad[0].axis = {0, 0, 1};
  bad[0].lower = 2;
  CHECK_THROWS_AS(hifes::Chain<double>("a", "b", bad), hifes::InvalidArgument);
}
