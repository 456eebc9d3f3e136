// Time-server driver costs: frame decoding, "µs since PPS" -> TST per pulse, and the UNIX-socket
// transport's send + batched receive (the stand-in for SocketCAN on machines without CAN).
// The rig's bus carries ~102 frames/s (rig.md "Rates and sizes"); these figures say how much
// headroom one core has.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "armap/timeserver/pps_offset_tst.hpp"
#include "armap/timeserver/ts_codec.hpp"
#include "armap/timeserver/unix_can_transport.hpp"

namespace {

using namespace armap;
using namespace armap::timeserver;

// One second of the bus: PPS, status, 100 pulses, one camera answer.
std::vector<struct can_frame> one_second(TstUs second_tst_us, std::uint32_t first_seq) {
  const TsIds ids;
  std::vector<struct can_frame> frames;
  frames.push_back(encode_ts_frame(PpsEvent{second_tst_us}, ids));
  frames.push_back(encode_ts_frame(StatusEvent{0x0D, 12, 600}, ids));
  for (std::uint32_t n = 0; n < 100; ++n)
    frames.push_back(encode_ts_frame(ImuPulseEvent{first_seq + n, n * 10000}, ids));
  frames.push_back(encode_ts_frame(CamFiredEvent{3, 0x0F, 512345}, ids));
  return frames;
}

void BM_DecodeFrames(benchmark::State& state) {
  const TsIds ids;
  const std::vector<struct can_frame> frames = one_second(1'778'578'200'000'000, 0);
  std::uint64_t ok = 0;
  for (auto _ : state) {
    for (const struct can_frame& f : frames) {
      const TsDecodeResult r = decode_ts_frame(f, ids);
      ok += r.ok();
      benchmark::DoNotOptimize(r);
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * frames.size()));
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * frames.size()), benchmark::Counter::kIsRate);
  benchmark::DoNotOptimize(ok);
}
BENCHMARK(BM_DecodeFrames);

void BM_ResolvePulses(benchmark::State& state) {
  PpsOffsetResolver r(100);
  TstUs second = 1'778'578'200'000'000;
  HostNs host = 1'000'000'000;
  std::uint32_t seq = 0;
  for (auto _ : state) {
    r.on_pps(PpsEvent{second}, host);
    for (std::uint32_t n = 0; n < 100; ++n) {
      benchmark::DoNotOptimize(r.on_imu_pulse(ImuPulseEvent{seq++, n * 10000}, host + n * 10'000'000LL));
    }
    second += kUsPerSecond;
    host += kNsPerSecond;
  }
  state.counters["pulses/s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * 100), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ResolvePulses);

// Send a burst of frames, then receive them in one batched call (recvmmsg). Bursts of 8 stay under
// net.unix.max_dgram_qlen (10), so no send is refused.
void BM_UnixTransportRoundTrip(benchmark::State& state) {
  const std::string base = "@armap-bench-" + std::to_string(::getpid());
  UnixCanTransport a({base + "-a", base + "-b", "can0", 0});
  UnixCanTransport b({base + "-b", base + "-a", "can0", 0});
  const struct can_frame f = encode_ts_frame(ImuPulseEvent{1, 10000}, TsIds{});
  ReceivedCanFrame out[8];
  std::uint64_t moved = 0;
  for (auto _ : state) {
    for (int i = 0; i < 8; ++i) a.send(f);
    moved += b.receive(out);
  }
  if (moved != static_cast<std::uint64_t>(state.iterations()) * 8) state.SkipWithError("frames lost or refused");
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(moved), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_UnixTransportRoundTrip);

}  // namespace

BENCHMARK_MAIN();
