#include "armap/registration/degeneracy.hpp"

#include <Eigen/Eigenvalues>

namespace armap::registration {

RemappedStep solve_remapped(const Matrix6d& H, const Vector6d& g, double weight_sum, double length_m,
                            double eigenvalue_threshold) {
  RemappedStep out;
  if (!(weight_sum > 0.0) || !(length_m > 0.0) || !H.allFinite() || !g.allFinite()) {
    out.degenerate_directions = 6;
    return out;
  }
  Vector6d s;
  s << 1.0 / length_m, 1.0 / length_m, 1.0 / length_m, 1.0, 1.0, 1.0;
  const Matrix6d Hn = s.asDiagonal() * H * s.asDiagonal() / weight_sum;
  const Vector6d gn = s.cwiseProduct(g) / weight_sum;
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(Hn);
  out.eigenvalues = eig.eigenvalues();
  out.eigenvectors = eig.eigenvectors();
  // Pseudo-inverse over the kept eigenvectors: identical to Zhang's V_f^-1 V_u projection of the full
  // solution, since V is orthogonal for a symmetric matrix.
  Vector6d step_scaled = Vector6d::Zero();
  for (int i = 0; i < 6; ++i) {
    const double lambda = out.eigenvalues(i);
    if (!(lambda >= eigenvalue_threshold) || !(lambda > 0.0)) {
      ++out.degenerate_directions;
      continue;
    }
    const auto v = out.eigenvectors.col(i);
    step_scaled -= v * (v.dot(gn) / lambda);
  }
  out.delta = s.cwiseProduct(step_scaled);
  return out;
}

}  // namespace armap::registration
