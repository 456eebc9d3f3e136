// MsopReorderBuffer inside Rs16Stream: one lidar's MSOP datagrams from a simulated office bundle
// (sim/scan, 10 s) decoded clean, then with a pair swapped in the middle of a rotation, with a
// datagram duplicated, and with one delayed beyond the window. The rotations must come out whole
// and with exactly the clean points where the window can put things right; a packet too late is
// dropped and counted lost, never merged into a finished rotation.
#include "armap/config/shipped_files.hpp"
#include "armap/robosense/msop_reorder.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/robosense/rs16_stream.hpp"
#include "armap/sim/scan/scan_simulation.hpp"
#include "armap/test/scratch_dir.hpp"
#include "armap/test/sim_bundle.hpp"
#include "pcap_payloads.hpp"
#include "rs16_test_packets.hpp"

namespace armap::robosense {
namespace {

namespace fs = std::filesystem;

struct SimLidar {
  config::LidarConfig lidar;
  std::vector<test::Datagram> datagrams;  // lidar_h's MSOP and DIFOP, in pcap order
};

// One 10 s office bundle for the whole binary.
const SimLidar& sim_lidar() {
  static const SimLidar data = [] {
    static const armap::test::ScratchDir dir("armap_reorder_test");
    const std::string bundle_dir = armap::test::simulate_office(dir.path("bundle"), 4, 10.0);
    SimLidar s;
    const config::RigConfig rig = config::load_rig_config(config::default_rig_path());
    s.lidar = rig.lidars.at(0);
    for (auto& d : test::read_udp_payloads((fs::path(bundle_dir) / bundle::kLidarPcap).string())) {
      if (d.dst_port == s.lidar.msop_port || d.dst_port == s.lidar.difop_port) s.datagrams.push_back(std::move(d));
    }
    return s;
  }();
  return data;
}

struct Decoded {
  std::vector<Scan> scans;
  Rs16Counters counters;
};

Decoded decode(const std::vector<test::Datagram>& datagrams) {
  const SimLidar& sim = sim_lidar();
  Rs16Stream stream(sim.lidar, 0);
  Decoded out;
  Scan scan;
  for (const auto& d : datagrams) {
    if (d.dst_port == sim.lidar.difop_port) {
      stream.on_difop(d.payload);
    } else {
      EXPECT_TRUE(stream.on_msop(d.payload).ok());
    }
    while (stream.take_scan(scan)) out.scans.push_back(scan);
  }
  stream.finish();
  while (stream.take_scan(scan)) out.scans.push_back(scan);
  out.counters = stream.counters();
  return out;
}

bool same_points(const Scan& a, const Scan& b) {
  return a.stamp_tst_us == b.stamp_tst_us && a.points.size() == b.points.size() &&
         std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(LidarPoint)) == 0;
}

// The same rotations, each with exactly the clean points.
void expect_same_scans(const Decoded& got, const Decoded& clean) {
  ASSERT_EQ(got.scans.size(), clean.scans.size()) << "a rotation was split or lost";
  for (std::size_t i = 0; i < clean.scans.size(); ++i) {
    EXPECT_EQ(got.scans[i].complete, clean.scans[i].complete) << "scan " << i;
    EXPECT_TRUE(same_points(got.scans[i], clean.scans[i])) << "scan " << i;
  }
}

// Index into `datagrams` of the MSOP packet `k` packets after the first MSOP of rotation `rotation`
// of the clean decode (found by its header time).
std::size_t msop_index(const std::vector<test::Datagram>& datagrams, std::size_t first_msop, int k) {
  std::size_t seen = 0;
  for (std::size_t i = first_msop; i < datagrams.size(); ++i) {
    if (datagrams[i].dst_port != sim_lidar().lidar.msop_port) continue;
    if (seen++ == static_cast<std::size_t>(k)) return i;
  }
  ADD_FAILURE() << "no MSOP " << k << " after " << first_msop;
  return first_msop;
}

// The datagrams with the MSOP at `from` moved behind the `places` MSOP packets after it (they
// overtake it on the way).
std::vector<test::Datagram> overtaken(std::vector<test::Datagram> datagrams, std::size_t from, int places) {
  const std::size_t to = msop_index(datagrams, from, places);
  const test::Datagram d = datagrams[from];
  datagrams.erase(datagrams.begin() + static_cast<std::ptrdiff_t>(from));
  datagrams.insert(datagrams.begin() + static_cast<std::ptrdiff_t>(to), d);
  return datagrams;
}

// Where the 5th rotation's packets begin: well inside the stream, past the first DIFOP.
std::size_t middle_of_stream(const std::vector<test::Datagram>& datagrams) {
  return msop_index(datagrams, 0, 4 * 75 + 30);
}

TEST(MsopReorder, CleanStreamIsUntouched) {
  const Decoded clean = decode(sim_lidar().datagrams);
  ASSERT_GT(clean.scans.size(), 90u);
  EXPECT_EQ(clean.counters.reordered_packets, 0u);
  EXPECT_EQ(clean.counters.duplicate_packets, 0u);
  EXPECT_EQ(clean.counters.late_packets, 0u);
  EXPECT_EQ(clean.counters.lost_packets, 0u);
}

TEST(MsopReorder, SwappedPairComesOutAsTheWholeRotation) {
  const auto& clean_in = sim_lidar().datagrams;
  const Decoded clean = decode(clean_in);
  auto swapped = clean_in;
  const std::size_t a = middle_of_stream(swapped);
  const std::size_t b = msop_index(swapped, a, 1);
  std::swap(swapped[a], swapped[b]);
  const Decoded got = decode(swapped);
  EXPECT_EQ(got.counters.reordered_packets, 1u);
  EXPECT_EQ(got.counters.lost_packets, 0u);
  expect_same_scans(got, clean);
}

TEST(MsopReorder, DisplacedBySevenPlacesIsStillPutBack) {
  const auto& clean_in = sim_lidar().datagrams;
  const Decoded clean = decode(clean_in);
  const Decoded got = decode(overtaken(clean_in, middle_of_stream(clean_in), 7));
  EXPECT_EQ(got.counters.reordered_packets, 1u);
  EXPECT_EQ(got.counters.lost_packets, 0u);
  expect_same_scans(got, clean);
}

TEST(MsopReorder, DuplicateIsDroppedNotDecodedTwice) {
  const auto& clean_in = sim_lidar().datagrams;
  const Decoded clean = decode(clean_in);
  auto doubled = clean_in;
  const std::size_t a = middle_of_stream(doubled);
  doubled.insert(doubled.begin() + static_cast<std::ptrdiff_t>(a) + 1, doubled[a]);  // right behind itself
  const std::size_t b = msop_index(doubled, a + 5, 0);
  doubled.insert(doubled.begin() + static_cast<std::ptrdiff_t>(b) + 3, doubled[b]);  // a few packets later
  const Decoded got = decode(doubled);
  EXPECT_EQ(got.counters.duplicate_packets, 2u);
  EXPECT_EQ(got.counters.reordered_packets, 0u);
  EXPECT_EQ(got.counters.lost_packets, 0u);
  expect_same_scans(got, clean);
}

TEST(MsopReorder, TooLateIsCountedLostAndNeverMerged) {
  const auto& clean_in = sim_lidar().datagrams;
  const Decoded clean = decode(clean_in);
  const Decoded got = decode(overtaken(clean_in, middle_of_stream(clean_in), MsopReorderBuffer::kWindow + 4));
  EXPECT_EQ(got.counters.late_packets, 1u);
  EXPECT_EQ(got.counters.lost_packets, 1u);  // charged when the window gave up on it
  EXPECT_EQ(got.counters.reordered_packets, 0u);
  ASSERT_EQ(got.scans.size(), clean.scans.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < clean.scans.size(); ++i) {
    if (same_points(got.scans[i], clean.scans[i])) continue;
    ++differing;
    EXPECT_FALSE(got.scans[i].complete);
    EXPECT_EQ(got.scans[i].lost_packets, 1u);
    EXPECT_LT(got.scans[i].points.size(), clean.scans[i].points.size()) << "the late packet was merged";
  }
  EXPECT_EQ(differing, 1u);
}

TEST(MsopReorder, BufferCountersOnHandMadePackets) {
  // 1 2 4 3 3 6 5 | 2: a swap, a duplicate of a held one, another swap, a late copy of a passed one.
  MsopReorderBuffer buffer;
  std::vector<std::uint32_t> out;
  MsopDecoder decoder(MsopDecoderConfig{}, Rs16Calibration{});
  auto feed = [&](std::uint32_t seq) {
    const auto bytes = test::make_msop(0, 40, 2000, seq, {2026, 5, 12, 9, 30, 0, static_cast<int>(seq), 0});
    MsopPacket p;
    ASSERT_TRUE(decoder.inspect(bytes, p).ok());
    buffer.push(p);
    while (const MsopPacket* q = buffer.next()) out.push_back(q->header.sequence);
  };
  for (std::uint32_t seq : {1u, 2u, 4u, 3u, 3u, 6u, 5u, 2u}) feed(seq);
  buffer.flush();
  while (const MsopPacket* q = buffer.next()) out.push_back(q->header.sequence);
  EXPECT_EQ(out, (std::vector<std::uint32_t>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(buffer.counters().reordered, 2u);
  EXPECT_EQ(buffer.counters().duplicates, 2u);  // 3 while passed on, 2 long after (same header time)
  EXPECT_EQ(buffer.counters().late, 0u);
}

}  // namespace
}  // namespace armap::robosense
