// armap-decode: one lidar's rotations from a capture bundle or a bare pcap, as point clouds.
//   armap-decode BUNDLE_OR_PCAP --lidar ID [--rig FILE] -o DIR [options]
// Writes DIR/<ID>_<NNNNNN>.pcd and .ply per rotation (fields x y z intensity ring t; lidar frame;
// t = float seconds from the rotation's TST stamp in the header, docs/file-formats.md) and prints
// per-rotation counts, losses and the clock state (or, with --json, one JSON document of the same).
#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/config/shipped_files.hpp"
#include "armap/bundle_input/lidar_datagram_router.hpp"
#include "armap/bundle_input/lidar_recording.hpp"
#include "armap/net/pcap_source.hpp"
#include "armap/robosense/rs16_stream.hpp"
#include "armap/io/dropped_tail.hpp"
#include "armap/io/pcd.hpp"
#include "armap/io/ply.hpp"
#include "armap/tools/json_output.hpp"
#include "armap/tools/number_options.hpp"
#include "armap/tools/progress.hpp"
#include "armap/tools/tool_cli.hpp"

namespace {

namespace rs = armap::robosense;
namespace bi = armap::bundle_input;
namespace tools = armap::tools;
using tools::ExitCode;

struct Options {
  std::string input, lidar_id, rig_path, out_dir, format = "both";
  std::uint16_t msop_port = 0, difop_port = 0;  // 0: the rig's
  double cut_deg = -1;                          // < 0: the rig's
  bool allow_nominal = false, quiet = false, json = false;
};

class Decoder {
 public:
  // json: the --json document to fill, or null to print text.
  Decoder(const armap::config::RigConfig& rig, std::uint8_t lidar_id, std::span<const armap::net::UdpBinding> bindings,
          const Options& opt, nlohmann::json* json)
      : lidar_(rig.lidars[lidar_id]),
        opt_(opt),
        json_(json),
        router_(rig, bindings, stream_options(opt)),
        stream_(router_.stream(lidar_id)) {}

  void on_datagram(const armap::net::Datagram& d) {
    const bi::RoutedDatagram r = router_.route(d);
    if (r.lidar >= 0 && r.role == armap::net::PortRole::kMsop) {
      if (!r.msop.ok() && !first_msop_reason_[static_cast<std::size_t>(r.msop.status)]++) {
        note_rejected("MSOP", rs::describe(r.msop));
      }
    } else if (r.lidar >= 0) {
      if (!r.difop.ok() && !first_difop_reason_[static_cast<std::size_t>(r.difop.status)]++) {
        note_rejected("DIFOP", rs::describe(r.difop));
      }
    }
    drain();
  }

  // Prints (or fills the document with) the totals; false when no point was decoded.
  // other_datagrams: what the packet source delivered for no binding of this lidar.
  bool finish(std::uint64_t other_datagrams) {
    other_datagrams_ = other_datagrams;
    stream_.finish();
    drain();
    const rs::Rs16Counters& c = stream_.counters();
    std::vector<std::string> warnings;
    if (c.nominal_angle_packets) {
      warnings.push_back(std::to_string(c.nominal_angle_packets) +
                         " packets decoded with the rig's nominal vertical angles (no DIFOP yet)");
    }
    if (stream_.clock_status().state == rs::LidarClockState::kNotSynced) {
      warnings.emplace_back("lidar clock not synced: t is the lidar's free-running time, not TST");
    }
    if (stream_.return_mode_mismatch()) warnings.emplace_back("DIFOP return mode differs from the rig's");
    if (stream_.port_mismatch()) warnings.emplace_back("DIFOP reports other MSOP/DIFOP ports than the rig");
    if (json_ != nullptr) {
      fill_json(c, warnings);
      return c.points > 0;
    }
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
    for (const std::string& w : warnings) std::printf("warning: %s\n", w.c_str());
    return c.points > 0;
  }

  std::uint64_t written() const { return written_; }  // rotations written so far

 private:
  void note_rejected(const char* what, const std::string& reason) {
    if (json_ != nullptr) {
      (*json_)["rejected_first_of_kind"].push_back({{"datagram", what}, {"reason", reason}});
    } else {
      std::printf("rejected %s (first of its kind): %s\n", what, reason.c_str());
    }
  }

  void fill_json(const rs::Rs16Counters& c, const std::vector<std::string>& warnings) {
    nlohmann::json& j = *json_;
    nlohmann::json rejected = nlohmann::json::object();
    for (int s = 1; s < rs::kMsopStatusCount; ++s) {
      if (c.msop_rejected[static_cast<std::size_t>(s)]) {
        rejected[rs::to_string(static_cast<rs::MsopStatus>(s))] = c.msop_rejected[static_cast<std::size_t>(s)];
      }
    }
    j["totals"] = {{"rotations", c.scans_complete + c.scans_incomplete},
                   {"complete", c.scans_complete},
                   {"partial", c.scans_incomplete},
                   {"points", c.points},
                   {"msop_accepted", c.msop_accepted},
                   {"msop_rejected", c.msop_rejected_total()},
                   {"msop_rejected_by_reason", rejected},
                   {"lost_packets", c.lost_packets},
                   {"reordered_packets", c.reordered_packets},
                   {"duplicate_packets", c.duplicate_packets},
                   {"late_packets", c.late_packets},
                   {"counter_resets", c.sequence_resets},
                   {"difop_accepted", c.difop_accepted},
                   {"difop_rejected", c.difop_rejected_total()},
                   {"other_datagrams", other_datagrams_},
                   {"nominal_angle_packets", c.nominal_angle_packets}};
    j["vertical_angles"] = rs::to_string(stream_.angle_source());
    j["clock"] = rs::describe(stream_.clock_status());
    j["warnings"] = warnings;
  }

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
    const char* note = info_.ended_by_break      ? "break"
                       : !info_.started_at_cut ? "started mid-rotation"
                       : !info_.ended_at_cut   ? "ended mid-rotation"
                                               : "";
    if (json_ != nullptr) {
      (*json_)["rotations"].push_back({{"name", name},
                                       {"stamp_tst_us", scan_.stamp_tst_us},
                                       {"points", n},
                                       {"packets", scan_.packets},
                                       {"lost_packets", scan_.lost_packets},
                                       {"first_azimuth_deg", info_.first_azimuth_cdeg * 0.01},
                                       {"last_azimuth_deg", info_.last_azimuth_cdeg * 0.01},
                                       {"complete", scan_.complete},
                                       {"note", note}});
    } else if (!opt_.quiet) {
      std::printf("%s  %s  %6zu points  %3u packets  %3u lost  az %5.2f..%6.2f deg  %s%s\n", name,
                  armap::format_iso8601(scan_.stamp_tst_us).c_str(), n, scan_.packets, scan_.lost_packets,
                  info_.first_azimuth_cdeg * 0.01, info_.last_azimuth_cdeg * 0.01,
                  scan_.complete ? "complete" : "PARTIAL", *note ? (" (" + std::string(note) + ")").c_str() : "");
    }
    ++written_;
  }

  armap::config::LidarConfig lidar_;
  Options opt_;
  nlohmann::json* json_;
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
    throw tools::UsageError("--lidar: no lidar '" + opt.lidar_id + "' in " + rig.source_name + " (has:" + ids + ")");
  }
  index = static_cast<std::uint8_t>(i);
  bi::apply_lidar_overrides(rig, i,
                            {opt.msop_port == 0 ? -1 : opt.msop_port, opt.difop_port == 0 ? -1 : opt.difop_port,
                             opt.cut_deg});
  return rig;
}

// How far through the input the reader is, by bytes of the pcap.
double span_fraction(double at, double begin, double end) { return end > begin ? (at - begin) / (end - begin) : 0.0; }

ExitCode run(const Options& opt) {
  std::filesystem::create_directories(opt.out_dir);
  nlohmann::json doc = tools::json_document("armap-decode");
  doc["input"] = opt.input;
  doc["lidar"] = opt.lidar_id;
  doc["output_dir"] = opt.out_dir;
  doc["rotations"] = nlohmann::json::array();
  doc["rejected_first_of_kind"] = nlohmann::json::array();
  nlohmann::json* json = opt.json ? &doc : nullptr;
  tools::ProgressReporter progress("armap-decode", opt.quiet);
  std::uint8_t index = 0;
  const bi::LidarRecording recording = bi::open_lidar_recording(opt.input, opt.rig_path);
  std::vector<std::string> notices = recording.warnings;
  const armap::config::RigConfig rig = pick_lidar(recording.rig, opt, index);
  armap::net::PcapSource source(recording.pcap_path, bi::lidar_pcap_options(rig, bi::LidarMatch::kPortOnly, index));
  Decoder d(rig, index, source.bindings(), opt, json);
  const auto size = static_cast<double>(std::filesystem::file_size(recording.pcap_path));
  armap::net::DatagramBatch batch;
  while (source.next(batch)) {
    for (const armap::net::Datagram& datagram : batch) d.on_datagram(datagram);
    progress.update(span_fraction(static_cast<double>(source.file_bytes_read()), 0, size), "decoding",
                    static_cast<double>(d.written()), "rotations");
  }
  std::string dropped;
  if (!source.tail().empty()) {
    const std::string file = recording.is_bundle ? std::string(armap::bundle::kLidarPcap) : opt.input;
    dropped = armap::io::describe(source.tail(), file, "record");
  }
  if (json != nullptr) {
    doc["frames_not_udp"] = source.stats().not_udp;
    doc["pcap_tail_bytes_dropped"] = source.tail().bytes;
    doc["input_warnings"] = notices;
    if (!dropped.empty()) doc["dropped"] = dropped;
  } else {
    for (const std::string& w : notices) std::printf("warning: %s\n", w.c_str());
    if (!recording.is_bundle && source.stats().not_udp) {
      std::printf("%" PRIu64 " frames were not whole UDP datagrams\n", source.stats().not_udp);
    }
    if (!dropped.empty()) std::printf("dropped: %s\n", dropped.c_str());
  }
  const bool decoded = d.finish(source.stats().unmatched);
  progress.finish();
  doc["ok"] = decoded;
  if (json != nullptr) tools::print_json(doc);
  if (!decoded) {
    tools::print_error("armap-decode", "no point of lidar " + opt.lidar_id + " decoded");
    return ExitCode::kFailure;
  }
  return ExitCode::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  tools::ToolCli cli("armap-decode",
                     "Decodes every rotation of one lidar to PCD and PLY (x y z intensity ring t; t in seconds from "
                     "the rotation's TST stamp, lidar frame) and prints per-rotation counts, losses and the clock "
                     "state.");
  CLI::App& app = cli.app();
  Options opt;
  app.add_option("BUNDLE_OR_PCAP", opt.input,
                 "a capture bundle folder (rig from its manifest unless --rig) or a pcap file (rig from --rig, "
                 "default " + armap::config::default_rig_path() + "; the lidar is found by its ports)")
      ->required();
  app.add_option("--lidar", opt.lidar_id, "lidar id in the rig file (lidar_h, lidar_t)")->required();
  app.add_option("--rig", opt.rig_path, "rig file");
  app.add_option("-o,--out", opt.out_dir, "output folder (created); one ID_NNNNNN.pcd and .ply per rotation")
      ->required();
  const tools::UintRange port_range{1, 65535, "a UDP port"};
  tools::add_uint_option(app, "--msop-port", opt.msop_port, "override the rig's MSOP port (e.g. 2244)", port_range)
      ->default_str("the rig's");
  tools::add_uint_option(app, "--difop-port", opt.difop_port, "override the rig's DIFOP port", port_range)
      ->default_str("the rig's");
  tools::add_real_option(app, "--cut-deg", opt.cut_deg, "override the rig's scan_cut_azimuth_deg",
                         {0.0, 360.0, false, true, "an azimuth in degrees"})
      ->default_str("the rig's");
  app.add_option("--format", opt.format, "pcd | ply | both")
      ->check(CLI::IsMember({"pcd", "ply", "both"}))
      ->capture_default_str();
  app.add_flag("--allow-nominal-angles", opt.allow_nominal,
               "decode before the first DIFOP with the rig's nominal angles (warned)");
  app.add_flag("--json", opt.json, "print one JSON document (rotations, totals, warnings) on stdout instead of text");
  app.add_flag("--quiet", opt.quiet, "no per-rotation lines and no progress");
  return cli.run(argc, argv, [&] {
    if (!std::filesystem::exists(opt.input)) throw std::runtime_error(opt.input + ": no such file or folder");
    return run(opt);
  });
}
