// lidar_bindings() against the rig file of the repository (firmware_config/rig.yaml, rig.md's
// table): four bindings, MSOP before DIFOP per lidar, on host_ip or INADDR_ANY.
#include "armap/net/udp_binding.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

namespace armap::net {
namespace {

config::RigConfig repo_rig() {
  const char* src = std::getenv("ARMAP_SOURCE_DIR");
  return config::load_rig_config(std::string(src != nullptr ? src : ".") + "/firmware_config/rig.yaml");
}

TEST(LidarBindings, FollowTheRigFile) {
  const auto rig = repo_rig();
  const auto b = lidar_bindings(rig);
  ASSERT_EQ(b.size(), 4U);
  const io::Ipv4Address host{192, 168, 1, 102};
  EXPECT_EQ(b[0].label, "lidar_h/msop");
  EXPECT_EQ(b[0].port, 6699);
  EXPECT_EQ(b[1].label, "lidar_h/difop");
  EXPECT_EQ(b[1].port, 7788);
  EXPECT_EQ(b[1].role, PortRole::kDifop);
  EXPECT_EQ(b[2].label, "lidar_t/msop");
  EXPECT_EQ(b[2].port, 6700);
  EXPECT_EQ(b[3].label, "lidar_t/difop");
  EXPECT_EQ(b[3].port, 7789);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(b[i].local_ip, host);
    EXPECT_EQ(b[i].lidar_index, static_cast<int>(i / 2));
  }
  EXPECT_EQ(*b[0].expected_src_ip, (io::Ipv4Address{192, 168, 1, 200}));
  EXPECT_EQ(*b[3].expected_src_ip, (io::Ipv4Address{192, 168, 1, 201}));

  const auto any = lidar_bindings(rig, BindAddress::kAny);
  for (const auto& a : any) EXPECT_EQ(a.local_ip, (io::Ipv4Address{0, 0, 0, 0}));
}

TEST(LidarBindings, RejectABadAddressNamingTheKey) {
  auto rig = repo_rig();
  rig.lidars[1].host_ip = "192.168.1.1O2";
  try {
    lidar_bindings(rig);
    FAIL() << "accepted a bad host_ip";
  } catch (const config::RigConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("lidars[1].host_ip"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace armap::net
