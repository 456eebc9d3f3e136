// Where the replay may send (local_addresses.hpp) and the rigs it derives (replay_rig.hpp), on
// interface lists written out here, so every case is covered on any machine.
#include <gtest/gtest.h>

#include "armap/config/shipped_files.hpp"
#include "armap/replay/local_addresses.hpp"
#include "armap/replay/replay_rig.hpp"

namespace armap::replay {
namespace {

io::Ipv4Address ip(const char* text) {
  io::Ipv4Address a{};
  EXPECT_TRUE(io::parse_ipv4(text, a)) << text;
  return a;
}

InterfaceAddress iface(const char* name, const char* address, int prefix, bool loopback) {
  return {name, ip(address), prefix, loopback, true};
}

config::RigConfig default_rig() { return config::load_rig_config(config::default_rig_path()); }

const std::vector<InterfaceAddress> kDesk = {iface("lo", "127.0.0.1", 8, true), iface("eth0", "10.1.2.3", 24, false)};

TEST(ReplayAddresses, AreEveryLidarAndHostAddressOnce) {
  EXPECT_EQ(format_addresses(replay_addresses(default_rig())), "192.168.1.200, 192.168.1.201, 192.168.1.102");
}

TEST(LocalAddresses, ExactAddressesOfUpInterfacesAndTheWholeLoopbackNet) {
  std::vector<InterfaceAddress> ifs = kDesk;
  EXPECT_TRUE(is_local(ip("10.1.2.3"), ifs));
  EXPECT_FALSE(is_local(ip("10.1.2.4"), ifs)) << "a /24 on eth0 makes only its own address local";
  EXPECT_TRUE(is_local(ip("127.0.1.2"), ifs));
  ifs[1].up = false;
  EXPECT_FALSE(is_local(ip("10.1.2.3"), ifs)) << "an interface that is down holds no usable address";
  EXPECT_FALSE(is_local(ip("127.0.0.1"), {})) << "a fresh namespace's lo is down";
}

TEST(DestinationRule, LoopbackNetAndLoopbackInterfacesAndOurOwnNamespaceOnly) {
  const std::vector<InterfaceAddress> made_for_replay = {iface("lo", "127.0.0.1", 8, true),
                                                         iface("lo", "192.168.1.102", 32, true)};
  const std::vector<InterfaceAddress> backpack = {iface("lo", "127.0.0.1", 8, true),
                                                  iface("eth0", "192.168.1.102", 24, false)};
  EXPECT_FALSE(destination_refusal(ip("127.0.0.1"), kDesk, false));
  EXPECT_FALSE(destination_refusal(ip("192.168.1.102"), made_for_replay, false));
  EXPECT_FALSE(destination_refusal(ip("192.168.1.102"), backpack, true)) << "a namespace we made is ours";
  const auto refused = destination_refusal(ip("192.168.1.102"), backpack, false);
  ASSERT_TRUE(refused);
  EXPECT_NE(refused->find("interface eth0 of this machine's own network"), std::string::npos) << *refused;
  const auto absent = destination_refusal(ip("192.168.1.102"), kDesk, false);
  ASSERT_TRUE(absent);
  EXPECT_NE(absent->find("not an address of this network namespace"), std::string::npos) << *absent;
}

TEST(NetworkPlan, IntoARunningDaemonMissingAddressesAreRefusedWithWhatToDo) {
  const NetworkPlan p = plan_network(default_rig(), kDesk, false);
  EXPECT_EQ(p.choice, NetworkChoice::kRefuse);
  EXPECT_EQ(format_addresses(p.missing), "192.168.1.200, 192.168.1.201, 192.168.1.102");
  for (const char* words : {"192.168.1.200, 192.168.1.201, 192.168.1.102", "are not assigned", "unshare -n",
                            "ip addr add 192.168.1.201/32 dev lo", "--loopback-rig", "--with-daemon"}) {
    EXPECT_NE(p.reason.find(words), std::string::npos) << words << " in: " << p.reason;
  }
}

TEST(NetworkPlan, WithTheDaemonMissingAddressesMakeANamespace) {
  const NetworkPlan p = plan_network(default_rig(), kDesk, true);
  EXPECT_EQ(p.choice, NetworkChoice::kCreateNamespace);
  EXPECT_EQ(p.missing.size(), 3u);
}

TEST(NetworkPlan, AddressesOnARealInterfaceAreRefusedEvenWhenAllAreThere) {
  const std::vector<InterfaceAddress> ifs = {
      iface("lo", "127.0.0.1", 8, true), iface("eth0", "192.168.1.102", 24, false),
      iface("eth0", "192.168.1.200", 24, false), iface("eth0", "192.168.1.201", 24, false)};
  const NetworkPlan p = plan_network(default_rig(), ifs, false);
  EXPECT_EQ(p.choice, NetworkChoice::kRefuse);
  EXPECT_TRUE(p.missing.empty());
  EXPECT_NE(p.reason.find("eth0"), std::string::npos) << p.reason;
  EXPECT_EQ(plan_network(default_rig(), ifs, true).choice, NetworkChoice::kCreateNamespace);
}

TEST(NetworkPlan, TheLoopbackRigPlaysEverywhere) {
  const NetworkPlan p = plan_network(loopback_rig(default_rig()), {iface("lo", "127.0.0.1", 8, true)}, false);
  EXPECT_EQ(p.choice, NetworkChoice::kCurrent) << p.reason;
}

TEST(ReplayRig, TheLoopbackRigMovesOnlyTheAddresses) {
  const config::RigConfig rig = default_rig();
  const config::RigConfig lo = loopback_rig(rig);
  ASSERT_EQ(lo.lidars.size(), 2u);
  EXPECT_EQ(lo.lidars[0].lidar_ip, "127.0.1.1");
  EXPECT_EQ(lo.lidars[1].lidar_ip, "127.0.1.2");
  EXPECT_EQ(lo.lidars[1].host_ip, "127.0.0.1");
  EXPECT_EQ(lo.lidars[1].msop_port, rig.lidars[1].msop_port);
  EXPECT_EQ(lo.imu.device, rig.imu.device);
}

TEST(ReplayRig, TheDaemonsRigForARunReadsBackFromItsFile) {
  const DaemonRigPaths p = daemon_rig_paths("/tmp/armap-replay-abc", "/srv/out/session-1/", 4242);
  EXPECT_EQ(p.imu_link, "/tmp/armap-replay-abc/armap-imu");
  EXPECT_EQ(p.can_address, "@armap-can-4242");
  EXPECT_EQ(p.time_server_address, "@armap-ts-4242");
  EXPECT_EQ(p.bundle_root, "/srv/out");
  const config::RigConfig rig = daemon_rig(default_rig(), p);
  const config::RigConfig back = config::parse_rig_config(config::emit_rig_yaml(rig), "derived");
  EXPECT_EQ(back.imu.device, p.imu_link);
  EXPECT_EQ(back.time_server.transport, config::CanTransportKind::kUnix);
  EXPECT_EQ(back.time_server.unix_address, "@armap-can-4242");
  EXPECT_EQ(back.time_server.unix_peer_address, "@armap-ts-4242");
  EXPECT_EQ(back.camera.backend, config::CameraBackendKind::kDirectory);
  EXPECT_EQ(back.camera.directory, "/tmp/armap-replay-abc/camera-stage");
  EXPECT_EQ(back.daemon.bundle_root, "/srv/out");
  EXPECT_TRUE(back.daemon.lock_memory) << "the daemon's own settings stay; it logs what the system refuses";
  EXPECT_EQ(back.daemon.threads.lidar_receive.rt_priority, default_rig().daemon.threads.lidar_receive.rt_priority);
  EXPECT_EQ(back.lidars[0].lidar_ip, "192.168.1.200");
}

}  // namespace
}  // namespace armap::replay
