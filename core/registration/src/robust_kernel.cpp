#include "armap/registration/robust_kernel.hpp"

namespace armap::registration {

double robust_weight(RobustKernel kernel, double abs_residual_m, double scale_m) {
  switch (kernel) {
    case RobustKernel::kHuber:
      return abs_residual_m <= scale_m ? 1.0 : scale_m / abs_residual_m;
    case RobustKernel::kCauchy: {
      const double u = abs_residual_m / scale_m;
      return 1.0 / (1.0 + u * u);
    }
  }
  return 1.0;
}

}  // namespace armap::registration
