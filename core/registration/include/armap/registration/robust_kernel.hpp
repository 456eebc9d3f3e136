// Robust kernels for iteratively reweighted least squares: weight w(r) = rho'(r^2) applied to each
// residual's row of J^T W J. Both kernels are offered because the choice was measured (README).
#pragma once

namespace armap::registration {

enum class RobustKernel {
  kHuber,   // quadratic within scale, linear beyond: w = min(1, scale / |r|)
  kCauchy,  // w = 1 / (1 + (r / scale)^2): far outliers get almost no weight
};

// Weight of a residual of magnitude abs_residual_m for the kernel at the given scale (> 0).
double robust_weight(RobustKernel kernel, double abs_residual_m, double scale_m);

}  // namespace armap::registration
