// Gauss-Newton step with solution remapping (Zhang, Kaess & Singh, "On degeneracy of optimization-based
// state estimation problems", ICRA 2016): directions of the normal matrix whose eigenvalue is below a
// threshold are not updated, so the prior (the caller's initial pose) holds there.
//
// Scale: raw eigenvalues grow with the number of matches and mix units (rotation rows carry the
// lever arm, m/rad). The threshold is therefore applied to a normalised matrix
//   H_n = S H S / sum(w),  S = diag(1/L, 1/L, 1/L, 1, 1, 1),
// where L (m) is a lever arm (RegistrationParams::degeneracy_lever_arm_m, 1 m). H_n is the mean
// information per unit-weight match with rotation expressed as the displacement it causes at range L:
// a point-to-plane match adds n n^T (trace 1) to its translation block, a point-to-line match (I - d d^T)
// (trace 2). An eigenvalue of 0.05 means "constrained as much as 5 % of the matches could constrain it".
#pragma once

#include <Eigen/Core>

namespace armap::registration {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct RemappedStep {
  Vector6d delta = Vector6d::Zero();             // (rotation xyz rad, translation xyz m)
  Vector6d eigenvalues = Vector6d::Zero();       // of H_n, ascending
  Matrix6d eigenvectors = Matrix6d::Identity();  // columns, in the scaled coordinates of H_n
  int degenerate_directions = 0;                 // eigenvalues below the threshold
};

// Solves H delta = -g on the well-constrained subspace. H, g: sums over matches of w J^T J and w J^T r.
// weight_sum > 0, length_m > 0.
RemappedStep solve_remapped(const Matrix6d& H, const Vector6d& g, double weight_sum, double length_m,
                            double eigenvalue_threshold);

}  // namespace armap::registration
