// Command -> result round trips between two processes on the loopback: dds_fake_daemon (the
// real DdsBridge) and a PadClient here. Every request must be answered, in order, without a
// resend, and the daemon must act exactly once per request; the p50/p99 printed here are the
// figures of daemon/dds/README.md.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "armap/daemon/dds/pad_client.hpp"
#include "armap/test/scratch_dir.hpp"
#include "child_process.hpp"

namespace armap::daemon::dds {
namespace {

using namespace std::chrono_literals;

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(DdsCommandRtt, TwoHundredRoundTripsAreEachAnsweredOnce) {
  test::ScratchDir dir("armap_dds_rtt");
  test::ChildProcess daemon({DDS_FAKE_DAEMON_EXE, "--domain", "3", "--interface", "lo", "--rate-hz", "5"},
                            dir.path("daemon.log"));
  ASSERT_TRUE(daemon.wait_for_output("ready")) << daemon.output();
  PadClient pad(3, "lo", "backpack-01");
  // The first request also waits for discovery; it is not a round trip.
  const CommandOutcome warm = pad.request({1, CommandKind::kStopSession, ""}, 10s);
  ASSERT_EQ(warm.status, CommandOutcome::Status::kAnswered) << warm.detail;

  constexpr int kTrips = 200;
  std::vector<double> rtt_ms;
  for (int i = 0; i < kTrips; ++i) {
    const std::uint64_t id = 1000 + static_cast<std::uint64_t>(i);
    const auto t0 = std::chrono::steady_clock::now();
    const CommandOutcome o = pad.request({id, CommandKind::kStopSession, ""}, 10s);
    rtt_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    ASSERT_EQ(o.status, CommandOutcome::Status::kAnswered) << "trip " << i << ": " << o.detail;
    ASSERT_EQ(o.result->request_id, id);
  }
  std::sort(rtt_ms.begin(), rtt_ms.end());
  const double p50 = rtt_ms[rtt_ms.size() / 2];
  const double p99 = rtt_ms[rtt_ms.size() * 99 / 100];
  std::printf("command->result RTT over %d trips: p50 %.3f ms, p99 %.3f ms, max %.3f ms\n", kTrips, p50, p99,
              rtt_ms.back());
  RecordProperty("rtt_p50_ms", std::to_string(p50));
  RecordProperty("rtt_p99_ms", std::to_string(p99));
  // An answer slower than the resend interval means one was lost and sent again: none may be.
  const double resend_ms = std::chrono::duration<double, std::milli>(PadClient::kResendInterval).count();
  EXPECT_LT(rtt_ms.back(), resend_ms);
  daemon.stop();
  EXPECT_EQ(count_of(daemon.output(), "acted stop request"), static_cast<std::size_t>(kTrips + 1)) << daemon.output();
}

}  // namespace
}  // namespace armap::daemon::dds
