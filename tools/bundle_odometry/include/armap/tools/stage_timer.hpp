// Wall-clock time per odometry stage and per sweep, for the summaries of armap-odom and armap-map
// (the odometry itself never reads a clock: it tells a StageObserver when a stage ends).
#pragma once

#include <array>
#include <chrono>
#include <vector>

#include "armap/odometry/lidar_odometry.hpp"

namespace armap::tools {

class StageTimer final : public odometry::StageObserver {
 public:
  void begin_sweep();
  void stage_done(odometry::Stage stage) override;
  void end_sweep();

  // Per-sweep totals (ms) and the summed time per stage (ms).
  const std::vector<double>& sweep_ms() const { return sweep_ms_; }
  const std::array<double, 4>& stage_total_ms() const { return stage_total_ms_; }
  static double percentile(std::vector<double> values, double p);

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point sweep_start_, last_;
  std::array<double, 4> stage_total_ms_{};
  std::vector<double> sweep_ms_;
};

}  // namespace armap::tools
