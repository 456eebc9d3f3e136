// People walking through the scene: vertical cylinders on forth-and-back paths.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "armap/sim/scene.hpp"

namespace armap::sim {

struct PersonState {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();  // centre of the cylinder, world frame
  double heading_rad = 0.0;                      // direction of walking
  double radius_m = 0.25;
  double height_m = 1.75;
};

class PeopleModel {
 public:
  explicit PeopleModel(const std::vector<PersonSpec>& people);
  std::size_t size() const { return specs_.size(); }
  const PersonSpec& spec(std::size_t i) const { return specs_[i]; }
  PersonState state(std::size_t i, double t_s) const;

 private:
  std::vector<PersonSpec> specs_;
  std::vector<std::vector<double>> cumulative_length_;  // per person, along path
};

}  // namespace armap::sim
