#include "armap/sim/world/people.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace armap::sim {

PeopleModel::PeopleModel(const std::vector<PersonSpec>& people) : specs_(people) {
  for (const auto& p : specs_) {
    if (p.path.size() < 2 || !(p.speed_m_s > 0.0))
      throw std::invalid_argument("person '" + p.id + "' needs a path of >= 2 points and a positive speed");
    std::vector<double> cum{0.0};
    for (std::size_t k = 1; k < p.path.size(); ++k) cum.push_back(cum.back() + (p.path[k] - p.path[k - 1]).norm());
    if (!(cum.back() > 0.0)) throw std::invalid_argument("person '" + p.id + "' has a path of zero length");
    cumulative_length_.push_back(std::move(cum));
  }
}

PersonMotionPiece PeopleModel::piece(std::size_t i, double t_s) const {
  const PersonSpec& p = specs_[i];
  const std::vector<double>& cum = cumulative_length_[i];
  const double length = cum.back();
  PersonMotionPiece piece;
  const Eigen::Vector2d first_dir = p.path[1] - p.path[0];
  if (t_s < p.start_delay_s) {
    piece.t_begin_s = -std::numeric_limits<double>::max();  // velocity is zero: at() stays finite
    piece.t_end_s = p.start_delay_s;
    piece.origin = p.path[0];
    piece.heading_rad = std::atan2(first_dir.y(), first_dir.x());
    return piece;
  }
  // Forth and back: one cycle is the path out and back.
  const double period_s = 2.0 * length / p.speed_m_s;
  const double cycle = std::floor((t_s - p.start_delay_s) / period_s);
  const double cycle_start_s = p.start_delay_s + cycle * period_s;
  double d = (t_s - cycle_start_s) * p.speed_m_s;  // distance walked in this cycle
  d = std::clamp(d, 0.0, 2.0 * length);
  const bool outbound = d < length;
  const double along = outbound ? d : 2.0 * length - d;
  // Segment k holds cum[k] <= along < cum[k+1] (outbound) or cum[k] < along <= cum[k+1] (back).
  std::size_t k;
  if (outbound) {
    k = static_cast<std::size_t>(std::upper_bound(cum.begin(), cum.end(), along) - cum.begin()) - 1;
  } else {
    k = static_cast<std::size_t>(std::lower_bound(cum.begin(), cum.end(), along) - cum.begin());
    k = k == 0 ? 0 : k - 1;
  }
  k = std::min(k, cum.size() - 2);
  const Eigen::Vector2d a = p.path[k], b = p.path[k + 1];
  const Eigen::Vector2d dir = (b - a) / (cum[k + 1] - cum[k]);
  if (outbound) {
    piece.origin = a;
    piece.velocity = p.speed_m_s * dir;
    piece.t_begin_s = cycle_start_s + cum[k] / p.speed_m_s;
    piece.t_end_s = cycle_start_s + cum[k + 1] / p.speed_m_s;
  } else {
    piece.origin = b;
    piece.velocity = -p.speed_m_s * dir;
    piece.t_begin_s = cycle_start_s + (2.0 * length - cum[k + 1]) / p.speed_m_s;
    piece.t_end_s = cycle_start_s + (2.0 * length - cum[k]) / p.speed_m_s;
  }
  piece.heading_rad = std::atan2(piece.velocity.y(), piece.velocity.x());
  return piece;
}

PersonState PeopleModel::state(std::size_t i, double t_s) const {
  const PersonMotionPiece pc = piece(i, t_s);
  PersonState s;
  s.xy = pc.at(t_s);
  s.heading_rad = pc.heading_rad;
  s.radius_m = specs_[i].radius_m;
  s.height_m = specs_[i].height_m;
  return s;
}

}  // namespace armap::sim
