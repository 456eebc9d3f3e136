// Drives the simulator's MTi-3 (sim/sensors) on a 100 Hz pulse train and keeps, per message, what
// the clock sees (pulse TST, SampleTimeFine) beside the sample's true TST.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "armap/sim/sensors/mti3_simulator.hpp"
#include "armap/sim/world/operator_trajectory.hpp"
#include "armap/sim/world/scene.hpp"

namespace armap::clock::test {

inline constexpr TstUs kOrigin = 1'778'578'200'000'000;  // 2026-05-12T09:30:00Z
inline constexpr TstUs kPulsePeriodUs = 10'000;

struct TrueAnswer {
  TstUs pulse_tst_us = 0;
  std::uint32_t sample_time_fine = 0;
  double sample_tst_us = 0;  // true instant of the sample, TST
  bool repeated = false;
  int slips_before = 0;  // repeats and skips up to and including this answer
};

struct Mti3Run {
  std::vector<TrueAnswer> answers;
  std::uint64_t repeats = 0, skips = 0;
};

// The office walk only drives the IMU's measurements; the clock behaviour depends on the config.
inline Mti3Run simulate_mti3(const sim::Mti3SimConfig& config, double duration_s, std::uint64_t seed) {
  const sim::Scene scene = sim::load_scene(sim::scene_path("office"));
  const sim::OperatorTrajectory trajectory(scene, seed, duration_s + 1.0);
  sim::Mti3Simulator imu(config, trajectory, seed);
  std::vector<TstUs> pulses;
  // The time server's pulses lie on its 100 Hz grid; the first comes 3 ms after trajectory t = 0.
  for (TstUs t = kOrigin + 3'000; t < kOrigin + static_cast<TstUs>(duration_s * 1e6); t += kPulsePeriodUs)
    pulses.push_back(t);
  imu.run(pulses, kOrigin, [](const sim::SerialChunk&) {});
  Mti3Run run;
  int slips = 0;
  for (std::size_t i = 0; i < imu.truth().size(); ++i) {
    const sim::Mti3MessageTruth& m = imu.truth()[i];
    if (i > 0 && m.sample_index != imu.truth()[i - 1].sample_index + 1) ++slips;
    run.answers.push_back(
        {m.pulse_tst_us, m.sample_time_fine, static_cast<double>(kOrigin) + m.sample_t_s * 1e6, m.repeated, slips});
  }
  run.repeats = imu.repeats();
  run.skips = imu.skips();
  return run;
}

}  // namespace armap::clock::test
