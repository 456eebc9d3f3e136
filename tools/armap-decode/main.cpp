// armap-decode: one lidar's rotations from a capture bundle or a bare pcap, as point clouds.
//   armap-decode BUNDLE_OR_PCAP --lidar ID [--rig FILE] -o DIR [options]
// Writes DIR/<ID>_<NNNNNN>.pcd and .ply per rotation (fields x y z intensity ring t; lidar frame;
// t = float seconds from the rotation's TST stamp in the header, docs/file-formats.md) and prints
// per-rotation counts, losses and the clock state.
#include <cinttypes>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <string>

#include "../common/cli_args.hpp"
#include "armap/bundle/bundle_layout.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/drivers/bundle_input/lidar_datagram_router.hpp"
#include "armap/drivers/bundle_input/lidar_recording.hpp"
#include "armap/drivers/net/pcap_source.hpp"
#include "armap/drivers/robosense/rs16_stream.hpp"
#include "armap/io/dropped_tail.hpp"
#include "armap/io/pcd.hpp"
#include "armap/io/ply.hpp"

namespace {

namespace rs = armap::robosense;
namespace bi = armap::bundle_input;

constexpr const char* kUsage =
    "usage: armap-decode BUNDLE_OR_PCAP --lidar ID [--rig FILE] -o DIR [options]\n"
    "  BUNDLE_OR_PCAP  a capture bundle folder (rig from its manifest unless --rig) or a pcap file\n"
    "                  (rig from --rig, default firmware_config/rig.yaml; the lidar is found by its ports)\n"
    "  --lidar ID      lidar id in the rig file (lidar_h, lidar_t)\n"
    "  -o DIR          output folder (created); one ID_NNNNNN.pcd and .ply per rotation\n"
    "  --msop-port N   override the rig's MSOP port (e.g. 2244 for a unit configured so)\n"
    "  --difop-port N  override the rig's DIFOP port\n"
    "  --cut-deg A     override the rig's scan_cut_azimuth_deg\n"
    "  --format F      pcd | ply | both (default both)\n"
    "  --allow-nominal-angles  decode before the first DIFOP with the rig's nominal angles (warned)\n"
    "  --quiet         no per-rotation lines\n"
    "Exit status: 0 decoded, 1 bad arguments or unreadable input, 2 no point of this lidar decoded.\n";

struct Options {
  std::string input, lidar_id, rig_path, out_dir, format = "both";
  long msop_port = -1, difop_port = -1;
  double cut_deg = -1;
  bool allow_nominal = false, quiet = false;
};

class Decoder {
 public:
  Decoder(const armap::config::RigConfig& rig, std::uint8_t lidar_id, std::span<const armap::net::UdpBinding> bindings,
          const Options& opt)
      : lidar_(rig.lidars[lidar_id]),
        opt_(opt),
        router_(rig, bindings, stream_options(opt)),
        stream_(router_.stream(lidar_id)) {}

  void on_datagram(const armap::net::Datagram& d) {
    const bi::RoutedDatagram r = router_.route(d);
    if (r.lidar >= 0 && r.role == armap::net::PortRole::kMsop) {
      if (!r.msop.ok() && !first_msop_reason_[static_cast<std::size_t>(r.msop.status)]++) {
        std::printf("rejected MSOP (first of its kind): %s\n", rs::describe(r.msop).c_str());
      }
    } else if (r.lidar >= 0) {
      if (!r.difop.ok() && !first_difop_reason_[static_cast<std::size_t>(r.difop.status)]++) {
        std::printf("rejected DIFOP (first of its kind): %s\n", rs::describe(r.difop).c_str());
      }
    }
    drain();
  }

  int finish(std::uint64_t other_datagrams) {
    other_datagrams_ = other_datagrams;
    stream_.finish();
    drain();
    const rs::Rs16Counters& c = stream_.counters();
    std::printf("lidar %s: %" PRIu64 " rotations (%" PRIu64 " complete, %" PRIu64 " partial), %" PRIu64 " points\n",
                lidar_.id.c_str(), c.scans_complete + c.scans_incomplete, c.scans_complete, c.scans_incomplete,
                c.points);
    std::printf("  MSOP accepted %" PRIu64 ", rejected %" PRIu64 ", lost (counter gaps) %" PRIu64
                ", counter resets %" PRIu64 "\n",
                c.msop_accepted, c.msop_rejected_total(), c.lost_packets, c.sequence_resets);
    std::printf("  MSOP put back in order %" PRIu64 ", duplicates dropped %" PRIu64 ", too late to put back %" PRIu64
                " (dropped, counted lost)\n",
                c.reordered_packets, c.duplicate_packets, c.late_packets);
    for (int s = 1; s < rs::kMsopStatusCount; ++s) {
      if (c.msop_rejected[static_cast<std::size_t>(s)]) {
        std::printf("    %-20s %" PRIu64 "\n", rs::to_string(static_cast<rs::MsopStatus>(s)),
                    c.msop_rejected[static_cast<std::size_t>(s)]);
      }
    }
    std::printf("  DIFOP accepted %" PRIu64 ", rejected %" PRIu64 "\n", c.difop_accepted, c.difop_rejected_total());
    std::printf("  other datagrams (not this lidar's ports) %" PRIu64 "\n", other_datagrams_);
    std::printf("  vertical angles: %s\n", rs::to_string(stream_.angle_source()));
    std::printf("  clock: %s\n", rs::describe(stream_.clock_status()).c_str());
    if (c.nominal_angle_packets) {
      std::printf("warning: %" PRIu64 " packets decoded with the rig's nominal vertical angles (no DIFOP yet)\n",
                  c.nominal_angle_packets);
    }
    if (stream_.clock_status().state == rs::LidarClockState::kNotSynced) {
      std::printf("warning: lidar clock not synced: t is the lidar's free-running time, not TST\n");
    }
    if (stream_.return_mode_mismatch()) std::printf("warning: DIFOP return mode differs from the rig's\n");
    if (stream_.port_mismatch()) std::printf("warning: DIFOP reports other MSOP/DIFOP ports than the rig\n");
    if (c.points == 0) {
      std::printf("error: no point of lidar %s decoded\n", lidar_.id.c_str());
      return 2;
    }
    return 0;
  }

 private:
  static rs::Rs16StreamOptions stream_options(const Options& opt) {
    rs::Rs16StreamOptions o;
    o.allow_nominal_angles = opt.allow_nominal;
    return o;
  }

  void drain() {
    while (stream_.take_scan(scan_, &info_)) write_scan();
  }

  void write_scan() {
    armap::io::PointCloud& cloud = cloud_;
    const std::size_t n = scan_.points.size();
    cloud.points.resize(n);
    cloud.intensity.resize(n);
    cloud.ring.resize(n);
    cloud.time_s.resize(n);
    cloud.stamp_tst_us = scan_.stamp_tst_us;
    for (std::size_t i = 0; i < n; ++i) {
      const armap::LidarPoint& p = scan_.points[i];
      cloud.points[i] = {p.x, p.y, p.z};
      cloud.intensity[i] = p.intensity;
      cloud.ring[i] = p.ring;
      cloud.time_s[i] = static_cast<double>(p.dt_ns) * 1e-9;
    }
    char name[64];
    std::snprintf(name, sizeof name, "%s_%06" PRIu64, lidar_.id.c_str(), written_);
    const std::string base = opt_.out_dir + "/" + name;
    if (opt_.format != "ply") armap::io::write_pcd(base + ".pcd", cloud);
    if (opt_.format != "pcd") armap::io::write_ply(base + ".ply", cloud);
    if (!opt_.quiet) {
      std::printf("%s  %s  %6zu points  %3u packets  %3u lost  az %5.2f..%6.2f deg  %s%s\n", name,
                  armap::format_iso8601(scan_.stamp_tst_us).c_str(), n, scan_.packets, scan_.lost_packets,
                  info_.first_azimuth_cdeg * 0.01, info_.last_azimuth_cdeg * 0.01,
                  scan_.complete ? "complete" : "PARTIAL",
                  info_.ended_by_break ? " (break)"
                                       : (!info_.started_at_cut ? " (started mid-rotation)"
                                          : !info_.ended_at_cut ? " (ended mid-rotation)"
                                                                : ""));
    }
    ++written_;
  }

  armap::config::LidarConfig lidar_;
  Options opt_;
  bi::LidarDatagramRouter router_;
  rs::Rs16Stream& stream_;
  armap::Scan scan_;
  rs::ScanInfo info_;
  armap::io::PointCloud cloud_;
  std::uint64_t written_ = 0, other_datagrams_ = 0;
  std::array<std::uint64_t, rs::kMsopStatusCount> first_msop_reason_{};
  std::array<std::uint64_t, rs::kDifopStatusCount> first_difop_reason_{};
};

armap::config::RigConfig pick_lidar(armap::config::RigConfig rig, const Options& opt, std::uint8_t& index) {
  const int i = rig.lidar_index(opt.lidar_id);
  if (i < 0) {
    std::string ids;
    for (const auto& l : rig.lidars) ids += " " + l.id;
    throw std::runtime_error("no lidar '" + opt.lidar_id + "' in " + rig.source_name + " (has:" + ids + ")");
  }
  index = static_cast<std::uint8_t>(i);
  bi::apply_lidar_overrides(rig, i, {static_cast<int>(opt.msop_port), static_cast<int>(opt.difop_port), opt.cut_deg});
  return rig;
}

int run(const Options& opt) {
  std::filesystem::create_directories(opt.out_dir);
  std::uint8_t index = 0;
  const bi::LidarRecording recording = bi::open_lidar_recording(opt.input, opt.rig_path);
  for (const std::string& w : recording.warnings) std::printf("warning: %s\n", w.c_str());
  const armap::config::RigConfig rig = pick_lidar(recording.rig, opt, index);
  armap::net::PcapSource source(recording.pcap_path, bi::lidar_pcap_options(rig, bi::LidarMatch::kPortOnly, index));
  Decoder d(rig, index, source.bindings(), opt);
  armap::net::DatagramBatch batch;
  while (source.next(batch)) {
    for (const armap::net::Datagram& datagram : batch) d.on_datagram(datagram);
  }
  if (!recording.is_bundle && source.stats().not_udp) {
    std::printf("%" PRIu64 " frames were not whole UDP datagrams\n", source.stats().not_udp);
  }
  if (!source.tail().empty()) {
    const std::string file = recording.is_bundle ? std::string(armap::bundle::kLidarPcap) : opt.input;
    std::printf("dropped: %s\n", armap::io::describe(source.tail(), file, "record").c_str());
  }
  return d.finish(source.stats().unmatched);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    armap::tools::CliArgs args(argc, argv, kUsage);
    Options opt;
    opt.lidar_id = args.required("--lidar");
    opt.rig_path = args.value("--rig", "");
    opt.out_dir = args.value("-o", "");
    if (opt.out_dir.empty()) opt.out_dir = args.value("--out", "");
    if (opt.out_dir.empty()) throw std::runtime_error("-o DIR is required");
    opt.format = args.value("--format", "both");
    if (opt.format != "pcd" && opt.format != "ply" && opt.format != "both") {
      throw std::runtime_error("--format: expected pcd, ply or both, got '" + opt.format + "'");
    }
    const auto port = [&](const char* name) -> long {
      const unsigned long long v = args.unsigned_value(name, 1ULL << 20);
      if (v == 1ULL << 20) return -1;
      if (v == 0 || v > 65535) throw std::runtime_error(std::string(name) + ": expected a port 1..65535");
      return static_cast<long>(v);
    };
    opt.msop_port = port("--msop-port");
    opt.difop_port = port("--difop-port");
    opt.cut_deg = args.double_value("--cut-deg", -1);
    if (opt.cut_deg >= 360) throw std::runtime_error("--cut-deg: expected 0 <= A < 360");
    opt.allow_nominal = args.flag("--allow-nominal-angles");
    opt.quiet = args.flag("--quiet");
    const auto pos = args.positional();
    args.reject_unknown();
    if (pos.size() != 1) throw std::runtime_error("expected one BUNDLE_OR_PCAP argument");
    opt.input = pos[0];
    if (!std::filesystem::exists(opt.input)) throw std::runtime_error(opt.input + ": no such file or folder");
    return run(opt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "armap-decode: %s\n", e.what());
    return 1;
  }
}
