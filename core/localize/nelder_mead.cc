#include "core/localize/nelder_mead.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

namespace camloc::localize {

Status NelderMeadOptions::Check() const {
  if (max_evaluations < 1)
    return Status::Error("nelder-mead: max_evaluations must be >= 1, got " + std::to_string(max_evaluations));
  if (max_iterations < 0)
    return Status::Error("nelder-mead: max_iterations must be >= 0, got " + std::to_string(max_iterations));
  if (!(f_tolerance >= 0) || !std::isfinite(f_tolerance))
    return Status::Error("nelder-mead: f_tolerance must be finite and >= 0");
  if (!(x_tolerance >= 0) || !std::isfinite(x_tolerance))
    return Status::Error("nelder-mead: x_tolerance must be finite and >= 0");
  return Status::Ok();
}

NelderMeadResult MinimizeNelderMead(const Objective& f, const Eigen::VectorXd& x0,
                                    const Eigen::VectorXd& step, const NelderMeadOptions& options,
                                    const NelderMeadCallback& callback, Progress* progress) {
  const Status st = options.Check();
  CAMLOC_CHECK(st.ok(), st.message());
  const int n = static_cast<int>(x0.size());
  CAMLOC_CHECK(n > 0, "nelder-mead needs at least one variable");
  CAMLOC_CHECK(step.size() == n, "step has ", step.size(), " entries, x0 has ", n);
  CAMLOC_CHECK(x0.allFinite(), "x0 must be finite");
  for (int i = 0; i < n; ++i) CAMLOC_CHECK(std::isfinite(step[i]) && step[i] != 0, "step[", i, "] must be finite and non-zero");

  constexpr double kInf = std::numeric_limits<double>::infinity();
  NelderMeadState s;
  NelderMeadResult result;
  auto eval = [&](const Eigen::VectorXd& x) {
    ++s.evaluations;
    const double v = f(x);
    return std::isfinite(v) ? v : kInf;
  };
  auto budget_left = [&]() { return s.evaluations < options.max_evaluations; };

  s.vertices.resize(n, n + 1);
  s.values.resize(n + 1);
  s.vertices.col(0) = x0;
  s.values[0] = eval(x0);
  int filled = 1;
  for (int i = 0; i < n && budget_left(); ++i, ++filled) {
    Eigen::VectorXd x = x0;
    x[i] += step[i];
    s.vertices.col(i + 1) = x;
    s.values[i + 1] = eval(x);
  }
  auto best_so_far = [&](int count) {
    int b = 0;
    for (int i = 1; i < count; ++i)
      if (s.values[i] < s.values[b]) b = i;
    result.x = s.vertices.col(b);
    result.f = s.values[b];
  };
  if (filled < n + 1) {  // the budget ran out while building the simplex
    best_so_far(filled);
    result.evaluations = s.evaluations;
    return result;
  }

  auto sort_simplex = [&]() {
    std::vector<int> order(n + 1);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return s.values[a] < s.values[b]; });
    Eigen::MatrixXd v(n, n + 1);
    Eigen::VectorXd fv(n + 1);
    for (int i = 0; i <= n; ++i) {
      v.col(i) = s.vertices.col(order[i]);
      fv[i] = s.values[order[i]];
    }
    s.vertices = std::move(v);
    s.values = std::move(fv);
  };
  auto converged = [&]() {
    if (!std::isfinite(s.values[n]) || s.values[n] - s.values[0] > options.f_tolerance) return false;
    for (int i = 1; i <= n; ++i)
      if ((s.vertices.col(i) - s.vertices.col(0)).cwiseAbs().maxCoeff() > options.x_tolerance) return false;
    return true;
  };

  sort_simplex();
  while (true) {
    if (converged()) {
      result.converged = true;
      break;
    }
    if (!budget_left()) break;
    if (options.max_iterations > 0 && s.iteration >= options.max_iterations) break;
    if (progress && progress->Cancelled()) {
      result.stopped = true;
      break;
    }
    const Eigen::VectorXd centroid = s.vertices.leftCols(n).rowwise().mean();
    const Eigen::VectorXd worst = s.vertices.col(n);
    const Eigen::VectorXd xr = centroid + (centroid - worst);
    const double fr = eval(xr);
    bool shrink = false;
    if (fr < s.values[0]) {
      Eigen::VectorXd xe = centroid + 2.0 * (centroid - worst);
      const double fe = budget_left() ? eval(xe) : kInf;
      if (fe < fr) {
        s.vertices.col(n) = xe;
        s.values[n] = fe;
      } else {
        s.vertices.col(n) = xr;
        s.values[n] = fr;
      }
    } else if (fr < s.values[n - 1]) {
      s.vertices.col(n) = xr;
      s.values[n] = fr;
    } else if (fr < s.values[n]) {  // outside contraction
      const Eigen::VectorXd xc = centroid + 0.5 * (xr - centroid);
      const double fc = budget_left() ? eval(xc) : kInf;
      if (fc <= fr) {
        s.vertices.col(n) = xc;
        s.values[n] = fc;
      } else {
        s.vertices.col(n) = xr;  // keep the reflection when the budget or contraction fails
        s.values[n] = fr;
        shrink = budget_left();
      }
    } else {  // inside contraction
      const Eigen::VectorXd xc = centroid + 0.5 * (worst - centroid);
      const double fc = budget_left() ? eval(xc) : kInf;
      if (fc < s.values[n]) {
        s.vertices.col(n) = xc;
        s.values[n] = fc;
      } else {
        shrink = budget_left();
      }
    }
    if (shrink) {
      for (int i = 1; i <= n && budget_left(); ++i) {
        s.vertices.col(i) = s.vertices.col(0) + 0.5 * (s.vertices.col(i) - s.vertices.col(0));
        s.values[i] = eval(s.vertices.col(i));
      }
    }
    sort_simplex();
    ++s.iteration;
    if (progress) progress->Report(s.evaluations, options.max_evaluations, "nelder-mead");
    if (callback && !callback(s)) {
      result.stopped = true;
      break;
    }
  }
  result.x = s.vertices.col(0);
  result.f = s.values[0];
  result.iterations = s.iteration;
  result.evaluations = s.evaluations;
  return result;
}

}  // namespace camloc::localize
