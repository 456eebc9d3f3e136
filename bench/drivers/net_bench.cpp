// drivers/net throughput, one core: PcapSource over a bundle-like lidar.pcap (datagrams/s, MB/s of
// payload), and UdpSource receiving loopback bursts (sendmmsg + recvmmsg, the cost of both sides
// together, so an upper bound on what receiving alone costs). The rig needs ~1500 datagrams/s for
// two RS-16 (sensors.md §1); these figures say how much headroom the source leaves.
#include <arpa/inet.h>
#include <benchmark/benchmark.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "armap/net/pcap_source.hpp"
#include "armap/net/udp_source.hpp"
#include "armap/io/pcap_writer.hpp"

namespace {

using namespace armap;

constexpr std::size_t kPayloadBytes = 1248;  // RS-16 MSOP

// 10000 MSOP-sized frames on the rig's two MSOP ports, written once per process.
const std::string& bench_pcap() {
  static const std::string path = [] {
    const std::string p =
        (std::filesystem::temp_directory_path() / ("armap-net-bench-" + std::to_string(::getpid()) + ".pcap")).string();
    io::PcapWriter writer(p);
    std::vector<std::uint8_t> payload(kPayloadBytes, 0x5A);
    for (std::uint32_t i = 0; i < 10000; ++i) {
      const std::uint16_t port = i % 2 == 0 ? 6699 : 6700;
      const io::Ipv4Address lidar{192, 168, 1, static_cast<std::uint8_t>(i % 2 == 0 ? 200 : 201)};
      writer.write(
          1'700'000'000'000'000'000 + i * 666'667LL,
          io::build_udp_frame({lidar, port}, {{192, 168, 1, 102}, port}, payload, static_cast<std::uint16_t>(i)));
    }
    writer.close();
    std::atexit([] { std::filesystem::remove(bench_pcap()); });
    return p;
  }();
  return path;
}

void BM_PcapSourceRead(benchmark::State& state) {
  const std::string& path = bench_pcap();
  std::vector<net::UdpBinding> bindings(2);
  bindings[0].port = 6699;
  bindings[1].port = 6700;
  net::DatagramBatch batch(64, 1500);
  std::uint64_t datagrams = 0;
  for (auto _ : state) {
    net::PcapSource source(path, {bindings, false, false});
    while (source.next(batch) > 0) datagrams += batch.size();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(datagrams));
  state.SetBytesProcessed(static_cast<std::int64_t>(datagrams * kPayloadBytes));
}
BENCHMARK(BM_PcapSourceRead)->Unit(benchmark::kMillisecond);

void BM_UdpSourceLoopbackBurst(benchmark::State& state) {
  const auto burst = static_cast<std::size_t>(state.range(0));
  net::UdpBinding b;
  b.label = "bench";
  b.local_ip = {127, 0, 0, 1};
  net::UdpSourceOptions options;
  options.warn = [](std::string_view) {};
  net::UdpSource source({b}, options);

  const int tx = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_in dst{};
  dst.sin_family = AF_INET;
  dst.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  dst.sin_port = htons(source.local_endpoint(0).port);
  std::vector<std::uint8_t> payload(kPayloadBytes, 0xA5);
  std::vector<iovec> iov(burst, iovec{payload.data(), payload.size()});
  std::vector<mmsghdr> msgs(burst);
  for (std::size_t i = 0; i < burst; ++i) {
    msgs[i] = {};
    msgs[i].msg_hdr.msg_name = &dst;
    msgs[i].msg_hdr.msg_namelen = sizeof dst;
    msgs[i].msg_hdr.msg_iov = &iov[i];
    msgs[i].msg_hdr.msg_iovlen = 1;
  }
  net::DatagramBatch batch(64, 1500);
  std::uint64_t received = 0;
  for (auto _ : state) {
    std::size_t sent = 0;
    while (sent < burst) {
      const int r = ::sendmmsg(tx, msgs.data() + sent, static_cast<unsigned>(burst - sent), 0);
      if (r <= 0) {
        state.SkipWithError("sendmmsg failed");
        break;
      }
      sent += static_cast<std::size_t>(r);
    }
    std::size_t got = 0;
    while (got < burst && source.wait_readable(1000)) got += source.next(batch);
    received += got;
  }
  ::close(tx);
  state.SetItemsProcessed(static_cast<std::int64_t>(received));
  state.counters["kernel_drops"] = static_cast<double>(source.stats(0).kernel_drops);
}
BENCHMARK(BM_UdpSourceLoopbackBurst)->Arg(64)->Arg(1500)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
