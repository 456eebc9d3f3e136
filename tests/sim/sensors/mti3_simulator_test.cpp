// Mti3Simulator: the byte stream frames into MTData2 messages whose values are the truth within
// the noise; repeats, skips, garbage and corrupt messages are what the simulator says they are.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include <Eigen/Geometry>

#include "armap/sim/sensors/mti3_simulator.hpp"
#include "armap/sim/sensors/time_server_simulator.hpp"
#include "sim_world_fixture.hpp"
#include "test_xbus.hpp"

namespace armap::sim {
namespace {

using test::be16;
using test::be32;
using test::bef32;

struct Decoded {
  std::uint16_t counter = 0;
  std::uint32_t stf = 0;
  Eigen::Quaterniond q;
  Eigen::Vector3d acc, gyro;
  std::uint32_t status = 0;
};

bool decode(const test::XbusMessage& m, Decoded& d) {
  std::vector<test::MtData2Packet> packets;
  if (m.mid != 0x36 || !test::parse_mtdata2(m.payload, packets)) return false;
  int seen = 0;
  for (const auto& p : packets) {
    auto v3 = [&](const std::uint8_t* b) {
      return Eigen::Vector3d(static_cast<double>(bef32(b)), static_cast<double>(bef32(b + 4)),
                             static_cast<double>(bef32(b + 8)));
    };
    switch (p.data_id) {
      case 0x1020:
        d.counter = be16(p.data);
        ++seen;
        break;
      case 0x1060:
        d.stf = be32(p.data);
        ++seen;
        break;
      case 0x2010:
        d.q = Eigen::Quaterniond(static_cast<double>(bef32(p.data)), static_cast<double>(bef32(p.data + 4)),
                                 static_cast<double>(bef32(p.data + 8)), static_cast<double>(bef32(p.data + 12)));
        ++seen;
        break;
      case 0x4020:
        d.acc = v3(p.data);
        ++seen;
        break;
      case 0x8020:
        d.gyro = v3(p.data);
        ++seen;
        break;
      case 0xE020:
        d.status = be32(p.data);
        ++seen;
        break;
      default:
        return false;
    }
  }
  return seen == 6;
}

struct SimRun {
  std::vector<SerialChunk> chunks;
  std::vector<std::uint8_t> stream;
};

SimRun simulate(Mti3Simulator& sim, double seconds) {
  TimeServerSimConfig ts;
  const TimeServerOutput t =
      simulate_time_server(ts, test::kTestOrigin, test::kTestOrigin + seconds_to_tst(seconds), {}, 3);
  SimRun r;
  sim.run(t.imu_pulse_tst_us, test::kTestOrigin, [&](const SerialChunk& c) {
    r.chunks.push_back(c);
    r.stream.insert(r.stream.end(), c.bytes.begin(), c.bytes.end());
  });
  return r;
}

class Mti3Test : public ::testing::Test {
 protected:
  void SetUp() override {
    world_ = test::make_world("office", 200.0);
    if (!world_) GTEST_SKIP() << "office scene not found";
  }
  std::unique_ptr<test::SimWorld> world_;
};

TEST_F(Mti3Test, MessagesDecodeToTheTruthWithinTheNoise) {
  Mti3SimConfig c;
  c.yaw_offset_rad = 0.3;
  c.garbage_bursts_per_minute = 20;
  c.corrupt_messages = 7;
  c.packet_counter_at_start = 65000;  // wraps during the run
  c.sample_time_fine_at_start = 4294900000u;
  Mti3Simulator sim(c, *world_->trajectory, 21);
  const SimRun r = simulate(sim, 60.0);
  const auto& truth = sim.truth();
  ASSERT_EQ(truth.size(), 6000u);
  EXPECT_GT(sim.garbage_bursts(), 5u);

  // Serial timing: first byte response_delay after the pulse, one byte per 86.8 us, no overlap.
  double uart_free_us = 0;
  std::size_t message = 0;
  for (const auto& ch : r.chunks) {
    EXPECT_GE(static_cast<double>(ch.start_tst_us), uart_free_us);
    uart_free_us = static_cast<double>(ch.start_tst_us) + 86.8056 * static_cast<double>(ch.bytes.size());
    if (ch.bytes.size() == 73 && ch.bytes[0] == 0xFA && ch.bytes[1] == 0xFF && message < truth.size() &&
        ch.start_tst_us == truth[message].start_tst_us) {
      EXPECT_EQ(ch.start_tst_us, truth[message].pulse_tst_us + 250);
      EXPECT_LT(uart_free_us, static_cast<double>(truth[message].pulse_tst_us + 10000));
      ++message;
    }
  }
  EXPECT_EQ(message, truth.size());

  const auto framed = test::frame_xbus(r.stream);
  ASSERT_EQ(framed.messages.size(), truth.size()) << "garbage never opens a false frame";
  EXPECT_GT(framed.skipped_bytes, 0u);
  int bad = 0;
  Eigen::Vector3d gyro_err_sum = Eigen::Vector3d::Zero(), acc_err_sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias_sum = Eigen::Vector3d::Zero(), acc_bias_sum = Eigen::Vector3d::Zero();
  double gyro_sq = 0, max_q_err = 0;
  int n = 0;
  const Eigen::Quaterniond yaw(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const auto& m = framed.messages[i];
    EXPECT_EQ(m.checksum_ok, !truth[i].corrupted) << i;
    if (!m.checksum_ok) {
      ++bad;
      continue;
    }
    Decoded d;
    ASSERT_TRUE(decode(m, d)) << i;
    EXPECT_EQ(d.counter, static_cast<std::uint16_t>(65000 + i));
    EXPECT_EQ(d.stf, truth[i].sample_time_fine);
    EXPECT_EQ(d.stf, static_cast<std::uint32_t>(4294900000u + truth[i].sample_index * 100));
    EXPECT_EQ(d.status, 0x00200003u);
    // The sample was taken before its pulse, at most one sample period (plus drift) earlier.
    const double age_s = tst_to_seconds(truth[i].pulse_tst_us - test::kTestOrigin) - truth[i].sample_t_s;
    EXPECT_GE(age_s, 0.0);
    EXPECT_LT(age_s, 0.0101);
    const Kinematics k = world_->trajectory->kinematics(truth[i].sample_t_s);
    const Eigen::Quaterniond q_true = yaw * k.T_world_base.rotation();
    max_q_err = std::max(max_q_err, q_true.angularDistance(d.q));
    const Eigen::Vector3d ge = d.gyro - k.omega_base, ae = d.acc - k.specific_force_base;
    gyro_err_sum += ge;
    acc_err_sum += ae;
    gyro_bias_sum += truth[i].gyro_bias;
    acc_bias_sum += truth[i].accel_bias;
    gyro_sq += (ge - truth[i].gyro_bias).squaredNorm();
    ++n;
  }
  EXPECT_EQ(bad, 7);
  EXPECT_LT(max_q_err, 6 * 0.002 * std::sqrt(3.0));
  // Mean error = mean bias within 3 sigma of the mean of n white samples.
  const double gyro_white = c.noise.gyro_noise_density * 10.0, acc_white = c.noise.accel_noise_density * 10.0;
  const double sd = 1.0 / std::sqrt(static_cast<double>(n));
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(gyro_err_sum[a] / n, gyro_bias_sum[a] / n, 3 * gyro_white * sd + 1e-6) << a;
    EXPECT_NEAR(acc_err_sum[a] / n, acc_bias_sum[a] / n, 3 * acc_white * sd + 1e-5) << a;
  }
  EXPECT_NEAR(std::sqrt(gyro_sq / (3.0 * n)), gyro_white, 0.1 * gyro_white);
  EXPECT_GT(sim.gyro_bias().norm(), 0.0);
}

// Counts repeats and skips from the decoded stream alone (SampleTimeFine steps) and compares
// them with the simulator's counters, for a fast and a slow IMU clock.
void expect_slips_match(Mti3Simulator& sim, double seconds, bool expect_skips) {
  const SimRun r = simulate(sim, seconds);
  const auto framed = test::frame_xbus(r.stream);
  std::uint64_t repeats = 0, skips = 0;
  bool have = false;
  std::uint32_t last_stf = 0;
  std::uint16_t last_counter = 0;
  for (const auto& m : framed.messages) {
    ASSERT_TRUE(m.checksum_ok);
    Decoded d;
    ASSERT_TRUE(decode(m, d));
    if (have) {
      EXPECT_EQ(d.counter, static_cast<std::uint16_t>(last_counter + 1));
      const std::uint32_t step = d.stf - last_stf;  // wraps like the device's counter
      EXPECT_EQ(step % 100, 0u);
      if (step == 0)
        ++repeats;
      else
        skips += step / 100 - 1;
    }
    have = true;
    last_stf = d.stf;
    last_counter = d.counter;
  }
  EXPECT_EQ(repeats, sim.repeats());
  EXPECT_EQ(skips, sim.skips());
  if (expect_skips) {
    EXPECT_GE(skips, 1u);
    EXPECT_EQ(repeats, 0u);
  } else {
    EXPECT_GE(repeats, 1u);
    EXPECT_EQ(skips, 0u);
  }
}

TEST_F(Mti3Test, FastClockSkipsSamples) {
  Mti3SimConfig c;
  c.clock_drift_ppm = 100.0;
  c.sample_time_fine_at_start = 4294967000u;  // wraps
  Mti3Simulator sim(c, *world_->trajectory, 5);
  expect_slips_match(sim, 120.0, true);
}

TEST_F(Mti3Test, SlowClockRepeatsSamples) {
  Mti3SimConfig c;
  c.clock_drift_ppm = -100.0;
  Mti3Simulator sim(c, *world_->trajectory, 6);
  expect_slips_match(sim, 120.0, false);
}

TEST_F(Mti3Test, ChunkedRunEqualsOneRun) {
  Mti3SimConfig c;
  c.garbage_bursts_per_minute = 30;
  TimeServerSimConfig ts;
  const auto pulses =
      simulate_time_server(ts, test::kTestOrigin, test::kTestOrigin + 10'000'000, {}, 1).imu_pulse_tst_us;
  Mti3Simulator one(c, *world_->trajectory, 9), two(c, *world_->trajectory, 9);
  std::vector<std::uint8_t> a, b;
  one.run(pulses, test::kTestOrigin,
          [&](const SerialChunk& ch) { a.insert(a.end(), ch.bytes.begin(), ch.bytes.end()); });
  const std::vector<TstUs> first(pulses.begin(), pulses.begin() + 400), second(pulses.begin() + 400, pulses.end());
  two.run(first, test::kTestOrigin,
          [&](const SerialChunk& ch) { b.insert(b.end(), ch.bytes.begin(), ch.bytes.end()); });
  two.run(second, test::kTestOrigin,
          [&](const SerialChunk& ch) { b.insert(b.end(), ch.bytes.begin(), ch.bytes.end()); });
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace armap::sim
