// Same seed, same bytes: a 5 s run of every simulated device (both lidars, the time server, the
// IMU, the host clock) hashed twice; another seed changes it; and the lidars give the same bytes
// whether they are run in one call or a second at a time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "armap/sim/sensors/host_clock_model.hpp"
#include "armap/sim/sensors/mti3_simulator.hpp"
#include "armap/sim/sensors/rs16_simulator.hpp"
#include "armap/sim/sensors/time_server_simulator.hpp"
#include "sim_world_fixture.hpp"

namespace armap::sim {
namespace {

struct Fnv {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  void bytes(const std::uint8_t* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      h ^= p[i];
      h *= 0x100000001b3ULL;
    }
  }
  void i64(std::int64_t v) {
    std::uint8_t b[8];
    for (int i = 0; i < 8; ++i) b[i] = static_cast<std::uint8_t>(static_cast<std::uint64_t>(v) >> (8 * i));
    bytes(b, 8);
  }
};

std::uint64_t run_all(const test::SimWorld& w, std::uint64_t seed, double chunk_s) {
  Fnv f;
  const TstUs t0 = test::kTestOrigin, t1 = t0 + 5'000'000;
  HostClockModel host(HostClockConfig{}, t0, seed);
  TimeServerSimConfig ts_cfg;
  ts_cfg.frame_loss_probability = 0.01;
  const TimeServerOutput ts = simulate_time_server(ts_cfg, t0, t1, {{1, t0 + 2'000'000, 0x0F}}, seed);
  for (const auto& fr : ts.frames) {
    f.i64(host.can_receive(fr.tst_us));
    f.i64(fr.id);
    f.bytes(fr.data.data(), fr.dlc);
    f.i64(fr.lost);
  }
  Mti3SimConfig imu_cfg;
  imu_cfg.garbage_bursts_per_minute = 60;
  imu_cfg.corrupt_messages = 3;
  Mti3Simulator imu(imu_cfg, *w.trajectory, seed);
  imu.run(ts.imu_pulse_tst_us, t0, [&](const SerialChunk& c) {
    f.i64(c.start_tst_us);
    f.bytes(c.bytes.data(), c.bytes.size());
  });
  Rs16Simulator a(test::lidar_config(0), *w.trajectory, *w.caster, seed * 3 + 1),
      b(test::lidar_config(1), *w.trajectory, *w.caster, seed * 3 + 2);
  std::vector<LidarDatagram> all;
  for (double t = 0.0; t < 5.0 - 1e-9; t += chunk_s) {
    for (Rs16Simulator* s : {&a, &b}) s->run(t, t + chunk_s, t0, [&](const LidarDatagram& d) { all.push_back(d); });
  }
  // Wire order of the shared NIC, as the orchestrator feeds the host clock.
  std::stable_sort(all.begin(), all.end(), [](const LidarDatagram& x, const LidarDatagram& y) {
    return x.sent_tst_us != y.sent_tst_us ? x.sent_tst_us < y.sent_tst_us : x.lidar_index < y.lidar_index;
  });
  for (const LidarDatagram& d : all) {
    f.i64(host.udp_receive(d.sent_tst_us));
    f.i64(d.sent_tst_us);
    f.i64(d.lidar_index);
    f.bytes(d.payload.data(), d.payload.size());
  }
  return f.h;
}

TEST(Determinism, SameSeedSameBytes) {
  const auto w = test::make_world("office", 10.0);
  if (!w) GTEST_SKIP() << "office scene not found";
  const std::uint64_t first = run_all(*w, 1, 1.0), second = run_all(*w, 1, 1.0);
  EXPECT_EQ(first, second);
  EXPECT_NE(first, run_all(*w, 2, 1.0));
  // Chunking: 1 s pieces and 0.5 s pieces and one 5 s call give the same lidar bytes.
  EXPECT_EQ(first, run_all(*w, 1, 0.5));
  EXPECT_EQ(first, run_all(*w, 1, 5.0));
  std::printf("5 s run hash %016llx\n", static_cast<unsigned long long>(first));
}

}  // namespace
}  // namespace armap::sim
