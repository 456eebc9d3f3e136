// The key acceptance test of the lidar simulator: decode one rotation of each lidar with an
// independent decoder (written here from sensors.md §1.2-1.5, sharing no code with the encoder),
// give every point its own firing time, move it with the TRUE pose at that time, and check that
// it lies on the scene's true static surfaces. A simulation with deliberately wrong firing times
// must do measurably worse, which shows the test can fail.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "armap/sim/sensors/rs16_simulator.hpp"
#include "sim_world_fixture.hpp"
#include "test_bytes.hpp"

namespace armap::sim {
namespace {

using test::be16;
using test::be24;

// ---- independent decoder -------------------------------------------------------------------

// Days from 1970-01-01, by counting (slow and obviously right).
std::int64_t days_since_epoch(int year, int month, int day) {
  auto leap = [](int y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; };
  static const int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  std::int64_t days = 0;
  for (int y = 1970; y < year; ++y) days += leap(y) ? 366 : 365;
  for (int m = 1; m < month; ++m) days += kDays[m - 1] + ((m == 2 && leap(year)) ? 1 : 0);
  return days + day - 1;
}

std::int64_t header_tst_us(const std::uint8_t* t) {
  const std::int64_t secs = days_since_epoch(2000 + t[0], t[1], t[2]) * 86400 + t[3] * 3600 + t[4] * 60 + t[5];
  return secs * 1'000'000 + be16(t + 6) * 1000 + be16(t + 8);
}

struct DecodedPoint {
  double t_s = 0;  // firing time, seconds after the run's t = 0
  double range_m = 0;
  Eigen::Vector3d lens_l, point_l;  // lidar frame
};

// All returns of a sequence of MSOP packets (one lidar, in order), with the vertical angles the
// DIFOP gave. Timing per MAN16 App. A / rs_driver: block b at +111 b us, channel c at +2.8 c
// (c < 16) or +55.5 + 2.8 (c - 16); azimuth interpolated between this block and the next.
std::vector<DecodedPoint> decode(const std::vector<std::vector<std::uint8_t>>& msop,
                                 const std::array<double, 16>& vertical_deg, TstUs origin_us) {
  constexpr double kRx = 0.03825;
  std::vector<DecodedPoint> out;
  for (std::size_t k = 0; k < msop.size(); ++k) {
    const std::uint8_t* p = msop[k].data();
    const double t_pkt_us = static_cast<double>(header_tst_us(p + 20) - origin_us);
    for (int b = 0; b < 12; ++b) {
      const std::uint8_t* blk = p + 42 + 100 * b;
      const double az = be16(blk + 2);
      const double t_blk_us = t_pkt_us + 111.0 * b;
      double az_next, t_next_us;
      if (b < 11) {
        az_next = be16(blk + 102);
        t_next_us = t_blk_us + 111.0;
      } else if (k + 1 < msop.size()) {
        az_next = be16(msop[k + 1].data() + 44);
        t_next_us = static_cast<double>(header_tst_us(msop[k + 1].data() + 20) - origin_us);
      } else {
        az_next = az + (az - be16(blk - 98));
        t_next_us = t_blk_us + 111.0;
      }
      const double daz = std::fmod(az_next - az + 36000.0, 36000.0);
      for (int c = 0; c < 32; ++c) {
        const std::uint16_t d = be16(blk + 4 + 3 * c);
        if (d == 0xFFFF) continue;
        const int laser = c % 16;
        const double offset_us = c < 16 ? 2.8 * c : 55.5 + 2.8 * (c - 16);
        const double a = (az + daz * offset_us / (t_next_us - t_blk_us)) * 0.01 * std::numbers::pi / 180.0;
        const double w = vertical_deg[laser] * std::numbers::pi / 180.0;
        DecodedPoint pt;
        pt.t_s = (t_blk_us + offset_us) * 1e-6;
        pt.range_m = d * 0.005;
        pt.lens_l = Eigen::Vector3d(kRx * std::cos(a), -kRx * std::sin(a), 0.0);
        pt.point_l = pt.lens_l +
                     pt.range_m * Eigen::Vector3d(std::cos(w) * std::cos(a), -std::cos(w) * std::sin(a), std::sin(w));
        out.push_back(pt);
      }
    }
  }
  return out;
}

std::array<double, 16> difop_angles(const std::vector<std::uint8_t>& difop) {
  std::array<double, 16> a{};
  for (int i = 0; i < 16; ++i) a[i] = be24(&difop[1165 + 3 * i]) * 0.0001 * (i < 8 ? -1.0 : 1.0);
  return a;
}

// ---- the check ------------------------------------------------------------------------------

struct Residuals {
  std::vector<double> static_abs_m;  // |measured range - true surface range| along the line of sight
  std::size_t people = 0, returns = 0;
  double median() const {
    std::vector<double> v = static_abs_m;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  }
  double fraction_within(double m) const {
    return static_cast<double>(
               std::count_if(static_abs_m.begin(), static_abs_m.end(), [&](double r) { return r < m; })) /
           static_cast<double>(static_abs_m.size());
  }
  double mean() const {
    double s = 0;
    for (double r : static_abs_m) s += std::min(r, 0.5);
    return s / static_cast<double>(static_abs_m.size());
  }
};

class Rs16GroundTruth : public ::testing::Test {
 protected:
  void SetUp() override {
    world_ = test::make_world("office", 60.0);
    if (!world_) GTEST_SKIP() << "office scene not found";
    ASSERT_GT(world_->people->size(), 0u) << "the office scene should have people";
    // A moment when the operator walks and somebody is within 8 m.
    for (double t = 3.0; t < 55.0 && t0_ < 0; t += 0.25) {
      const Kinematics k = world_->trajectory->kinematics(t);
      if (k.velocity_world.norm() < 0.8) continue;
      for (std::size_t i = 0; i < world_->people->size(); ++i) {
        const Eigen::Vector2d d = world_->people->state(i, t).xy - k.T_world_base.translation().head<2>();
        if (d.norm() < 8.0) t0_ = t;
      }
    }
    ASSERT_GE(t0_, 0.0) << "no walking moment with a person nearby";
  }

  Residuals simulate_and_check(int lidar, bool fault, double noise_sigma_m = 0.01) {
    Rs16SimConfig c = test::lidar_config(lidar);
    c.fault_all_lasers_at_block_start = fault;
    c.range_noise_sigma_m = noise_sigma_m;
    Rs16Simulator sim(c, *world_->trajectory, *world_->caster, 99);
    std::vector<std::vector<std::uint8_t>> msop;
    std::vector<std::uint8_t> difop;
    // One rotation, plus the DIFOP before it (a decoder waits for one, sensors.md §1.5).
    sim.run(t0_ - 0.1, t0_ + 0.1, test::kTestOrigin, [&](const LidarDatagram& d) {
      if (d.is_difop) {
        if (difop.empty()) difop.assign(d.payload.begin(), d.payload.end());
      } else if (d.sent_tst_us >= test::kTestOrigin + seconds_to_tst(t0_)) {
        msop.emplace_back(d.payload.begin(), d.payload.end());
      }
    });
    EXPECT_EQ(msop.size(), 75u);
    EXPECT_FALSE(difop.empty());
    const auto points = decode(msop, difop_angles(difop), test::kTestOrigin);
    Residuals r;
    r.returns = points.size();
    for (const DecodedPoint& pt : points) {
      const Pose3d T = world_->trajectory->pose(pt.t_s) * c.T_base_lidar_true;  // true pose, own time
      const Eigen::Vector3d lens = T * pt.lens_l, p = T * pt.point_l;
      const Eigen::Vector3d dir = (p - lens).normalized();
      RayHit any;
      if (world_->caster->cast(lens, dir, 200.0, pt.t_s, any) && any.dynamic &&
          std::abs(any.range_m - pt.range_m) < 0.1) {
        ++r.people;  // a person: not part of the static check
        continue;
      }
      RayHit hit;
      const bool got = world_->caster->cast_static(lens, dir, 200.0, hit);
      r.static_abs_m.push_back(got ? std::abs(pt.range_m - hit.range_m) : 1e3);
    }
    return r;
  }

  std::unique_ptr<test::SimWorld> world_;
  double t0_ = -1.0;
};

TEST_F(Rs16GroundTruth, PointsLieOnTheTrueSurfaces) {
  for (int lidar : {0, 1}) {
    const Residuals r = simulate_and_check(lidar, false);
    ASSERT_GT(r.static_abs_m.size(), 20000u) << "lidar " << lidar;
    EXPECT_LT(r.median(), 0.01) << "lidar " << lidar;
    EXPECT_GT(r.fraction_within(0.05), 0.95) << "lidar " << lidar;
    std::printf(
        "lidar %d at t=%.2f s: %zu returns, %zu on people, median |residual| %.2f mm, "
        "within 5 cm %.2f %%, within 2 cm %.2f %%\n",
        lidar, t0_, r.returns, r.people, r.median() * 1e3, 100 * r.fraction_within(0.05),
        100 * r.fraction_within(0.02));
  }
  const Residuals h = simulate_and_check(0, false), t = simulate_and_check(1, false);
  EXPECT_GT(h.people + t.people, 0u) << "people hits exist and are excluded from the static check";
}

// Without range noise only the 5 mm quantisation (+-2.5 mm, median 1.25 mm) and the 0.01 deg
// azimuth field remain: the geometry (firing times, azimuths, lens offset, vertical angles, poses)
// must be exact. The azimuth field's rounding (up to 0.005 deg, 0.9 mm sideways at 10 m) turns
// into several mm of range on walls seen at grazing incidence and at depth edges, hence 1 cm for
// the 99.5 % bound.
TEST_F(Rs16GroundTruth, NoiseFreePointsAreExactToTheQuantisation) {
  for (int lidar : {0, 1}) {
    const Residuals r = simulate_and_check(lidar, false, 0.0);
    std::printf("lidar %d without noise: median |residual| %.2f mm, within 3 mm %.2f %%, 1 cm %.2f %%, 5 cm %.2f %%\n",
                lidar, r.median() * 1e3, 100 * r.fraction_within(0.003), 100 * r.fraction_within(0.01),
                100 * r.fraction_within(0.05));
    EXPECT_LT(r.median(), 0.0016) << "lidar " << lidar;
    EXPECT_GT(r.fraction_within(0.003), 0.97) << "lidar " << lidar;
    EXPECT_GT(r.fraction_within(0.01), 0.995) << "lidar " << lidar;
  }
}

TEST_F(Rs16GroundTruth, WrongFiringTimesAreCaught) {
  for (int lidar : {0, 1}) {
    const Residuals good = simulate_and_check(lidar, false), bad = simulate_and_check(lidar, true);
    std::printf(
        "lidar %d: mean |residual| %.2f mm right timing, %.2f mm all lasers at block start; "
        "within 1 cm %.1f %% vs %.1f %%\n",
        lidar, good.mean() * 1e3, bad.mean() * 1e3, 100 * good.fraction_within(0.01), 100 * bad.fraction_within(0.01));
    EXPECT_GT(bad.mean(), 1.3 * good.mean()) << "lidar " << lidar;
    EXPECT_LT(bad.fraction_within(0.01), good.fraction_within(0.01) - 0.03) << "lidar " << lidar;
  }
}

}  // namespace
}  // namespace armap::sim
