// Xbus parse throughput: the framer (core/io) plus the MTData2 parser and the ImuSample step,
// on the real einride captures (MTi-G-710, mixed formats, 140-230 byte messages) and on messages
// with the rig's six outputs (~70 bytes, rig.md "Rates and sizes"). Bytes are pushed in 256-byte
// chunks as serial reads deliver them. Reports MB/s, messages/s and heap allocations per
// message (a counting global allocator).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

#include "armap/xsens/emulator/mtdata2_writer.hpp"
#include "armap/xsens/imu_sample_from_mtdata2.hpp"
#include "armap/xsens/mtdata2_parser.hpp"
#include "armap/io/xbus_framer.hpp"
#include "armap/io/xbus_message.hpp"
#include "armap/test/counting_allocator.hpp"

namespace {

using namespace armap;
using namespace armap::xsens;

std::vector<std::uint8_t> real_captures() {
  std::vector<std::uint8_t> all;
  const char* shared = std::getenv("ARMAP_SHARED_DATA");
  const std::filesystem::path base =
      std::filesystem::path(shared ? shared : ARMAP_DEFAULT_SHARED_DATA) / "xsens-mtig710-einride";
  for (int set = 1; set <= 5; ++set) {
    std::ifstream in(base / std::to_string(set) / "output.bin", std::ios::binary);
    all.insert(all.end(), std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return all;
}

std::vector<std::uint8_t> rig_messages(std::size_t n) {
  OutputConfiguration outputs;
  for (std::uint16_t id : {0x1020, 0x1060, 0x2010, 0x4020, 0x8020, 0xE020}) {
    outputs.entries[outputs.count++] = {id, kRateEveryMessage};
  }
  Mtdata2Values v;
  v.quaternion.value = {0.9, 0.1, -0.2, 0.3};
  v.acceleration_m_s2.value = {0.1, -0.2, 9.8};
  v.rate_of_turn_rad_s.value = {0.01, 0.02, -0.03};
  std::vector<std::uint8_t> stream, payload;
  for (std::size_t i = 0; i < n; ++i) {
    v.packet_counter = static_cast<std::uint16_t>(i);
    v.sample_time_fine = static_cast<std::uint32_t>(100 * i);
    emulator::write_mtdata2(outputs, v, payload);
    io::xbus_encode_append(stream, 0x36, payload);
  }
  return stream;
}

void run(benchmark::State& state, const std::vector<std::uint8_t>& bytes) {
  if (bytes.empty()) {
    state.SkipWithError("no input (ARMAP_SHARED_DATA/xsens-mtig710-einride absent?)");
    return;
  }
  io::XbusFramer framer;
  io::XbusMessage msg;
  msg.payload.reserve(io::kXbusMaxPayload);
  Mtdata2Values values;
  ImuSample sample;
  std::uint64_t messages = 0, samples = 0, allocations = 0;
  bool warm = false;
  for (auto _ : state) {
    const std::uint64_t before = ::armap::test::allocation_count();
    for (std::size_t off = 0; off < bytes.size(); off += 256) {
      framer.push(std::span(bytes).subspan(off, std::min<std::size_t>(256, bytes.size() - off)));
      while (framer.next(msg)) {
        const Mtdata2Result r = parse_mtdata2(msg.payload, values);
        benchmark::DoNotOptimize(r);
        if (imu_sample_from_mtdata2(values, 0, sample).ok()) ++samples;
        ++messages;
      }
    }
    if (warm) allocations += ::armap::test::allocation_count() - before;
    warm = true;
  }
  benchmark::DoNotOptimize(sample);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
  state.counters["messages/s"] = benchmark::Counter(static_cast<double>(messages), benchmark::Counter::kIsRate);
  state.counters["allocs/msg"] =
      static_cast<double>(allocations) / static_cast<double>(std::max<std::uint64_t>(messages, 1));
  state.counters["rig_samples"] = static_cast<double>(samples);
  state.counters["bytes/msg"] = static_cast<double>(state.iterations() * bytes.size()) /
                                static_cast<double>(std::max<std::uint64_t>(messages, 1));
}

void BM_XbusParse_RealCaptures(benchmark::State& state) {
  static const auto bytes = real_captures();
  run(state, bytes);
}
BENCHMARK(BM_XbusParse_RealCaptures);

void BM_XbusParse_RigOutputs(benchmark::State& state) {
  static const auto bytes = rig_messages(10000);
  run(state, bytes);
}
BENCHMARK(BM_XbusParse_RigOutputs);

// The parser alone on one rig message (no framing).
void BM_Mtdata2Parse_RigMessage(benchmark::State& state) {
  static const auto bytes = rig_messages(1);
  const std::span<const std::uint8_t> payload(bytes.data() + 4, bytes.size() - 5);
  Mtdata2Values values;
  for (auto _ : state) {
    const auto r = parse_mtdata2(payload, values);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(values);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * payload.size()));
}
BENCHMARK(BM_Mtdata2Parse_RigMessage);

}  // namespace

BENCHMARK_MAIN();
