// fastdds_state_reader [--domain N] [--timeout-s S]: subscribes to armap/state with Fast DDS
// (reliable, transient-local, keep-last 1: the daemon's QoS, daemon/dds/qos.hpp), takes the
// first sample and prints its decoded fields as one JSON document; exit 1 when none arrives in
// time. The types are fastddsgen's from proto/armap.idl, so this reads what Cyclone wrote through
// another vendor's code generator, serializer and discovery.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <nlohmann/json.hpp>

#include "armapPubSubTypes.h"

// Under ASan (scripts/sanitizers.sh) one check is off in this program, and only here: Debian's
// libfastrtps 2.9 allocates a StatisticsReaderImpl (64 bytes) and frees it, inside the library,
// through RTPSReader's sized delete of 56 bytes when the participant deletes its entities; ASan's
// new/delete interceptors see that mismatch though neither call is ours (the known Fast DDS / ROS 2
// report, ros2/rclcpp#2220, whose CI sets the same option). Every other check stays on, and the
// rest of the suite keeps new_delete_type_mismatch on.
extern "C" const char* __asan_default_options();  // NOLINT(bugprone-reserved-identifier)
extern "C" const char* __asan_default_options() { return "new_delete_type_mismatch=0"; }

namespace {

namespace fdds = eprosima::fastdds::dds;

struct Options {
  unsigned domain = 0;
  double timeout_s = 20.0;
};

// Two options, both plain numbers; anything else is a usage error (exit 2).
bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; i += 2) {
    const std::string name = argv[i];
    if (i + 1 >= argc) return false;
    char* end = nullptr;
    if (name == "--domain") {
      o.domain = static_cast<unsigned>(std::strtoul(argv[i + 1], &end, 10));
    } else if (name == "--timeout-s") {
      o.timeout_s = std::strtod(argv[i + 1], &end);
    } else {
      return false;
    }
    if (end == argv[i + 1] || *end != '\0') return false;
  }
  return true;
}

nlohmann::json to_json(const armap_msg::DaemonState& s) {
  nlohmann::json lidars = nlohmann::json::array();
  for (const armap_msg::LidarHealth& l : s.lidars()) {
    lidars.push_back({{"id", l.id().to_string()},
                      {"packets_per_s", l.packets_per_s()},
                      {"datagrams_received", l.datagrams_received()},
                      {"drops_kernel", l.drops().kernel()},
                      {"sync", static_cast<int>(l.sync())},
                      {"lost_packets", l.lost_packets()}});
  }
  nlohmann::json guidance = nlohmann::json::array();
  for (const armap_msg::GuidanceEntry& g : s.guidance()) {
    guidance.push_back(
        {{"flag", static_cast<int>(g.flag())}, {"reason", g.reason().to_string()}, {"since_host_ns", g.since_host_ns()}});
  }
  return {{"rig_name", s.rig_name().to_string()},
          {"seq", s.seq()},
          {"host_time_ns", s.host_time_ns()},
          {"session", static_cast<int>(s.session())},
          {"bundle_path", s.bundle_path().to_string()},
          {"disk_free_bytes", s.disk_free_bytes()},
          {"lidars", lidars},
          {"imu", {{"state", static_cast<int>(s.imu().state())}, {"samples_per_s", s.imu().samples_per_s()}}},
          {"time_sync", {{"gnss_locked", s.time_sync().gnss_locked()}, {"satellites", s.time_sync().satellites()}}},
          {"odometry", {{"sweeps", s.odometry().sweeps()}, {"filter", static_cast<int>(s.odometry().filter())}}},
          {"guidance", guidance}};
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse(argc, argv, o)) {
    std::fprintf(stderr, "usage: fastdds_state_reader [--domain N] [--timeout-s S]\n");
    return 2;
  }
  fdds::DomainParticipantFactory* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* participant = factory->create_participant(o.domain, fdds::PARTICIPANT_QOS_DEFAULT);
  if (participant == nullptr) {
    std::fprintf(stderr, "fastdds_state_reader: create_participant failed\n");
    return 1;
  }
  fdds::TypeSupport type(new armap_msg::DaemonStatePubSubType());
  type.register_type(participant);  // as "armap_msg::DaemonState", Cyclone's name for it
  fdds::Topic* topic = participant->create_topic("armap/state", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Subscriber* subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 1;
  fdds::DataReader* reader = topic == nullptr || subscriber == nullptr
                                 ? nullptr
                                 : subscriber->create_datareader(topic, qos);
  int status = 1;
  if (reader == nullptr) {
    std::fprintf(stderr, "fastdds_state_reader: could not create the topic or reader\n");
  } else {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.timeout_s);
    armap_msg::DaemonState state;
    fdds::SampleInfo info;
    bool got = false;
    while (!got && std::chrono::steady_clock::now() < deadline) {
      if (reader->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 100'000'000)) &&
          reader->take_next_sample(&state, &info) == ReturnCode_t::RETCODE_OK && info.valid_data) {
        got = true;
      }
    }
    if (got) {
      std::printf("%s\n", to_json(state).dump(2).c_str());
      status = 0;
    } else {
      std::fprintf(stderr, "fastdds_state_reader: no DaemonState on armap/state in domain %u within %g s\n", o.domain,
                   o.timeout_s);
    }
  }
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return status;
}
