// People walking through the scene: vertical cylinders on forth-and-back paths.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "armap/sim/world/scene.hpp"

namespace armap::sim {

struct PersonState {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();  // centre of the cylinder, world frame
  double heading_rad = 0.0;                      // direction of walking
  double radius_m = 0.25;
  double height_m = 1.75;
};

// A stretch of time over which a person moves in a straight line at constant velocity:
// xy(t) = origin + velocity * (t - t_begin_s) for t in [t_begin_s, t_end_s). Positions are always
// computed with this formula, so they depend on t alone (bit for bit), whoever asks.
struct PersonMotionPiece {
  double t_begin_s = 0.0, t_end_s = 0.0;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  double heading_rad = 0.0;
  Eigen::Vector2d at(double t_s) const { return origin + velocity * (t_s - t_begin_s); }
};

class PeopleModel {
 public:
  explicit PeopleModel(const std::vector<PersonSpec>& people);
  std::size_t size() const { return specs_.size(); }
  const PersonSpec& spec(std::size_t i) const { return specs_[i]; }
  PersonState state(std::size_t i, double t_s) const;
  // The straight-line piece of person i's walk that contains t_s.
  PersonMotionPiece piece(std::size_t i, double t_s) const;

 private:
  std::vector<PersonSpec> specs_;
  std::vector<std::vector<double>> cumulative_length_;  // per person, along path
};

}  // namespace armap::sim
