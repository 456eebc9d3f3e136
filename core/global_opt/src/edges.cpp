#include "armap/global_opt/edges.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace armap::global_opt {

std::vector<OdometryEdge> odometry_edges(std::span<const submap::Submap> submaps, const OdometryEdgeParams& p) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0; };
  if (!non_negative(p.translation_sigma_per_m) || !positive(p.translation_sigma_min_m) ||
      !non_negative(p.rotation_sigma_per_m_rad) || !positive(p.rotation_sigma_min_rad)) {
    throw std::invalid_argument("OdometryEdgeParams: sigmas must be finite, the floors > 0 and the rates >= 0");
  }
  std::vector<OdometryEdge> edges;
  for (std::size_t i = 0; i < submaps.size(); ++i) {
    if (submaps[i].index != i) {
      throw std::invalid_argument("odometry_edges: submap at position " + std::to_string(i) + " has index " +
                                  std::to_string(submaps[i].index));
    }
    if (!pose_finite(submaps[i].T_map_submap)) {
      throw std::invalid_argument("odometry_edges: submap " + std::to_string(i) + " has a non-finite pose");
    }
    if (i == 0) continue;
    const submap::Submap& a = submaps[i - 1];
    const submap::Submap& b = submaps[i];
    const double walked = std::abs(b.path_m - a.path_m);
    const double st = std::max(p.translation_sigma_min_m, p.translation_sigma_per_m * walked);
    const double sr = std::max(p.rotation_sigma_min_rad, p.rotation_sigma_per_m_rad * walked);
    OdometryEdge e;
    e.from = i - 1;
    e.to = i;
    e.T_from_to = a.T_map_submap.inverse() * b.T_map_submap;
    e.information = Matrix6d::Zero();
    e.information.diagonal() << 1 / (sr * sr), 1 / (sr * sr), 1 / (sr * sr), 1 / (st * st), 1 / (st * st),
        1 / (st * st);
    edges.push_back(e);
  }
  return edges;
}

}  // namespace armap::global_opt
