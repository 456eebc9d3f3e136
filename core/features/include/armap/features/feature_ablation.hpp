// The configurations of the features ablation (paper fig. 8: with and without c2 and the eq. 4
// filters) plus the alternative readings of theta1/theta2 and alpha_p, each derived from one base
// parameter set, so tools and docs name them the same way.
#pragma once

#include <string>
#include <vector>

#include "armap/features/feature_params.hpp"

namespace armap::features {

struct NamedParams {
  std::string name;
  FeatureParams params;
};

// "c1", "c1+c2", "c1+filters", "c1+c2+filters" (the base), then the base with: theta1/theta2 read
// as printed (5.72 rad, 0.57 rad); the paper's alpha_p; and LOAM-style index neighbours (no gap
// rule) with theta read as degrees and as printed, which is where theta1 can matter.
std::vector<NamedParams> ablation_configurations(const FeatureParams& base);

}  // namespace armap::features
