// SecurityMonitor's reading of Cyclone's messages (security_monitor.hpp): the refusals it counts,
// once per participant, and what it leaves alone. The messages are Cyclone 0.10's, as measured in
// tests/daemon/dds_security_test.py's runs.
#include <gtest/gtest.h>

#include "armap/daemon/dds/security_monitor.hpp"

namespace armap::daemon::dds {
namespace {

TEST(SecurityMonitor, ClassifiesCyclonesRefusals) {
  const auto unauthenticated = classify_security_message(
      "Non secure remote writer 110a0b6:63aeb2cb:ff60cbf2:3c2 is not allowed.connect_proxy_writer_with_reader (pwr "
      "110a0b6:63aeb2cb:ff60cbf2:3c2) with (rd 8dfc9453:5b12204c:7d3f0fbc:3c7) not allowed by security\n");
  ASSERT_TRUE(unauthenticated);
  EXPECT_EQ(unauthenticated->peer, "110a0b6:63aeb2cb:ff60cbf2");
  EXPECT_NE(unauthenticated->reason.find("without DDS Security"), std::string::npos);

  const auto handshake = classify_security_message(
      "Begin handshake reply failed: Certificate not valid: error: certificate signature failure; subject: "
      "/CN=armap-pad backpack-01/O=armap(code: 200)\n");
  ASSERT_TRUE(handshake);
  EXPECT_NE(handshake->reason.find("certificate signature failure"), std::string::npos);

  // An authenticated participant leaving, and discovery's ordinary chatter: no refusal.
  EXPECT_FALSE(classify_security_message("SPDP ST3 de8d3951:c1b14c56:67e861e2:1c1 not allowed"));
  EXPECT_FALSE(classify_security_message("match_proxy_writer_with_readers(pwr de8d3951:c1b137c5:74a9759f:3c2)"));
  EXPECT_FALSE(classify_security_message(""));
}

TEST(SecurityMonitor, CountsAParticipantOnceAndKeepsCyclonesWarnings) {
  SecurityMonitor& m = SecurityMonitor::instance();  // not installed: fed by hand
  std::vector<std::string> lines;
  m.take_lines(lines);
  lines.clear();
  const std::uint64_t before = m.refused_participants();
  for (const char* endpoint : {"3c2", "4c2", "200c2"}) {
    m.on_message(std::string("Non secure remote writer 1a:2b:3c:") + endpoint + " is not allowed.", false);
  }
  m.on_message("some discovery line", false);
  m.on_message("ddsi_udp_conn_write to udp/127.0.0.1:7410 failed with retcode -1\n", true);
  EXPECT_EQ(m.refused_participants(), before + 1);
  m.take_lines(lines);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "DDS Security refused participant 1a:2b:3c: a participant without DDS Security tried to match our endpoints");
  EXPECT_EQ(lines[1], "cyclone: ddsi_udp_conn_write to udp/127.0.0.1:7410 failed with retcode -1");
}

}  // namespace
}  // namespace armap::daemon::dds
