#include "armap/bundle/bundle_reader.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <utility>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/bundle/captures_log.hpp"
#include "armap/bundle/lidar_addresses.hpp"
#include "armap/io/byte_order.hpp"

namespace armap::bundle {

namespace fs = std::filesystem;

namespace {

constexpr std::uint8_t kMidMtData2 = 0x36;
constexpr std::uint16_t kDataIdPacketCounter = 0x1020;

// PacketCounter of an MTData2 payload (DataID u16 BE | size u8 | data), if it has one.
std::optional<std::uint16_t> packet_counter_of(const std::vector<std::uint8_t>& payload) {
  std::size_t pos = 0;
  while (pos + 3 <= payload.size()) {
    const std::uint16_t id = io::load_be16(payload.data() + pos);
    const std::size_t size = payload[pos + 2];
    if (pos + 3 + size > payload.size()) return std::nullopt;
    if (id == kDataIdPacketCounter && size == 2) {
      return io::load_be16(payload.data() + pos + 3);
    }
    pos += 3 + size;
  }
  return std::nullopt;
}

// MTData2 headers (FA FF 36) in the first `end` bytes of the file: messages that were sent, and
// so answered pulses, but did not survive the line. The bad-checksum counter cannot tell this:
// it also counts false preambles (a PacketCounter of 0xFFFA holds an FA).
std::uint64_t mtdata2_headers_before(const std::string& path, std::uint64_t end) {
  if (end < 3) return 0;
  std::ifstream in(path, std::ios::binary);
  std::vector<char> bytes(static_cast<std::size_t>(end));
  in.read(bytes.data(), static_cast<std::streamsize>(end));
  std::uint64_t n = 0;
  for (std::size_t i = 0; i + 2 < static_cast<std::size_t>(in.gcount()); ++i) {
    if (static_cast<std::uint8_t>(bytes[i]) == 0xFA && static_cast<std::uint8_t>(bytes[i + 1]) == 0xFF &&
        static_cast<std::uint8_t>(bytes[i + 2]) == kMidMtData2) {
      ++n;
    }
  }
  return n;
}

}  // namespace

const char* to_string(StreamKind kind) {
  switch (kind) {
    case StreamKind::kLidar:
      return "lidar";
    case StreamKind::kCan:
      return "can";
    case StreamKind::kImu:
      return "imu";
  }
  return "unknown";
}

struct BundleReader::Heads {
  std::unique_ptr<io::PcapReader> pcap;
  std::unique_ptr<io::CandumpReader> can;
  std::unique_ptr<io::XbusFileReader> imu;
  std::unique_ptr<PulseTimeline> pulses;
  std::unique_ptr<LidarAddresses> addresses;

  io::PcapRecord pcap_record;
  bool lidar_ready = false, lidar_done = false;
  BundleRecord lidar;
  bool can_ready = false, can_done = false;
  BundleRecord can_rec;
  bool imu_ready = false, imu_done = false;
  BundleRecord imu_rec;
  std::uint64_t lidar_skipped = 0;  // frames that are not UDP/IPv4

  // IMU pairing state
  bool pairing_started = false;
  std::uint64_t s0 = 0;
  std::optional<std::uint64_t> pc_base;  // unwrapped PacketCounter that answers pulse s0
  CounterUnwrapper pc_unwrap{16};
  std::uint64_t bad_checksums_at_first_good = 0;
  HostNs last_imu_host_ns = 0;
};

std::string StreamTail::describe() const { return io::describe(tail, file, record_name); }

void BundleReader::read_manifest_and_rig(const BundleOpenOptions& options) {
  const fs::path path = fs::path(dir_) / kManifest;
  const bool have_rig_file = !options.rig_path.empty();
  std::error_code ec;
  const bool present = fs::symlink_status(path, ec).type() != fs::file_type::not_found;
  if (!present) {
    if (!have_rig_file)
      throw std::runtime_error(dir_ + ": no manifest.json to take the rig from; name one with --rig FILE");
    warnings_.push_back(path.string() + " is missing; the rig comes from " + options.rig_path);
  } else {
    try {
      manifest_ = read_manifest(path.string());
    } catch (const std::exception& e) {
      if (!have_rig_file) {
        throw std::runtime_error(std::string(e.what()) +
                                 "; name the rig with --rig FILE to read the streams without the manifest");
      }
      warnings_.push_back(std::string(e.what()) + "; manifest ignored, the rig comes from " + options.rig_path);
    }
  }
  if (manifest_ && manifest_->format_version != kBundleFormatVersion) {
    warnings_.push_back(path.string() + ": format_version " + std::to_string(manifest_->format_version) +
                        " (this software writes " + std::to_string(kBundleFormatVersion) +
                        "); the streams are read as the spec defines them");
  }
  if (have_rig_file) {
    rig_ = config::load_rig_config(options.rig_path);
  } else {
    rig_ = config::parse_rig_config(manifest_->rig_yaml, path.string() + " (rig_yaml)");
  }
}

BundleReader::BundleReader(const std::string& dir, const BundleOpenOptions& options)
    : dir_(dir), streams_(options.streams), heads_(std::make_unique<Heads>()) {
  const fs::path root(dir);
  if (!fs::is_directory(root)) throw std::runtime_error(dir + ": not a directory");
  read_manifest_and_rig(options);
  if (streams_ & kImuStream) streams_ |= kCanStream;  // the IMU is placed by can.log's pulses
  if (streams_ & kCapturesStream) {
    const CapturesLog log = read_captures_log((root / kCapturesJsonl).string(), true);
    captures_ = log.captures;
    captures_tail_ = log.tail;
    warnings_.insert(warnings_.end(), log.warnings.begin(), log.warnings.end());
    if (!log.damage.empty()) {
      warnings_.push_back(log.damage + "; the " + std::to_string(log.captures.size()) +
                          " captures before it are kept, the rest ignored");
    }
  }
  for (const auto& [bit, f] : {std::pair{kLidarStream, kLidarPcap}, {kCanStream, kCanLog}, {kImuStream, kImuXbus}}) {
    if ((streams_ & bit) && !fs::exists(root / f)) throw std::runtime_error(dir + ": " + f + " is missing");
  }
  heads_->addresses = std::make_unique<LidarAddresses>(rig_);
  heads_->lidar_done = (streams_ & kLidarStream) == 0;
  heads_->can_done = (streams_ & kCanStream) == 0;
  heads_->imu_done = (streams_ & kImuStream) == 0;
  if (streams_ & kLidarStream) heads_->pcap = std::make_unique<io::PcapReader>((root / kLidarPcap).string());
  if (streams_ & kCanStream) heads_->can = std::make_unique<io::CandumpReader>((root / kCanLog).string());
  if (streams_ & kImuStream) {
    imu_path_ = (root / kImuXbus).string();
    heads_->imu = std::make_unique<io::XbusFileReader>(imu_path_);
    heads_->pulses = std::make_unique<PulseTimeline>((root / kCanLog).string(), rig_.time_server.ids.imu_pulse,
                                                     rig_.time_server.imu_pulse_hz);
  }
}

BundleReader::~BundleReader() = default;

bool BundleReader::fill_lidar_head() {
  Heads& h = *heads_;
  if (h.lidar_ready) return true;
  if (h.lidar_done) return false;
  while (h.pcap->next(h.pcap_record)) {
    io::UdpView view;
    const char* why = nullptr;
    if (!io::parse_udp_frame(h.pcap_record.data, h.pcap->linktype(), view, &why)) {
      ++h.lidar_skipped;
      continue;
    }
    BundleRecord& r = h.lidar;
    r.kind = StreamKind::kLidar;
    r.host_ns = h.pcap_record.host_ns;
    r.lidar.udp = view;
    const LidarMatch m = h.addresses->match(view);
    r.lidar.lidar_index = m.lidar_index;
    r.lidar.is_difop = m.is_difop;
    h.lidar_ready = true;
    return true;
  }
  h.lidar_done = true;
  return false;
}

bool BundleReader::fill_can_head() {
  Heads& h = *heads_;
  if (h.can_ready) return true;
  if (h.can_done) return false;
  if (h.can->next(h.can_rec.can)) {
    h.can_rec.kind = StreamKind::kCan;
    h.can_rec.host_ns = h.can_rec.can.host_ns;
    h.can_ready = true;
    return true;
  }
  h.can_done = true;
  return false;
}

bool BundleReader::fill_imu_head() {
  Heads& h = *heads_;
  if (h.imu_ready) return true;
  if (h.imu_done) return false;
  BundleRecord& r = h.imu_rec;
  if (!h.imu->next(r.imu.message)) {
    h.imu_done = true;
    return false;
  }
  r.kind = StreamKind::kImu;
  r.imu.paired = false;
  r.imu.pulse_logged = false;
  r.imu.pulse_seq = 0;
  r.host_ns = h.last_imu_host_ns;
  if (r.imu.message.mid == kMidMtData2) {
    if (const auto pc = packet_counter_of(r.imu.message.payload)) {
      const std::uint64_t pcu = h.pc_unwrap.unwrap(*pc);
      if (!h.pairing_started) {
        h.pairing_started = true;
        if (const auto s0 = h.pulses->first_seq()) {
          h.s0 = *s0;
          // Corrupt messages before the first good one still answered pulses.
          const std::uint64_t corrupt_before = mtdata2_headers_before(imu_path_, r.imu.message.stream_offset);
          h.pc_base = pcu >= corrupt_before ? pcu - corrupt_before : 0;
        }
      }
      if (h.pc_base && pcu >= *h.pc_base) {
        if (const auto pt = h.pulses->time_of(h.s0 + (pcu - *h.pc_base))) {
          r.imu.paired = true;
          r.imu.pulse_seq = pt->seq;
          r.imu.pulse_logged = pt->logged;
          r.host_ns = pt->host_ns;
        }
      }
    }
  }
  if (r.host_ns < h.last_imu_host_ns) r.host_ns = h.last_imu_host_ns;
  h.last_imu_host_ns = r.host_ns;
  h.imu_ready = true;
  return true;
}

bool BundleReader::next(BundleRecord& out) {
  Heads& h = *heads_;
  const bool l = fill_lidar_head();
  const bool c = fill_can_head();
  const bool i = fill_imu_head();
  if (!l && !c && !i) return false;
  // Ties: CAN first (a pulse precedes the IMU message it caused), then IMU, then lidar.
  BundleRecord* best = nullptr;
  bool* ready = nullptr;
  auto consider = [&](bool have, BundleRecord& rec, bool& flag) {
    if (have && (best == nullptr || rec.host_ns < best->host_ns)) {
      best = &rec;
      ready = &flag;
    }
  };
  consider(c, h.can_rec, h.can_ready);
  consider(i, h.imu_rec, h.imu_ready);
  consider(l, h.lidar, h.lidar_ready);
  out = *best;
  *ready = false;
  return true;
}

std::vector<StreamTail> BundleReader::tails() const {
  const Heads& h = *heads_;
  std::vector<StreamTail> out;
  auto add = [&](const char* file, std::uint64_t records, const io::DroppedTail& tail, const char* record_name) {
    out.push_back({file, records, tail.bytes, tail, record_name});
  };
  if (h.pcap) add(kLidarPcap, h.pcap->records(), h.pcap->tail(), "record");
  if (h.can) add(kCanLog, h.can->records(), h.can->tail(), "line");
  if (h.imu) add(kImuXbus, h.imu->records(), h.imu->tail(), "message");
  if (streams_ & kCapturesStream) add(kCapturesJsonl, captures_.size(), captures_tail_, "line");
  return out;
}

std::vector<std::string> BundleReader::dropped_tails() const {
  std::vector<std::string> out;
  for (const StreamTail& t : tails()) {
    if (!t.tail.empty()) out.push_back(t.describe());
  }
  return out;
}

std::uint64_t BundleReader::imu_garbage_bytes() const { return heads_->imu ? heads_->imu->garbage_bytes() : 0; }
std::uint64_t BundleReader::imu_bad_checksums() const { return heads_->imu ? heads_->imu->bad_checksums() : 0; }

}  // namespace armap::bundle
