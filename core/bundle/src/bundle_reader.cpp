#include "armap/bundle/bundle_reader.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>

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

BundleReader::BundleReader(const std::string& dir, const BundleOpenOptions& options)
    : dir_(dir), heads_(std::make_unique<Heads>()) {
  const fs::path root(dir);
  if (!fs::is_directory(root)) throw std::runtime_error(dir + ": not a directory");
  if (fs::exists(root / kManifest)) manifest_ = read_manifest((root / kManifest).string());
  if (!options.rig_path.empty()) {
    rig_ = config::load_rig_config(options.rig_path);
  } else if (manifest_) {
    rig_ = config::parse_rig_config(manifest_->rig_yaml, (root / kManifest).string() + " (rig_yaml)");
  } else {
    throw std::runtime_error(dir + ": no manifest.json to take the rig from; name one with --rig FILE");
  }
  const CapturesLog log = read_captures_log((root / kCapturesJsonl).string());
  captures_ = log.captures;
  captures_tail_bytes_ = log.truncated_tail_bytes;

  for (const char* f : {kLidarPcap, kCanLog, kImuXbus}) {
    if (!fs::exists(root / f)) throw std::runtime_error(dir + ": " + f + " is missing");
  }
  heads_->addresses = std::make_unique<LidarAddresses>(rig_);
  heads_->pcap = std::make_unique<io::PcapReader>((root / kLidarPcap).string());
  heads_->can = std::make_unique<io::CandumpReader>((root / kCanLog).string());
  imu_path_ = (root / kImuXbus).string();
  heads_->imu = std::make_unique<io::XbusFileReader>(imu_path_);
  heads_->lidar_done = !options.read_lidar;
  heads_->pulses = std::make_unique<PulseTimeline>((root / kCanLog).string(), rig_.time_server.ids.imu_pulse,
                                                   rig_.time_server.imu_pulse_hz);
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
  return {
      {kLidarPcap, h.pcap->records(), h.pcap->truncated_tail_bytes()},
      {kCanLog, h.can->records(), h.can->truncated_tail_bytes()},
      {kImuXbus, h.imu->records(), h.imu->truncated_tail_bytes()},
      {kCapturesJsonl, captures_.size(), captures_tail_bytes_},
  };
}

std::uint64_t BundleReader::imu_garbage_bytes() const { return heads_->imu->garbage_bytes(); }
std::uint64_t BundleReader::imu_bad_checksums() const { return heads_->imu->bad_checksums(); }

}  // namespace armap::bundle
