// The real RS-16 capture (rs16-washing-house, SOURCE.md): 3000 MSOP on port 2244 + 40 DIFOP on
// 7788, single return, indoors, lidar clock never synced (2017-01-01). No licence: read from
// $ARMAP_SHARED_DATA only, skipped when absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>

#include <Eigen/Dense>

#include "armap/config/rig_config.hpp"
#include "armap/robosense/msop_packet.hpp"
#include "armap/robosense/rs16_stream.hpp"
#include "pcap_payloads.hpp"

namespace armap::robosense {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr const char* kCapture = "rs16-washing-house/rs16_washing_house.pcap";

struct DecodedRun {
  std::vector<Scan> scans;
  std::vector<ScanInfo> infos;
  Rs16Counters counters;
  LidarClockStatus clock;
  Rs16Calibration calibration;
};

class Rs16RealCapture : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string path = test::shared_data(kCapture);
    if (path.empty()) GTEST_SKIP() << "real capture not found: set ARMAP_SHARED_DATA (" << kCapture << ")";
    datagrams_ = test::read_udp_payloads(path);
    const config::RigConfig rig = config::load_rig_config(test::source_dir() + "/firmware_config/rig.yaml");
    lidar_ = rig.lidars.at(0);
    lidar_.msop_port = 2244;  // this unit's user-configured MSOP port (its DIFOP says so)
    lidar_.difop_port = 7788;
  }

  DecodedRun decode(double cut_deg) const {
    config::LidarConfig l = lidar_;
    l.scan_cut_azimuth_rad = cut_deg * kDeg;
    Rs16Stream stream(l, 0);
    DecodedRun run;
    auto drain = [&] {
      Scan s;
      ScanInfo i;
      while (stream.take_scan(s, &i)) {
        run.scans.push_back(s);
        run.infos.push_back(i);
      }
    };
    for (const auto& d : datagrams_) {
      if (d.dst_port == l.msop_port) {
        EXPECT_TRUE(stream.on_msop(d.payload).ok());
      } else if (d.dst_port == l.difop_port) {
        EXPECT_TRUE(stream.on_difop(d.payload).ok());
      }
      drain();
    }
    stream.finish();
    drain();
    run.counters = stream.counters();
    run.clock = stream.clock_status();
    run.calibration = stream.calibration();
    return run;
  }

  std::vector<test::Datagram> datagrams_;
  config::LidarConfig lidar_;
};

TEST_F(Rs16RealCapture, CountsAndDifop) {
  std::size_t msop = 0, difop = 0;
  for (const auto& d : datagrams_) (d.dst_port == 2244 ? msop : difop) += 1;
  EXPECT_EQ(msop, 3000u);
  EXPECT_EQ(difop, 40u);
  const DecodedRun run = decode(0.0);
  EXPECT_EQ(run.counters.msop_accepted, 3000u);
  EXPECT_EQ(run.counters.msop_rejected_total(), 0u);
  EXPECT_EQ(run.counters.difop_accepted, 40u);
  EXPECT_EQ(run.counters.lost_packets, 0u);  // SOURCE.md: the counter has no gaps
  // SOURCE.md's DIFOP angles, to their 0.0001 deg resolution.
  const double want[16] = {-15.0094, -13.0038, -10.9997, -9.0030, -7.0016, -5.0006, -2.9874, -1.0026,
                           14.9994,  13.0038,  10.9997,  9.0030,  6.9980,  5.0006,  2.9946,  1.0026};
  EXPECT_EQ(run.calibration.source, AngleSource::kDifop);
  for (std::size_t i = 0; i < 16; ++i) {
    EXPECT_NEAR(run.calibration.vertical_rad[i] / kDeg, want[i], 1e-9) << i;
    EXPECT_EQ(run.calibration.ring[i], i < 8 ? i : 23 - i) << i;
  }
  EXPECT_DOUBLE_EQ(run.calibration.distance_lsb_m, 0.005);  // top FW 06 30 00 54 00
  MsopHeader h;
  for (const auto& d : datagrams_) {
    if (d.dst_port != 2244) continue;
    ASSERT_TRUE(parse_msop_header(d.payload, h).ok());
    EXPECT_NEAR(h.temperature_c, 69.3, 0.05);  // SOURCE.md: bytes 38..39 = A8 22
    break;
  }
}

TEST_F(Rs16RealCapture, UnsyncedClockIsReported) {
  const DecodedRun run = decode(0.0);
  EXPECT_EQ(run.clock.state, LidarClockState::kNotSynced);
  EXPECT_TRUE(run.clock.difop_seen);
  EXPECT_EQ(run.clock.gps_status, 0);  // SOURCE.md: byte 357 = 0
  EXPECT_EQ(run.clock.header_year, 2017);
  EXPECT_FALSE(run.clock.year_plausible);
  EXPECT_NE(describe(run.clock).find("not synced"), std::string::npos);
  // And the stamps are what the lidar said: 2017-01-01 00:03:19.x (1483228800 + 199 s).
  ASSERT_FALSE(run.scans.empty());
  EXPECT_GE(run.scans.front().stamp_tst_us, (1483228800LL + 199) * 1'000'000);
  EXPECT_LT(run.scans.back().stamp_tst_us, (1483228800LL + 204) * 1'000'000);
}

// The bag held 40 RslidarScan messages of 75 packets (rslidar_sdk grouped by packet count: the
// first block of every 75th packet wanders between 8.29 and 8.95 deg). 3000 packets x 12 blocks x
// 0.4 deg = 40 turns. Cut at 8.5 deg, the capture's first block (8.59 deg) is 0.09 deg after the
// cut and its last (8.04 deg) 0.46 deg before it, so both ends are whole by azimuth: 40 complete
// rotations of 900 +- 1 blocks (the rotor is not phase-locked to the 0.4 deg grid), 75 or 76
// packets each (a packet split by the cut counts in both scans).
TEST_F(Rs16RealCapture, FortyRotations) {
  const DecodedRun run = decode(8.5);
  ASSERT_EQ(run.scans.size(), 40u);
  std::uint32_t blocks = 0, packets = 0;
  for (std::size_t i = 0; i < run.scans.size(); ++i) {
    const Scan& s = run.scans[i];
    blocks += run.infos[i].blocks;
    packets += s.packets;
    EXPECT_NEAR(run.infos[i].blocks, 900.0, 1.0) << i;
    EXPECT_TRUE(s.packets == 75u || s.packets == 76u) << i << ": " << s.packets;
    EXPECT_TRUE(s.complete) << i;
    EXPECT_EQ(s.lost_packets, 0u) << i;
    EXPECT_EQ(s.lidar_id, 0);
    if (i > 0) {
      // One rotation at 599.7 rpm (DIFOP real-time rpm) is 100.05 ms.
      const double dt_ms = static_cast<double>(s.stamp_tst_us - run.scans[i - 1].stamp_tst_us) / 1000.0;
      EXPECT_NEAR(dt_ms, 100.0, 0.5) << i;
    }
  }
  EXPECT_EQ(blocks, 3000u * 12u);
  EXPECT_GE(packets, 3000u);  // + 1 for each of the 39 cuts that falls inside a packet
  EXPECT_LE(packets, 3000u + 39u);
  EXPECT_EQ(run.counters.scans_complete, 40u);
}

// Cutting at 0 deg instead splits the stream 3 blocks into packet 73 of every group: the first scan
// starts mid-rotation and the last ends mid-rotation, both flagged; 39 complete rotations between.
TEST_F(Rs16RealCapture, CutAtZeroFlagsThePartialEnds) {
  const DecodedRun run = decode(0.0);
  ASSERT_EQ(run.scans.size(), 41u);
  EXPECT_FALSE(run.scans.front().complete);
  EXPECT_FALSE(run.infos.front().started_at_cut);
  EXPECT_TRUE(run.infos.front().ended_at_cut);
  EXPECT_FALSE(run.scans.back().complete);
  EXPECT_TRUE(run.infos.back().started_at_cut);
  EXPECT_FALSE(run.infos.back().ended_at_cut);
  for (std::size_t i = 1; i + 1 < run.scans.size(); ++i) {
    EXPECT_TRUE(run.scans[i].complete) << i;
    EXPECT_NEAR(run.infos[i].blocks, 900.0, 1.0) << i;  // 899..901 blocks: the rotor is not locked to 0.4 deg
    EXPECT_LT(run.infos[i].first_azimuth_cdeg, 60) << i;
    EXPECT_GT(run.infos[i].last_azimuth_cdeg, 36000 - 60) << i;
  }
  EXPECT_EQ(run.counters.scans_complete, 39u);
  EXPECT_EQ(run.counters.scans_incomplete, 2u);
}

struct Plane {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();  // unit normal
  double d = 0;                                  // n . p + d = 0
  std::size_t inliers = 0;
  double rms_m = 0;
};

// RANSAC over planes whose normal passes `accept` (fixed seed: deterministic), refit by least
// squares on the inliers.
template <class Accept>
Plane fit_plane(const std::vector<Eigen::Vector3d>& pts, double tol_m, std::uint64_t seed, Accept accept) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, pts.size() - 1);
  auto count = [&](const Eigen::Vector3d& n, double d, std::size_t stride) {
    std::size_t k = 0;
    for (std::size_t i = 0; i < pts.size(); i += stride) k += std::abs(n.dot(pts[i]) + d) < tol_m;
    return k;
  };
  Plane best;
  for (int it = 0; it < 2000; ++it) {
    const Eigen::Vector3d &a = pts[pick(rng)], &b = pts[pick(rng)], &c = pts[pick(rng)];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-6) continue;
    n.normalize();
    if (!accept(n)) continue;
    const std::size_t k = count(n, -n.dot(a), 13);
    if (k > best.inliers) best = {n, -n.dot(a), k, 0};
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::vector<const Eigen::Vector3d*> in;
  for (const auto& p : pts) {
    if (std::abs(best.n.dot(p) + best.d) < tol_m) {
      in.push_back(&p);
      mean += p;
    }
  }
  mean /= static_cast<double>(in.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto* p : in) cov += (*p - mean) * (*p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  best.n = es.eigenvectors().col(0);
  best.d = -best.n.dot(mean);
  best.inliers = count(best.n, best.d, 1);
  double ss = 0;
  for (const auto* p : in) ss += std::pow(best.n.dot(*p) + best.d, 2);
  best.rms_m = std::sqrt(ss / static_cast<double>(in.size()));
  return best;
}

// SOURCE.md: "small indoor room (most ranges 0.7-10 m)". A decoder that got the vertical angles,
// the azimuth interpolation or the distance LSB wrong would not produce the flat walls and the
// level ceiling found here.
TEST_F(Rs16RealCapture, SmallRoomGeometry) {
  const DecodedRun run = decode(8.5);
  std::vector<double> ranges;
  std::vector<Eigen::Vector3d> pts, high;
  for (const Scan& s : run.scans) {
    for (const LidarPoint& p : s.points) {
      pts.emplace_back(p.x, p.y, p.z);
      ranges.push_back(pts.back().norm());
      if (p.z > 1.5f) high.push_back(pts.back());
    }
  }
  ASSERT_GT(pts.size(), 1'000'000u);  // 40 x 28,800 returns possible, ~8 % no-return (windows, doors)
  std::sort(ranges.begin(), ranges.end());
  const double median = ranges[ranges.size() / 2];
  const double in_room =
      static_cast<double>(std::count_if(ranges.begin(), ranges.end(), [](double r) { return r > 0.7 && r < 10; })) /
      static_cast<double>(ranges.size());
  std::printf("median range %.2f m, %.1f %% in 0.7..10 m\n", median, 100 * in_room);
  EXPECT_GT(median, 0.7);
  EXPECT_LT(median, 10.0);
  EXPECT_GT(in_room, 0.5);  // "most"

  // The largest vertical plane: a wall. 3 cm = datasheet range accuracy (+-2 cm) + 5 mm LSB.
  const Plane wall = fit_plane(pts, 0.03, 1, [](const Eigen::Vector3d& n) { return std::abs(n.z()) < 0.1; });
  std::printf("wall: n (%.3f %.3f %.3f), %.2f m away, %zu inliers (%.1f %%), rms %.1f mm\n", wall.n.x(), wall.n.y(),
              wall.n.z(), std::abs(wall.d), wall.inliers,
              100.0 * static_cast<double>(wall.inliers) / static_cast<double>(pts.size()), wall.rms_m * 1e3);
  EXPECT_LT(std::abs(wall.n.z()), 0.02);  // plumb within ~1 deg
  EXPECT_GT(static_cast<double>(wall.inliers), 0.10 * static_cast<double>(pts.size()));
  EXPECT_GT(std::abs(wall.d), 0.7);
  EXPECT_LT(std::abs(wall.d), 10.0);
  EXPECT_LT(wall.rms_m, 0.015);

  // The upward lasers (+9..+15 deg) meet a level ceiling.
  ASSERT_GT(high.size(), 10000u);
  const Plane ceiling = fit_plane(high, 0.03, 2, [](const Eigen::Vector3d& n) { return std::abs(n.z()) > 0.95; });
  std::printf("ceiling: n (%.3f %.3f %.3f), %.2f m above, %zu of %zu inliers, rms %.1f mm\n", ceiling.n.x(),
              ceiling.n.y(), ceiling.n.z(), std::abs(ceiling.d), ceiling.inliers, high.size(), ceiling.rms_m * 1e3);
  EXPECT_GT(std::abs(ceiling.n.z()), 0.998);  // level within ~3.6 deg (the lidar stands roughly upright)
  // Above 1.5 m the walls hold the other points (measured: 44 % ceiling); a quarter is a surface,
  // not a coincidence of a few beams.
  EXPECT_GT(static_cast<double>(ceiling.inliers), 0.25 * static_cast<double>(high.size()));
  EXPECT_LT(ceiling.rms_m, 0.015);
  EXPECT_GT(std::abs(ceiling.d), 1.5);
  EXPECT_LT(std::abs(ceiling.d), 4.0);  // a room, not a hall
}

// ---- golden digest ------------------------------------------------------------------------------

// A reference decoder written straight from sensors.md §1.2-1.4 in double precision, without the
// library's tables: no 0.01 deg azimuth rounding, no float, its own date arithmetic.
struct RefPoint {
  std::int64_t t_ns = 0;  // absolute, ns since the epoch (of the lidar's clock)
  double x = 0, y = 0, z = 0;
  int ring = 0;
  int intensity = 0;
};

std::int64_t ref_days(int y, int m, int d) {
  auto leap = [](int yy) { return (yy % 4 == 0 && yy % 100 != 0) || yy % 400 == 0; };
  static const int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  std::int64_t days = 0;
  for (int yy = 1970; yy < y; ++yy) days += leap(yy) ? 366 : 365;
  for (int mm = 1; mm < m; ++mm) days += kDays[mm - 1] + ((mm == 2 && leap(y)) ? 1 : 0);
  return days + d - 1;
}

std::vector<RefPoint> reference_decode(const std::vector<test::Datagram>& datagrams) {
  std::array<double, 16> w{};
  bool have_angles = false;
  std::vector<RefPoint> out;
  auto be16 = [](const std::uint8_t* p) { return (p[0] << 8) | p[1]; };
  for (const auto& d : datagrams) {
    const std::uint8_t* p = d.payload.data();
    if (d.dst_port == 7788) {
      for (int i = 0; i < 16; ++i) {
        const std::uint8_t* q = p + 1165 + 3 * i;
        w[static_cast<std::size_t>(i)] = ((q[0] << 16) | (q[1] << 8) | q[2]) * 1e-4 * (i < 8 ? -1 : 1) * kDeg;
      }
      have_angles = true;
      continue;
    }
    if (!have_angles) continue;
    const std::uint8_t* t = p + 20;
    const std::int64_t sec = ref_days(2000 + t[0], t[1], t[2]) * 86400 + t[3] * 3600 + t[4] * 60 + t[5];
    const std::int64_t t_pkt_ns = sec * 1'000'000'000 + be16(t + 6) * 1'000'000LL + be16(t + 8) * 1000LL;
    for (int b = 0; b < 12; ++b) {
      const std::uint8_t* blk = p + 42 + 100 * b;
      const int az = be16(blk + 2);
      int step = b < 11 ? be16(blk + 102) - az : 40;  // last block: theoretical 2 x 20 at 600 rpm
      if (step < 0) step += 36000;
      if (step > 100) step = 40;
      for (int c = 0; c < 32; ++c) {
        const int raw = be16(blk + 4 + 3 * c);
        const double r = raw * 0.005;
        if (raw == 0xFFFF || r < 0.4 || r > 150.0) continue;
        const int laser = c % 16;
        const std::int64_t firing_ns = 2800 * laser + (c >= 16 ? 55500 : 0);
        const double a = (az + step * static_cast<double>(firing_ns) / 111000.0) * 0.01 * kDeg;
        const double wl = w[static_cast<std::size_t>(laser)];
        RefPoint rp;
        rp.t_ns = t_pkt_ns + 111000LL * b + firing_ns;
        rp.x = r * std::cos(wl) * std::cos(a) + 0.03825 * std::cos(a);
        rp.y = -r * std::cos(wl) * std::sin(a) - 0.03825 * std::sin(a);
        rp.z = r * std::sin(wl);
        rp.ring = laser < 8 ? laser : 23 - laser;  // rank of the angle for this unit's table
        rp.intensity = blk[4 + 3 * c + 2];
        out.push_back(rp);
      }
    }
  }
  return out;
}

// FNV-1a 64 over every decoded field, little-endian, in scan and point order.
struct Fnv1a {
  std::uint64_t h = 1469598103934665603ULL;
  template <class T>
  void add(T v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    for (unsigned char c : b) h = (h ^ c) * 1099511628211ULL;
  }
};

std::uint64_t digest(const std::vector<Scan>& scans) {
  Fnv1a f;
  for (const Scan& s : scans) {
    f.add(s.stamp_tst_us);
    f.add(s.lidar_id);
    f.add(s.packets);
    f.add(s.lost_packets);
    f.add(static_cast<std::uint8_t>(s.complete));
    f.add(static_cast<std::uint64_t>(s.points.size()));
    for (const LidarPoint& p : s.points) {
      f.add(p.x);
      f.add(p.y);
      f.add(p.z);
      f.add(p.intensity);
      f.add(p.dt_ns);
      f.add(p.ring);
      f.add(p.lidar_id);
      f.add(p.return_index);
    }
  }
  return f.h;
}

// How the golden value was made: this test first checks every decoded point against the
// independent reference decoder above (same points in the same order; times exact to the ns;
// positions within the 0.005 deg azimuth rounding of the library's table plus float rounding);
// once that passed, the digest of the library's output was printed and pinned here. It pins the
// exact bits, so any change of the decoder's arithmetic, order, filtering or stamping shows up;
// if a change is intended, re-run, check the reference comparison still passes, and re-pin.
// The bits assume plain IEEE float arithmetic (x86-64 without FMA contraction, as this build is).
constexpr std::uint64_t kGoldenDigest = 0xdcf5860722d08a07ULL;

TEST_F(Rs16RealCapture, MatchesIndependentReferenceAndGoldenDigest) {
  const DecodedRun run = decode(8.5);
  const std::vector<RefPoint> ref = reference_decode(datagrams_);
  std::size_t n = 0;
  for (const Scan& s : run.scans) n += s.points.size();
  ASSERT_EQ(n, ref.size());
  std::size_t k = 0;
  double worst_m = 0;
  for (const Scan& s : run.scans) {
    for (const LidarPoint& p : s.points) {
      const RefPoint& r = ref[k++];
      ASSERT_EQ(s.stamp_tst_us * 1000 + p.dt_ns, r.t_ns) << k;
      ASSERT_EQ(p.ring, r.ring) << k;
      ASSERT_EQ(p.intensity, static_cast<float>(r.intensity)) << k;
      const double range = std::hypot(r.x, r.y, r.z);
      // 0.005 deg of azimuth rounding at this range, plus float rounding.
      const double tol = range * 0.005 * kDeg + 1e-5 * (1 + range);
      const double err =
          std::hypot(static_cast<double>(p.x) - r.x, static_cast<double>(p.y) - r.y, static_cast<double>(p.z) - r.z);
      worst_m = std::max(worst_m, err);
      ASSERT_LE(err, tol) << k << " range " << range;
    }
  }
  const std::uint64_t got = digest(run.scans);
  std::printf("%zu points, worst deviation from the reference %.3f mm, digest 0x%016llx\n", n, worst_m * 1e3,
              static_cast<unsigned long long>(got));
  EXPECT_EQ(got, kGoldenDigest);
}

}  // namespace
}  // namespace armap::robosense
