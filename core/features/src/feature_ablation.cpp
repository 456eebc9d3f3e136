#include "armap/features/feature_ablation.hpp"

#include <numbers>

namespace armap::features {

std::vector<NamedParams> ablation_configurations(const FeatureParams& base) {
  std::vector<NamedParams> out;
  const auto add = [&](const char* name, auto&& change) {
    FeatureParams p = base;
    change(p);
    out.push_back({name, p});
  };
  add("c1", [](FeatureParams& p) { p.use_curve_angle = p.use_filters = false; });
  add("c1+c2", [](FeatureParams& p) { p.use_filters = false; });
  add("c1+filters", [](FeatureParams& p) { p.use_curve_angle = false; });
  add("c1+c2+filters", [](FeatureParams&) {});
  add("c1+c2+filters, theta as printed (rad)", [](FeatureParams& p) {
    p.theta1_rad = kPaperTheta1AsPrinted;
    p.theta2_rad = kPaperTheta2AsPrinted;
  });
  add("c1+c2+filters, paper alpha_p 0.0002", [](FeatureParams& p) { p.alpha_planar = kPaperAlphaPlanar; });
  // Without the gap rule the neighbours are the adjacent indices, as in LOAM; theta1 and theta2
  // are then the only guards against returns far apart in angle.
  add("index neighbours, c1+c2+filters", [](FeatureParams& p) { p.max_neighbour_gap_rad = std::numbers::pi; });
  add("index neighbours, c1+c2+filters, theta as printed", [](FeatureParams& p) {
    p.max_neighbour_gap_rad = std::numbers::pi;
    p.theta1_rad = kPaperTheta1AsPrinted;
    p.theta2_rad = kPaperTheta2AsPrinted;
  });
  add("index neighbours, c1", [](FeatureParams& p) {
    p.max_neighbour_gap_rad = std::numbers::pi;
    p.use_curve_angle = p.use_filters = false;
  });
  return out;
}

}  // namespace armap::features
