// HostClockModel: offset, drift, latency distribution, and in-order delivery per link.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "armap/sim/sensors/host_clock_model.hpp"

namespace armap::sim {
namespace {

constexpr TstUs kOrigin = 1'778'578'200'000'000;  // 2026-05-12T09:30:00Z

TEST(HostClock, OffsetAndDrift) {
  HostClockConfig c;
  c.offset_s = 0.35;
  c.drift_ppm = 12.0;
  const HostClockModel m(c, kOrigin, 1);
  EXPECT_EQ(m.host_at(kOrigin), kOrigin * 1000 + 350'000'000);
  // 100 s later the host clock has gained 1.2 ms.
  EXPECT_EQ(m.host_at(kOrigin + 100'000'000), kOrigin * 1000 + 350'000'000 + 100'000'000'000 + 1'200'000);
}

TEST(HostClock, LatencyIsFixedPlusExponential) {
  HostClockConfig c;
  HostClockModel m(c, kOrigin, 7);
  double sum = 0, min_us = 1e9;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const TstUs t = kOrigin + i * 10'000;  // far apart: ordering never clamps
    const double lat_us = static_cast<double>(m.can_receive(t) - m.host_at(t)) * 1e-3;
    sum += lat_us;
    min_us = std::min(min_us, lat_us);
  }
  EXPECT_NEAR(sum / n, c.can_latency_us + c.can_jitter_us, 5.0);
  EXPECT_GE(min_us, c.can_latency_us);
  EXPECT_LT(min_us, c.can_latency_us + 1.0);
}

TEST(HostClock, DeliveryIsInOrderPerLink) {
  HostClockModel m(HostClockConfig{}, kOrigin, 3);
  HostNs last_udp = INT64_MIN, last_can = INT64_MIN;
  int clamped = 0;
  for (int i = 0; i < 50000; ++i) {
    const TstUs t = kOrigin + i * 5;  // 5 us apart, far below the 40 us jitter
    const HostNs u = m.udp_receive(t);
    EXPECT_GE(u, last_udp);
    clamped += (u == last_udp);
    last_udp = u;
    const HostNs c = m.can_receive(t);
    EXPECT_GE(c, last_can);
    last_can = c;
    EXPECT_GE(u, m.host_at(t) + 80'000);
  }
  EXPECT_GT(clamped, 0) << "the test should exercise the in-order clamp";
}

TEST(HostClock, SameSeedSameTimes) {
  HostClockModel a(HostClockConfig{}, kOrigin, 42), b(HostClockConfig{}, kOrigin, 42),
      c(HostClockConfig{}, kOrigin, 43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const HostNs x = a.udp_receive(kOrigin + i * 1000);
    EXPECT_EQ(x, b.udp_receive(kOrigin + i * 1000));
    differs |= x != c.udp_receive(kOrigin + i * 1000);
  }
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace armap::sim
