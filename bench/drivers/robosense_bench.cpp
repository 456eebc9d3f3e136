// RS-16 decode throughput on one core (points/s): MSOP bytes -> xyz in the lidar frame,
// intensity, ring and per-point time (dt_ns against a TST reference), AoS LidarPoint output.
//   build/bench/drivers/robosense_bench [--benchmark_filter=...]
// Cases:
//   Decode/synthetic   every channel a valid return (worst case for output bandwidth)
//   Decode/real        the 3000 packets of rs16-washing-house (~8 % no-return), if present
//   BlocksOnly         decode_blocks() alone, packet already validated
//   Inspect            validation + block timing alone
//   Stream             Rs16Stream: validation, loss tracking, decoding into rotations (cut,
//                      stamp), scans recycled through take_scan(); plus allocations per packet
// Counters: points/s = emitted points; slots/s = 384 channel slots per packet decoded.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <vector>

#include "armap/robosense/msop_decoder.hpp"
#include "armap/robosense/rs16_stream.hpp"
#include "armap/io/pcap_reader.hpp"
#include "armap/io/udp_frame.hpp"
#include "armap/test/counting_allocator.hpp"  // tests/support: counts operator new

namespace {

using namespace armap;
using namespace armap::robosense;

void put_be16(std::vector<std::uint8_t>& b, std::size_t at, unsigned v) {
  b[at] = static_cast<std::uint8_t>(v >> 8);
  b[at + 1] = static_cast<std::uint8_t>(v);
}

// 75 packets per turn of a 600 rpm rotor, 2026-05-12T09:30:00Z onwards, every return valid
// (distances 1..~60 m varying by channel and block).
std::vector<std::vector<std::uint8_t>> synthetic_packets(int count) {
  std::vector<std::vector<std::uint8_t>> out;
  const std::uint8_t magic[8] = {0x55, 0xAA, 0x05, 0x0A, 0x5A, 0xA5, 0x50, 0xA0};
  std::int64_t t_us = 0;
  for (int i = 0; i < count; ++i) {
    std::vector<std::uint8_t> b(1248, 0);
    std::memcpy(b.data(), magic, 8);
    const std::int64_t s = t_us / 1000000, us = t_us % 1000000;
    const std::uint8_t time[6] = {
        26, 5, 12, 9, static_cast<std::uint8_t>(30 + s / 60), static_cast<std::uint8_t>(s % 60)};
    std::memcpy(b.data() + 20, time, 6);
    put_be16(b, 26, static_cast<unsigned>(us / 1000));
    put_be16(b, 28, static_cast<unsigned>(us % 1000));
    for (std::size_t k = 0; k < 12; ++k) {
      const std::size_t o = 42 + 100 * k;
      b[o] = 0xFF;
      b[o + 1] = 0xEE;
      put_be16(b, o + 2, static_cast<unsigned>((i * 480 + 40 * static_cast<int>(k)) % 36000));
      for (std::size_t c = 0; c < 32; ++c) {
        put_be16(b, o + 4 + 3 * c,
                 200 + static_cast<unsigned>((c * 397 + k * 1013 + static_cast<std::size_t>(i) * 7) % 12000));
        b[o + 4 + 3 * c + 2] = static_cast<std::uint8_t>(c * 7 + k);
      }
    }
    const auto seq = static_cast<std::uint32_t>(i + 1);
    for (int j = 0; j < 4; ++j) b[1242 + static_cast<std::size_t>(j)] = static_cast<std::uint8_t>(seq >> (24 - 8 * j));
    b[1247] = 0xFF;
    out.push_back(std::move(b));
    t_us += 1332;
  }
  return out;
}

struct RealCapture {
  std::vector<std::vector<std::uint8_t>> msop;
  std::vector<std::uint8_t> difop;
};

const RealCapture& real_capture() {
  static const RealCapture c = [] {
    RealCapture r;
    const char* env = std::getenv("ARMAP_SHARED_DATA");
    const std::string root = env && *env ? env : ARMAP_DEFAULT_SHARED_DATA;
    const std::string path = root + "/rs16-washing-house/rs16_washing_house.pcap";
    if (!std::filesystem::exists(path)) return r;
    io::PcapReader reader(path);
    io::PcapRecord rec;
    while (reader.next(rec)) {
      io::UdpView v;
      if (!io::parse_udp_frame(rec.data, reader.linktype(), v, nullptr)) continue;
      if (v.dst.port == 2244) r.msop.emplace_back(v.payload.begin(), v.payload.end());
      if (v.dst.port == 7788 && r.difop.empty()) r.difop.assign(v.payload.begin(), v.payload.end());
    }
    return r;
  }();
  return c;
}

Rs16Calibration calibration() {
  std::array<double, 16> a{};
  const double deg[16] = {-15.0094, -13.0038, -10.9997, -9.0030, -7.0016, -5.0006, -2.9874, -1.0026,
                          14.9994,  13.0038,  10.9997,  9.0030,  6.9980,  5.0006,  2.9946,  1.0026};
  for (std::size_t i = 0; i < 16; ++i) a[i] = deg[i] * std::numbers::pi / 180.0;
  return make_calibration(a, 0.005, AngleSource::kDifop);
}

void set_counters(benchmark::State& state, std::uint64_t packets, std::uint64_t points) {
  state.counters["points/s"] = benchmark::Counter(static_cast<double>(points), benchmark::Counter::kIsRate);
  state.counters["slots/s"] = benchmark::Counter(static_cast<double>(packets) * 384, benchmark::Counter::kIsRate);
  state.counters["packets/s"] = benchmark::Counter(static_cast<double>(packets), benchmark::Counter::kIsRate);
  state.SetBytesProcessed(static_cast<std::int64_t>(packets * 1248));
}

void run_decode(benchmark::State& state, const std::vector<std::vector<std::uint8_t>>& packets) {
  if (packets.empty()) {
    state.SkipWithError("real capture not found (ARMAP_SHARED_DATA)");
    return;
  }
  const MsopDecoder decoder(MsopDecoderConfig{}, calibration());
  std::vector<LidarPoint> out(384);
  std::uint64_t n = 0, points = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    MsopPacket p;
    DecodeCounts c;
    decoder.decode(packets[i], p, out.data(), c);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
    points += c.points;
    ++n;
    if (++i == packets.size()) i = 0;
  }
  set_counters(state, n, points);
}

void BM_DecodeSynthetic(benchmark::State& state) {
  static const auto packets = synthetic_packets(3000);
  run_decode(state, packets);
}
BENCHMARK(BM_DecodeSynthetic);

void BM_DecodeReal(benchmark::State& state) { run_decode(state, real_capture().msop); }
BENCHMARK(BM_DecodeReal);

void BM_BlocksOnly(benchmark::State& state) {
  static const auto packets = synthetic_packets(3000);
  const MsopDecoder decoder(MsopDecoderConfig{}, calibration());
  std::vector<MsopPacket> inspected(packets.size());
  for (std::size_t k = 0; k < packets.size(); ++k) decoder.inspect(packets[k], inspected[k]);
  std::vector<LidarPoint> out(384);
  std::uint64_t n = 0, points = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    const DecodeCounts c = decoder.decode_blocks(inspected[i], 0, 12, inspected[i].header.tst_us, out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
    points += c.points;
    ++n;
    if (++i == packets.size()) i = 0;
  }
  set_counters(state, n, points);
}
BENCHMARK(BM_BlocksOnly);

void BM_Inspect(benchmark::State& state) {
  static const auto packets = synthetic_packets(3000);
  const MsopDecoder decoder(MsopDecoderConfig{}, calibration());
  std::uint64_t n = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    MsopPacket p;
    benchmark::DoNotOptimize(decoder.inspect(packets[i], p));
    benchmark::DoNotOptimize(p);
    ++n;
    if (++i == packets.size()) i = 0;
  }
  state.counters["packets/s"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Inspect);

// 40 turns of synthetic packets fed in a loop; at each wrap the header time and the counter jump
// back, which the stream treats as a break (one partial scan per lap, no allocation either).
void BM_Stream(benchmark::State& state) {
  static const auto packets = synthetic_packets(75 * 40);
  config::LidarConfig lidar;
  lidar.id = "lidar_h";
  lidar.model = "RS-16";
  std::vector<std::uint8_t> difop(1248, 0);
  {
    const std::uint8_t magic[8] = {0xA5, 0xFF, 0x00, 0x5A, 0x11, 0x11, 0x55, 0x55};
    std::memcpy(difop.data(), magic, 8);
    put_be16(difop, 8, 600);
    difop[300] = 1;
    difop[357] = 7;
    const Rs16Calibration c = calibration();
    for (std::size_t k = 0; k < 16; ++k) {
      const auto v =
          static_cast<std::uint32_t>(std::lround(std::abs(c.vertical_rad[k]) * 180.0 / std::numbers::pi * 1e4));
      difop[1165 + 3 * k] = static_cast<std::uint8_t>(v >> 16);
      difop[1166 + 3 * k] = static_cast<std::uint8_t>(v >> 8);
      difop[1167 + 3 * k] = static_cast<std::uint8_t>(v);
    }
    difop[1246] = 0x0F;
    difop[1247] = 0xF0;
  }
  auto stream = std::make_unique<Rs16Stream>(lidar, 0);
  stream->on_difop(difop);
  Scan scan;
  // Warm-up: two laps, so every circulating scan buffer has grown to a rotation.
  for (int lap = 0; lap < 2; ++lap) {
    for (const auto& p : packets) {
      stream->on_msop(p);
      while (stream->take_scan(scan)) {
      }
    }
    stream->finish();
    while (stream->take_scan(scan)) {
    }
  }
  std::uint64_t n = 0, points = 0, allocations = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    const std::uint64_t before = ::armap::test::allocation_count();
    stream->on_msop(packets[i]);
    while (stream->take_scan(scan)) points += scan.points.size();
    allocations += ::armap::test::allocation_count() - before;
    ++n;
    if (++i == packets.size()) i = 0;
  }
  set_counters(state, n, points);
  state.counters["allocs/packet"] = static_cast<double>(allocations) / static_cast<double>(n);
}
BENCHMARK(BM_Stream);

}  // namespace

BENCHMARK_MAIN();
