#include "core/localize/nelder_mead.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace camloc::localize {
namespace {

TEST(NelderMead, FindsTheMinimumOfRosenbrock) {
  int calls = 0;
  auto rosenbrock = [&](const Eigen::VectorXd& x) {
    ++calls;
    return 100 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1 - x[0], 2);
  };
  NelderMeadOptions o;
  o.max_evaluations = 2000;
  o.f_tolerance = 1e-12;
  o.x_tolerance = 1e-7;
  const auto r = MinimizeNelderMead(rosenbrock, Eigen::Vector2d(-1.2, 1.0), Eigen::Vector2d(0.5, 0.5), o);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.x[0], 1.0, 1e-4);
  EXPECT_NEAR(r.x[1], 1.0, 1e-4);
  EXPECT_LT(r.f, 1e-8);
  EXPECT_EQ(r.evaluations, calls);
  EXPECT_LE(r.evaluations, o.max_evaluations);
}

TEST(NelderMead, FindsTheCentreOfAScaledQuadraticIn6D) {
  Eigen::VectorXd centre(6), scale(6);
  centre << 0.3, -0.2, 0.1, 0.02, -0.03, 0.05;
  scale << 1, 2, 3, 100, 200, 300;
  auto f = [&](const Eigen::VectorXd& x) { return (x - centre).cwiseProduct(scale).squaredNorm(); };
  NelderMeadOptions o;
  o.max_evaluations = 5000;
  o.f_tolerance = 1e-14;
  o.x_tolerance = 1e-6;
  const auto r = MinimizeNelderMead(f, Eigen::VectorXd::Zero(6), Eigen::VectorXd::Constant(6, 0.1), o);
  EXPECT_TRUE(r.converged);
  EXPECT_LT((r.x - centre).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(NelderMead, RespectsTheEvaluationBudget) {
  int calls = 0;
  auto f = [&](const Eigen::VectorXd& x) {
    ++calls;
    return x.squaredNorm();
  };
  NelderMeadOptions o;
  o.max_evaluations = 25;
  o.f_tolerance = 0;
  o.x_tolerance = 0;
  const auto r = MinimizeNelderMead(f, Eigen::VectorXd::Constant(4, 3.0), Eigen::VectorXd::Constant(4, 1.0), o);
  EXPECT_EQ(calls, 25);
  EXPECT_EQ(r.evaluations, 25);
  EXPECT_FALSE(r.converged);
  // Never worse than the start.
  EXPECT_LE(r.f, 36.0);
}

TEST(NelderMead, MovesAwayFromNonFiniteValues) {
  // NaN outside the unit ball around (2, 2): the minimum at (2, 2) is inside.
  auto f = [](const Eigen::VectorXd& x) {
    const double d = (x - Eigen::Vector2d(2, 2)).norm();
    return d > 1.5 ? std::numeric_limits<double>::quiet_NaN() : d * d;
  };
  NelderMeadOptions o;
  o.max_evaluations = 1000;
  const auto r = MinimizeNelderMead(f, Eigen::Vector2d(1.5, 1.5), Eigen::Vector2d(1.0, -1.0), o);
  EXPECT_TRUE(std::isfinite(r.f));
  EXPECT_NEAR(r.x[0], 2.0, 1e-2);
  EXPECT_NEAR(r.x[1], 2.0, 1e-2);
}

TEST(NelderMead, CallbackSeesSortedSimplexAndCanStop) {
  auto f = [](const Eigen::VectorXd& x) { return x.squaredNorm(); };
  int seen = 0;
  double last_best = std::numeric_limits<double>::infinity();
  const auto r = MinimizeNelderMead(
      f, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d::Constant(0.5), {},
      [&](const NelderMeadState& s) {
        ++seen;
        EXPECT_EQ(s.vertices.cols(), 4);
        for (int i = 1; i < 4; ++i) EXPECT_LE(s.values[i - 1], s.values[i]);
        EXPECT_LE(s.values[0], last_best);  // the best never gets worse
        last_best = s.values[0];
        return seen < 5;
      });
  EXPECT_EQ(seen, 5);
  EXPECT_EQ(r.iterations, 5);
  EXPECT_TRUE(r.stopped);
  EXPECT_DOUBLE_EQ(r.f, last_best);
}

TEST(NelderMead, RejectsBadArguments) {
  auto f = [](const Eigen::VectorXd& x) { return x.squaredNorm(); };
  EXPECT_THROW(MinimizeNelderMead(f, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0)), CheckError);
  EXPECT_THROW(MinimizeNelderMead(f, Eigen::Vector2d(0, 0), Eigen::Vector3d(1, 1, 1)), CheckError);
  EXPECT_THROW(MinimizeNelderMead(f, Eigen::VectorXd(), Eigen::VectorXd()), CheckError);
  NelderMeadOptions bad;
  bad.max_evaluations = 0;
  EXPECT_FALSE(bad.Check().ok());
  EXPECT_THROW(MinimizeNelderMead(f, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1), bad), CheckError);
}

}  // namespace
}  // namespace camloc::localize
