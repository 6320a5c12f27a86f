// Derivative-free minimisation by the Nelder–Mead simplex method (Nelder & Mead, 1965),
// with the standard coefficients (reflection 1, expansion 2, contraction 1/2, shrink 1/2)
// and the acceptance rules of Lagarias et al. (SIAM J. Optim. 9(1), 1998). Generic: the
// NMI localizer and the camera–LiDAR extrinsic refinement use it.
#pragma once

#include <Eigen/Core>
#include <functional>

#include "core/base/progress.h"
#include "core/base/status.h"

namespace camloc::localize {

struct NelderMeadOptions {
  int max_evaluations = 400;  // function evaluations, >= 1
  int max_iterations = 0;     // simplex updates; 0 = no limit besides max_evaluations
  // Converged when the spread of the function values over the simplex is <= f_tolerance
  // and every vertex lies within x_tolerance (per coordinate, the units of x) of the best.
  double f_tolerance = 1e-6;
  double x_tolerance = 1e-4;

  Status Check() const;
};

struct NelderMeadState {
  int iteration = 0;     // simplex updates done
  int evaluations = 0;
  // The simplex, best first: column i is vertex i (n x (n+1)), values[i] its f.
  Eigen::MatrixXd vertices;
  Eigen::VectorXd values;
};

struct NelderMeadResult {
  Eigen::VectorXd x;     // best point found
  double f = 0;          // f(x)
  int iterations = 0;
  int evaluations = 0;
  bool converged = false;   // tolerances met (else a limit was hit or it was stopped)
  bool stopped = false;     // the callback or the progress asked to stop
};

using Objective = std::function<double(const Eigen::VectorXd& x)>;
// Called after every simplex update; return false to stop.
using NelderMeadCallback = std::function<bool(const NelderMeadState& state)>;

// Minimises f from x0. The initial simplex is x0 and x0 + step[i] * e_i. A non-finite f
// counts as +infinity (the simplex moves away from it). Preconditions: x0 non-empty and
// finite, step of x0's size with every entry non-zero and finite, options.Check().
NelderMeadResult MinimizeNelderMead(const Objective& f, const Eigen::VectorXd& x0,
                                    const Eigen::VectorXd& step, const NelderMeadOptions& options = {},
                                    const NelderMeadCallback& callback = {},
                                    Progress* progress = nullptr);

}  // namespace camloc::localize
