// Lidar: per socket, the payloads sent (the sent log's) against the recording's datagrams with the
// same four-tuple.
#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <filesystem>
#include <vector>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/io/dropped_tail.hpp"
#include "armap/io/pcap_reader.hpp"
#include "armap/io/udp_frame.hpp"
#include "armap/replay/sent_log_files.hpp"
#include "in_order_match.hpp"
#include "recording_checks.hpp"

namespace armap::replay::detail {

namespace {

namespace fs = std::filesystem;
using Payload = std::vector<std::uint8_t>;

// The recording's datagrams of one socket, in file order.
class RecordedDatagrams {
 public:
  RecordedDatagrams(const std::string& path, const LidarSocketRoute& route) : reader_(path), route_(route) {}

  // The next payload from route.src to route.dst; false at the end. Counts the datagrams to the
  // route's port from anywhere else, which is what a wrong sender address looks like.
  bool next(Payload& out) {
    io::UdpView v;
    while (reader_.next(record_)) {
      if (!io::parse_udp_frame(record_.data, reader_.linktype(), v, nullptr)) continue;
      if (v.src == route_.src && v.dst == route_.dst) {
        out.assign(v.payload.begin(), v.payload.end());
        return true;
      }
      if (v.dst.port == route_.dst.port) {
        if (elsewhere_ == 0) first_elsewhere_ = io::format_endpoint(v.src) + " -> " + io::format_endpoint(v.dst);
        ++elsewhere_;
      }
    }
    return false;
  }
  std::uint64_t elsewhere() const { return elsewhere_; }
  const std::string& first_elsewhere() const { return first_elsewhere_; }
  const io::DroppedTail& tail() const { return reader_.tail(); }

 private:
  io::PcapReader reader_;
  io::PcapRecord record_;
  LidarSocketRoute route_;
  std::uint64_t elsewhere_ = 0;
  std::string first_elsewhere_;
};

StreamCheck check_socket(const RecordingCheckInput& in, std::size_t s, const std::string& sent_path,
                         const std::string& recorded_path) {
  const LidarSocketRoute& route = in.routes->sockets()[s];
  StreamCheck c;
  c.stream = route.label;
  c.unit = "datagrams";
  c.sent = in.sent->lidar_datagrams[s];
  // What left the replayer, after every fault, from the sent log (the same four-tuple filter).
  RecordedDatagrams sent(sent_path, route);
  RecordedDatagrams recorded(recorded_path, route);
  InOrderMatch<Payload> match([&recorded](Payload& p) { return recorded.next(p); });
  Payload want;
  std::uint64_t k = 0;
  while (k < c.sent && sent.next(want)) {
    ++k;
    if (match.find(want)) {
      ++c.found;
      continue;
    }
    ++c.missing;
    if (c.first_missing.empty()) {
      c.first_missing = "datagram " + std::to_string(k) + " of " + std::to_string(c.sent) + " sent (" +
                        io::format_endpoint(route.src) + " -> " + io::format_endpoint(route.dst) + ", " +
                        std::to_string(want.size()) + " bytes, record " + std::to_string(k) + " of that socket in " +
                        sent_path + ") is not in " + recorded_path;
    }
  }
  if (k < c.sent) {
    c.missing += c.sent - k;
    c.first_missing = sent_path + " holds " + std::to_string(k) + " of the " + std::to_string(c.sent) +
                      " datagrams sent from " + route.label;
  }
  c.extra = match.finish();
  c.ok = c.missing == 0;
  if (recorded.elsewhere() > 0) {
    c.note = std::to_string(recorded.elsewhere()) + " recorded datagrams to port " + std::to_string(route.dst.port) +
             " have other addresses (first " + recorded.first_elsewhere() + ")";
  }
  if (!recorded.tail().empty()) {
    c.note += (c.note.empty() ? "" : "; ") + io::describe(recorded.tail(), "the recording's lidar.pcap", "record");
  }
  return c;
}

// Datagrams from a foreign sender (lidar_foreign): the daemon records only its lidars', so none
// is expected in the recording; how many it holds anyway is the note.
StreamCheck check_foreign(const RecordingCheckInput& in, const std::string& recorded_path) {
  StreamCheck c;
  c.stream = "lidar ports, foreign senders";
  c.unit = "datagrams";
  c.sent = in.sent->foreign_datagrams;
  io::PcapReader reader(recorded_path);
  io::PcapRecord record;
  io::UdpView v;
  std::uint64_t recorded = 0;
  while (reader.next(record)) {
    if (!io::parse_udp_frame(record.data, reader.linktype(), v, nullptr)) continue;
    const bool known = std::any_of(in.routes->sockets().begin(), in.routes->sockets().end(),
                                   [&](const LidarSocketRoute& r) { return r.src == v.src; });
    if (!known) ++recorded;
  }
  c.found = c.sent;  // not a recording duty: found means "accounted for"
  c.note = std::to_string(recorded) + " recorded (armapd records only its rig's lidars' addresses)";
  return c;
}

}  // namespace

std::vector<StreamCheck> check_lidar_recording(const RecordingCheckInput& in) {
  if (in.sent->files_dir.empty()) {
    throw std::runtime_error("the replay kept no sent log (ReplaySessionOptions::sent_log_dir): nothing to check against");
  }
  const std::string sent_path = (fs::path(in.sent->files_dir) / kSentLidarPcap).string();
  const std::string path = (fs::path(in.record_dir) / bundle::kLidarPcap).string();
  std::vector<StreamCheck> out;
  for (std::size_t s = 0; s < in.routes->sockets().size(); ++s) out.push_back(check_socket(in, s, sent_path, path));
  if (in.sent->foreign_datagrams > 0) out.push_back(check_foreign(in, path));
  return out;
}

}  // namespace armap::replay::detail
