// UdpSource on real sockets over loopback (127.0.0.1 only): bursts sent with sendmmsg, order,
// kernel timestamps, several ports, truncation, receive-buffer sizing and the drop counter.
#include "armap/net/udp_source.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "armap/net/net_error.hpp"
#include "loopback_sender.hpp"
#include "received.hpp"

namespace armap::net {
namespace {

using test::LoopbackSender;
using test::numbered_payload;
using test::realtime_ns;
using test::sequence_of;

constexpr io::Ipv4Address kLoopback{127, 0, 0, 1};
constexpr std::size_t kRs16PacketBytes = 1248;  // MSOP and DIFOP (sensors.md §1)

UdpBinding loopback_binding(const std::string& label, PortRole role = PortRole::kMsop) {
  UdpBinding b;
  b.label = label;
  b.local_ip = kLoopback;
  b.port = 0;  // ephemeral: tests run in parallel and must not collide
  b.role = role;
  return b;
}

UdpSourceOptions quiet_options() {
  UdpSourceOptions o;
  o.warn = [](std::string_view) {};
  return o;
}

std::vector<std::vector<std::uint8_t>> numbered(std::uint32_t first, std::size_t count, std::size_t size) {
  std::vector<std::vector<std::uint8_t>> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(numbered_payload(first + static_cast<std::uint32_t>(i), size));
  return out;
}

// 1500 RS-16-sized datagrams (about one second of both lidars) sent in one burst before the
// receiver reads anything: all arrive, in order, intact, with kernel timestamps between the
// start of the burst and the read, never decreasing.
TEST(UdpSource, BurstOf1500ArrivesInOrderWithKernelTimestamps) {
  UdpSourceOptions options = quiet_options();
  options.receive_buffer_bytes = 8 << 20;  // the rig's daemon.udp_receive_buffer_bytes
  UdpSource source({loopback_binding("burst")}, options);
  LoopbackSender sender;
  const auto payloads = numbered(0, 1500, kRs16PacketBytes);

  const HostNs before_ns = realtime_ns();
  ASSERT_EQ(sender.send_burst(source.local_endpoint(0).port, payloads), payloads.size());
  const auto got = test::drain(source, payloads.size());
  const HostNs after_ns = realtime_ns();

  const SocketStats& st = source.stats(0);
  // Whatever the buffer, nothing may vanish unaccounted: received + counted drops = sent.
  EXPECT_EQ(got.size() + st.kernel_drops, payloads.size());
  if (!source.receive_buffer(0).short_of_request()) {
    // 8 MiB holds the whole burst (1500 x ~2.3 KiB of kernel truesize), so nothing may drop.
    EXPECT_EQ(got.size(), payloads.size());
    EXPECT_EQ(st.kernel_drops, 0U);
  }
  HostNs previous_ns = before_ns;
  std::uint32_t previous_seq = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const auto& d = got[i];
    const std::uint32_t seq = sequence_of(d.payload);
    if (i > 0) {
      ASSERT_GT(seq, previous_seq) << "datagram " << i << " out of order";
    }
    previous_seq = seq;
    ASSERT_EQ(d.payload, payloads[seq]) << "datagram " << seq << " corrupted";
    EXPECT_FALSE(d.truncated());
    EXPECT_EQ(d.src, sender.endpoint());
    EXPECT_EQ(d.dst, source.local_endpoint(0));
    EXPECT_EQ(d.binding, 0);
    // The kernel stamps on arrival at the socket: after the burst began, before we read it (a
    // wrong clock, CLOCK_MONOTONIC or microseconds, misses this window by years).
    EXPECT_GE(d.host_ns, previous_ns) << "timestamp went backwards at datagram " << i;
    EXPECT_LE(d.host_ns, after_ns);
    previous_ns = d.host_ns;
  }
  EXPECT_EQ(st.datagrams, got.size());
  EXPECT_EQ(st.bytes, got.size() * kRs16PacketBytes);
  EXPECT_EQ(st.missing_timestamps, 0U);
  EXPECT_EQ(st.receive_errors, 0U);
}

// The rig's four ports (MSOP and DIFOP of two lidars), datagrams interleaved across them: each
// arrives on its own binding with the right destination, in order per binding.
TEST(UdpSource, FourPortsEachKeepTheirDatagrams) {
  UdpSource source({loopback_binding("lidar_h/msop"), loopback_binding("lidar_h/difop", PortRole::kDifop),
                    loopback_binding("lidar_t/msop"), loopback_binding("lidar_t/difop", PortRole::kDifop)},
                   quiet_options());
  ASSERT_EQ(source.fds().size(), 4U);
  LoopbackSender sender;
  constexpr std::uint32_t kPerPort = 50;
  for (std::uint32_t i = 0; i < kPerPort; ++i) {
    for (std::uint32_t port = 0; port < 4; ++port) {
      // Sequence = port * 1000 + i, so the payload names the port it was sent to.
      sender.send_one(source.local_endpoint(port).port, numbered_payload(port * 1000 + i, 100 + port));
    }
  }
  const auto got = test::drain(source, 4 * kPerPort);
  ASSERT_EQ(got.size(), 4 * kPerPort);
  std::vector<std::uint32_t> next_seq(4, 0);
  for (const auto& d : got) {
    ASSERT_LT(d.binding, 4);
    const std::uint32_t seq = sequence_of(d.payload);
    EXPECT_EQ(seq / 1000, d.binding) << "datagram sent to port " << seq / 1000 << " arrived on " << d.binding;
    EXPECT_EQ(seq % 1000, next_seq[d.binding]++) << "out of order on binding " << d.binding;
    EXPECT_EQ(d.payload.size(), 100U + d.binding);
    EXPECT_EQ(d.dst, source.local_endpoint(d.binding));
  }
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(source.stats(i).datagrams, kPerPort);
}

// INADDR_ANY (BindAddress::kAny): the destination address still comes from IP_PKTINFO.
TEST(UdpSource, AnyAddressReportsTheRealDestination) {
  UdpBinding b = loopback_binding("any");
  b.local_ip = {0, 0, 0, 0};
  UdpSource source({b}, quiet_options());
  LoopbackSender sender;
  sender.send_one(source.local_endpoint(0).port, numbered_payload(7, 64));
  const auto got = test::drain(source, 1);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].dst.ip, kLoopback);
  EXPECT_EQ(got[0].dst.port, source.local_endpoint(0).port);
}

// A datagram larger than the batch slot is flagged with its real length, the stored prefix is
// intact, and the next datagram is unaffected.
TEST(UdpSource, OversizedDatagramIsReportedTruncated) {
  UdpSource source({loopback_binding("trunc")}, quiet_options());
  LoopbackSender sender;
  const auto big = numbered_payload(1, 2000);
  const auto normal = numbered_payload(2, kRs16PacketBytes);
  sender.send_burst(source.local_endpoint(0).port, {big, normal});
  const auto got = test::drain(source, 2, 1000, 8, kRs16PacketBytes);
  ASSERT_EQ(got.size(), 2U);
  EXPECT_TRUE(got[0].truncated());
  EXPECT_EQ(got[0].wire_size, 2000U);
  ASSERT_EQ(got[0].payload.size(), kRs16PacketBytes);
  EXPECT_TRUE(std::equal(got[0].payload.begin(), got[0].payload.end(), big.begin()));
  EXPECT_FALSE(got[1].truncated());
  EXPECT_EQ(got[1].payload, normal);
  EXPECT_EQ(source.stats(0).truncated, 1U);
}

// next() fills at most the batch's capacity and loses nothing between calls.
TEST(UdpSource, SmallBatchesDeliverEverything) {
  UdpSource source({loopback_binding("small")}, quiet_options());
  LoopbackSender sender;
  const auto payloads = numbered(0, 100, 200);
  sender.send_burst(source.local_endpoint(0).port, payloads);
  DatagramBatch batch(7, 1500);
  std::vector<test::Received> got;
  while (got.size() < payloads.size() && source.wait_readable(1000)) {
    const std::size_t n = source.next(batch);
    EXPECT_LE(n, 7U);
    test::append(batch, got);
  }
  ASSERT_EQ(got.size(), payloads.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i].payload, payloads[i]);
}

TEST(UdpSource, NothingWaitingIsZeroNotEnd) {
  UdpSource source({loopback_binding("idle")}, quiet_options());
  DatagramBatch batch;
  EXPECT_EQ(source.next(batch), 0U);
  EXPECT_FALSE(source.end_of_stream());
  EXPECT_TRUE(source.is_live());
  EXPECT_FALSE(source.wait_readable(20));
}

// Unprivileged path: a request above net.core.rmem_max is capped by the kernel, and the warning
// says so and names the sysctl to raise.
TEST(UdpSource, ReceiveBufferAboveRmemMaxWarns) {
  const auto rmem_max = read_rmem_max();
  if (!rmem_max) GTEST_SKIP() << "/proc/sys/net/core/rmem_max not readable";
  std::vector<std::string> warnings;
  UdpSourceOptions options;
  options.receive_buffer_bytes = *rmem_max * 4;
  options.try_force_receive_buffer = false;
  options.warn = [&](std::string_view w) { warnings.emplace_back(w); };
  UdpSource source({loopback_binding("lidar_h/msop")}, options);
  const ReceiveBufferReport& r = source.receive_buffer(0);
  EXPECT_FALSE(r.forced);
  EXPECT_TRUE(r.short_of_request());
  // socket(7): the kernel doubles the (capped) value. rmem_max is machine-wide, so compare only if
  // nobody changed it while the socket was set up.
  if (read_rmem_max() == rmem_max) {
    EXPECT_EQ(r.kernel_bytes, 2 * *rmem_max);
  }
  ASSERT_EQ(warnings.size(), 1U);
  EXPECT_EQ(source.warnings(), warnings);
  EXPECT_NE(warnings[0].find("lidar_h/msop"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("net.core.rmem_max"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("sysctl -w net.core.rmem_max=" + std::to_string(*rmem_max * 4)), std::string::npos)
      << warnings[0];
}

// Privileged path (CAP_NET_ADMIN, e.g. root in CI): SO_RCVBUFFORCE grants the request past
// rmem_max and no warning is issued.
TEST(UdpSource, ReceiveBufferForcedPastRmemMaxWhenPermitted) {
  const auto rmem_max = read_rmem_max();
  if (!rmem_max) GTEST_SKIP() << "/proc/sys/net/core/rmem_max not readable";
  std::vector<std::string> warnings;
  UdpSourceOptions options;
  options.receive_buffer_bytes = *rmem_max * 4;
  options.warn = [&](std::string_view w) { warnings.emplace_back(w); };
  UdpSource source({loopback_binding("forced")}, options);
  const ReceiveBufferReport& r = source.receive_buffer(0);
  if (!r.forced) {
    EXPECT_EQ(warnings.size(), 1U);
    GTEST_SKIP() << "SO_RCVBUFFORCE not permitted (no CAP_NET_ADMIN): the warning path is what runs here";
  }
  EXPECT_FALSE(r.short_of_request());
  EXPECT_EQ(r.kernel_bytes, 2 * options.receive_buffer_bytes);
  EXPECT_TRUE(warnings.empty());
}

// A tiny buffer overflows under a burst; SO_RXQ_OVFL's count, delivered with the next datagram
// that fits, accounts for every datagram that did not arrive.
TEST(UdpSource, KernelDropsAreCounted) {
  UdpSourceOptions options = quiet_options();
  options.receive_buffer_bytes = 4096;  // the kernel's floor is ~4.6 kB: a few datagrams
  options.try_force_receive_buffer = false;
  UdpSource source({loopback_binding("tiny")}, options);
  LoopbackSender sender;
  const auto payloads = numbered(0, 200, kRs16PacketBytes);
  sender.send_burst(source.local_endpoint(0).port, payloads);
  auto got = test::drain(source, payloads.size(), 200);
  ASSERT_LT(got.size(), payloads.size()) << "a 4 kB buffer held a 250 kB burst?";
  // One more datagram into the now empty buffer carries the drop count of the burst.
  sender.send_one(source.local_endpoint(0).port, numbered_payload(9999, 16));
  const auto last = test::drain(source, 1);
  ASSERT_EQ(last.size(), 1U);
  EXPECT_EQ(sequence_of(last[0].payload), 9999U);
  EXPECT_EQ(got.size() + source.stats(0).kernel_drops, payloads.size());
  // What did arrive is still in order.
  for (std::size_t i = 1; i < got.size(); ++i) EXPECT_GT(sequence_of(got[i].payload), sequence_of(got[i - 1].payload));
}

TEST(UdpSource, BindErrorsNameTheBindingAndTheCause) {
  UdpBinding b = loopback_binding("lidar_h/msop");
  b.local_ip = {192, 0, 2, 1};  // TEST-NET-1: never configured on this machine's interfaces
  b.port = 6699;
  try {
    UdpSource source({b}, quiet_options());
    FAIL() << "bound an address this host does not have";
  } catch (const NetError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("lidar_h/msop: bind 192.0.2.1:6699"), std::string::npos) << what;
    EXPECT_NE(what.find("BindAddress::kAny"), std::string::npos) << what;
  }
  EXPECT_THROW(UdpSource({}, quiet_options()), NetError);
}

// SO_REUSEADDR: a restarted daemon rebinds the port at once.
TEST(UdpSource, PortCanBeReboundAfterClose) {
  std::uint16_t port = 0;
  {
    UdpSource first({loopback_binding("first")}, quiet_options());
    port = first.local_endpoint(0).port;
  }
  UdpBinding b = loopback_binding("again");
  b.port = port;
  UdpSource second({b}, quiet_options());
  EXPECT_EQ(second.local_endpoint(0).port, port);
}

}  // namespace
}  // namespace armap::net
