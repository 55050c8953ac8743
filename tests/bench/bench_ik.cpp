// SPDX-License-Identifier: BSD-3-Clause
// IK on 10,000 reachable Aero targets (FK of uniform random in-limit configurations, fixed seed),
// solved from the zero seed: success rate and median, mean and p99 time; and, where KDL is
// installed, KDL's ChainIkSolverPos_LMA and ChainIkSolverPos_NR_JL on the same targets.
// A plain program (not Google Benchmark): it reports distributions, not a mean loop time.
#include <hifes/detail/random.hpp>
#include <hifes/motion/aero.hpp>
#include <hifes/motion/ik.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <vector>

#ifdef HIFES_HAVE_KDL
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>

#include "../kdl/kdl_bridge.hpp"
#endif

namespace {

struct Stats {
  const char* name;
  int ok = 0, n = 0;
  std::vector<double> us;
  void print(double base_mean) const {
    std::vector<double> s = us;
    std::sort(s.begin(), s.end());
    double mean = 0;
    for (double x : s) mean += x;
    mean /= static_cast<double>(s.size());
    std::printf("%-28s success %6.2f %%  median %8.1f us  mean %8.1f us  p99 %8.1f us  mean/hifes %5.1fx\n",
                name, 100.0 * ok / n, s[s.size() / 2], mean, s[s.size() * 99 / 100],
                base_mean > 0 ? mean / base_mean : 1.0);
  }
  double mean() const {
    double m = 0;
    for (double x : us) m += x;
    return m / static_cast<double>(us.size());
  }
};

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 10000;
  const auto chain = hifes::aero_arm(hifes::Arm::Right, hifes::Tip::Grasp);
  hifes::detail::Rng rng(42);
  std::vector<Eigen::VectorXd> qs;
  std::vector<Eigen::Isometry3d> targets;
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd q(8);
    for (int j = 0; j < 8; ++j) q[j] = static_cast<double>(rng.uniform(chain.lower()[j], chain.upper()[j]));
    qs.push_back(q);
    targets.push_back(chain.forward(q));
  }
  const auto check = [&](const Eigen::VectorXd& q, const Eigen::Isometry3d& t) {
    if (!chain.within_limits(q)) return false;
    const auto T = chain.forward(q);
    return (T.translation() - t.translation()).norm() < 1e-5 &&
           Eigen::AngleAxisd(Eigen::Matrix3d(t.linear() * T.linear().transpose())).angle() < 1e-4;
  };
  const auto timed = [&](Stats& st, const std::function<Eigen::VectorXd(const Eigen::Isometry3d&)>& solve) {
    for (const auto& t : targets) {
      const auto t0 = std::chrono::steady_clock::now();
      const Eigen::VectorXd q = solve(t);
      st.us.push_back(
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      ++st.n;
      st.ok += check(q, t);
    }
  };
  Stats ours{"hifes solve_ik (LM, limits)"};
  timed(ours,
        [&](const Eigen::Isometry3d& t) { return hifes::solve_ik(chain, t, Eigen::VectorXd::Zero(8)).q; });
  std::printf("Aero right arm, grasp frame, %d targets from the zero seed\n", n);
  ours.print(0);
#ifdef HIFES_HAVE_KDL
  const KDL::Chain k = to_kdl(chain);
  KDL::JntArray lo(8), hi(8), zero(8), out(8);
  for (unsigned j = 0; j < 8; ++j) lo(j) = chain.lower()[j], hi(j) = chain.upper()[j];
  const auto frame = [](const Eigen::Isometry3d& t) {
    KDL::Rotation R;
    for (int r = 0; r < 3; ++r)
      for (int s = 0; s < 3; ++s) R(r, s) = t.linear()(r, s);
    return KDL::Frame(R, KDL::Vector(t.translation().x(), t.translation().y(), t.translation().z()));
  };
  const auto to_eigen = [](const KDL::JntArray& a) {
    Eigen::VectorXd q(8);
    for (unsigned j = 0; j < 8; ++j) q[j] = a(j);
    return q;
  };
  {
    KDL::ChainIkSolverPos_LMA lma(k, 1e-5, 500, 1e-15);
    Stats st{"KDL ChainIkSolverPos_LMA"};
    timed(st, [&](const Eigen::Isometry3d& t) {
      lma.CartToJnt(zero, frame(t), out);
      return to_eigen(out);  // LMA ignores limits: out-of-limit answers count as failures
    });
    st.print(ours.mean());
  }
  {
    KDL::ChainFkSolverPos_recursive fk(k);
    KDL::ChainIkSolverVel_pinv vel(k);
    KDL::ChainIkSolverPos_NR_JL nr(k, lo, hi, fk, vel, 500, 1e-6);
    Stats st{"KDL ChainIkSolverPos_NR_JL"};
    timed(st, [&](const Eigen::Isometry3d& t) {
      nr.CartToJnt(zero, frame(t), out);
      return to_eigen(out);
    });
    st.print(ours.mean());
  }
#else
  std::printf("(KDL not found: no comparison)\n");
#endif
  return 0;
}
