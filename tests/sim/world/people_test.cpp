// People walk forth and back along their paths at constant speed, after their start delay.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "armap/sim/world/people.hpp"

namespace armap::sim {
namespace {

PersonSpec walker() {
  PersonSpec p;
  p.id = "w";
  p.speed_m_s = 2.0;
  p.start_delay_s = 1.0;
  p.path = {{0, 0}, {4, 0}, {4, 3}};  // 7 m: out in 3.5 s, back in 3.5 s
  return p;
}

TEST(PeopleModel, ForthAndBackAtConstantSpeed) {
  const PeopleModel people({walker()});
  auto at = [&](double t) { return people.state(0, t).xy; };
  EXPECT_EQ(at(0.0), Eigen::Vector2d(0, 0));  // waits at path[0]
  EXPECT_EQ(at(1.0), Eigen::Vector2d(0, 0));
  EXPECT_NEAR((at(2.0) - Eigen::Vector2d(2, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((at(3.5) - Eigen::Vector2d(4, 1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((at(4.5) - Eigen::Vector2d(4, 3)).norm(), 0.0, 1e-12);  // turnaround
  EXPECT_NEAR((at(5.5) - Eigen::Vector2d(4, 1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((at(7.0) - Eigen::Vector2d(2, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((at(8.0) - Eigen::Vector2d(0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((at(9.0) - Eigen::Vector2d(2, 0)).norm(), 0.0, 1e-12);  // second cycle
  EXPECT_NEAR(people.state(0, 2.0).heading_rad, 0.0, 1e-12);
  EXPECT_NEAR(people.state(0, 5.5).heading_rad, -std::numbers::pi / 2, 1e-12);
  // Speed is constant wherever it moves.
  for (double t = 1.0; t < 30.0; t += 0.013) {
    const double v = (at(t + 1e-4) - at(t)).norm() / 1e-4;
    const bool near_turn = std::abs(std::fmod(t - 1.0, 3.5)) < 2e-4 || std::abs(std::fmod(t - 1.0 - 2.0, 3.5)) < 2e-4;
    if (!near_turn) {
      EXPECT_NEAR(v, 2.0, 1e-6) << t;
    }
  }
}

TEST(PeopleModel, PieceFormulaIsTheState) {
  const PeopleModel people({walker()});
  for (double t = 0.0; t < 20.0; t += 0.0173) {
    const PersonMotionPiece pc = people.piece(0, t);
    EXPECT_GE(t, pc.t_begin_s);
    EXPECT_LE(t, pc.t_end_s);
    EXPECT_EQ(pc.at(t), people.state(0, t).xy);
  }
}

}  // namespace
}  // namespace armap::sim
