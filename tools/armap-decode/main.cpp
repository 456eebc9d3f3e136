// armap-decode: one lidar's rotations from a capture bundle or a bare pcap, as point clouds.
//   armap-decode BUNDLE_OR_PCAP --lidar ID [--rig FILE] -o DIR [options]
// Writes DIR/<ID>_<NNNNNN>.pcd and .ply per rotation (fields x y z intensity ring t; t = TST
// seconds of the point; lidar frame) and prints per-rotation counts, losses and the clock state
// (or, with --json, one JSON document of the same).
#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "armap/bundle/bundle_reader.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/config/shipped_files.hpp"
#include "armap/drivers/robosense/lidar_datagram.hpp"
#include "armap/drivers/robosense/rs16_stream.hpp"
#include "armap/io/pcap_reader.hpp"
#include "armap/io/pcd.hpp"
#include "armap/io/ply.hpp"
#include "armap/io/udp_frame.hpp"
#include "armap/tools/json_output.hpp"
#include "armap/tools/number_options.hpp"
#include "armap/tools/progress.hpp"
#include "armap/tools/tool_cli.hpp"

namespace {

namespace rs = armap::robosense;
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
  Decoder(const armap::config::LidarConfig& lidar, std::uint8_t lidar_id, const Options& opt, nlohmann::json* json)
      : lidar_(lidar), opt_(opt), json_(json), stream_(lidar, lidar_id, stream_options(opt)) {}

  void on_datagram(const armap::io::UdpView& udp) {
    switch (rs::classify_lidar_datagram(udp, lidar_)) {
      case rs::LidarDatagramKind::kMsop: {
        const rs::MsopCheck c = stream_.on_msop(udp.payload);
        if (!c.ok() && !first_msop_reason_[static_cast<std::size_t>(c.status)]++) {
          note_rejected("MSOP", rs::describe(c));
        }
        break;
      }
      case rs::LidarDatagramKind::kDifop: {
        const rs::DifopCheck c = stream_.on_difop(udp.payload);
        if (!c.ok() && !first_difop_reason_[static_cast<std::size_t>(c.status)]++) {
          note_rejected("DIFOP", rs::describe(c));
        }
        break;
      }
      case rs::LidarDatagramKind::kOther:
        ++other_datagrams_;
        break;
    }
    drain();
  }

  // Prints (or fills the document with) the totals; false when no point was decoded.
  bool finish() {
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
    // TST seconds: ns sum in integers first, so only the final conversion rounds (to ~0.2 us).
    const std::int64_t stamp_ns = scan_.stamp_tst_us * 1000;
    for (std::size_t i = 0; i < n; ++i) {
      const armap::LidarPoint& p = scan_.points[i];
      cloud.points[i] = {p.x, p.y, p.z};
      cloud.intensity[i] = p.intensity;
      cloud.ring[i] = p.ring;
      cloud.time_s[i] = static_cast<double>(stamp_ns + p.dt_ns) * 1e-9;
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
  rs::Rs16Stream stream_;
  armap::Scan scan_;
  rs::ScanInfo info_;
  armap::io::PointCloud cloud_;
  std::uint64_t written_ = 0, other_datagrams_ = 0;
  std::array<std::uint64_t, rs::kMsopStatusCount> first_msop_reason_{};
  std::array<std::uint64_t, rs::kDifopStatusCount> first_difop_reason_{};
};

armap::config::LidarConfig pick_lidar(const armap::config::RigConfig& rig, const Options& opt, std::uint8_t& index) {
  const int i = rig.lidar_index(opt.lidar_id);
  if (i < 0) {
    std::string ids;
    for (const auto& l : rig.lidars) ids += " " + l.id;
    throw tools::UsageError("--lidar: no lidar '" + opt.lidar_id + "' in " + rig.source_name + " (has:" + ids + ")");
  }
  index = static_cast<std::uint8_t>(i);
  armap::config::LidarConfig l = rig.lidars[static_cast<std::size_t>(i)];
  if (opt.msop_port != 0) l.msop_port = opt.msop_port;
  if (opt.difop_port != 0) l.difop_port = opt.difop_port;
  if (opt.cut_deg >= 0) l.scan_cut_azimuth_rad = opt.cut_deg * 3.14159265358979323846 / 180.0;
  return l;
}

// How far through the input a record is: by host time in a bundle (its manifest's span), by bytes
// in a pcap.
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
  bool decoded = false;
  if (std::filesystem::is_directory(opt.input)) {
    armap::bundle::BundleOpenOptions bo;
    bo.rig_path = opt.rig_path;
    armap::bundle::BundleReader reader(opt.input, bo);
    Decoder d(pick_lidar(reader.rig(), opt, index), index, opt, json);
    const auto& m = reader.manifest();
    const double begin = m ? static_cast<double>(m->start_host_ns) : 0.0, end = m ? static_cast<double>(m->end_host_ns) : 0.0;
    armap::bundle::BundleRecord rec;
    while (reader.next(rec)) {
      if (rec.kind == armap::bundle::StreamKind::kLidar) d.on_datagram(rec.lidar.udp);
      progress.update(span_fraction(static_cast<double>(rec.host_ns), begin, end), "decoding",
                      static_cast<double>(d.written()), "rotations");
    }
    decoded = d.finish();
  } else {
    const std::string rig_path = opt.rig_path.empty() ? armap::config::default_rig_path() : opt.rig_path;
    const armap::config::RigConfig rig = armap::config::load_rig_config(rig_path);
    Decoder d(pick_lidar(rig, opt, index), index, opt, json);
    armap::io::PcapReader reader(opt.input);
    const auto size = static_cast<double>(std::filesystem::file_size(opt.input));
    double read_bytes = 24;  // the pcap global header
    armap::io::PcapRecord rec;
    std::uint64_t not_udp = 0;
    while (reader.next(rec)) {
      read_bytes += 16 + static_cast<double>(rec.data.size());
      progress.update(span_fraction(read_bytes, 0, size), "decoding", static_cast<double>(d.written()), "rotations");
      armap::io::UdpView udp;
      const char* why = nullptr;
      if (!armap::io::parse_udp_frame(rec.data, reader.linktype(), udp, &why)) {
        ++not_udp;
        continue;
      }
      d.on_datagram(udp);
    }
    if (json != nullptr) {
      doc["frames_not_udp"] = not_udp;
      doc["pcap_tail_bytes_dropped"] = reader.truncated_tail_bytes();
    } else {
      if (not_udp) std::printf("%" PRIu64 " frames were not whole UDP datagrams\n", not_udp);
      if (reader.truncated_tail_bytes()) {
        std::printf("pcap: %" PRIu64 " bytes of incomplete tail dropped\n", reader.truncated_tail_bytes());
      }
    }
    decoded = d.finish();
  }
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
                     "Decodes every rotation of one lidar to PCD and PLY (x y z intensity ring t; t in TST seconds, "
                     "lidar frame) and prints per-rotation counts, losses and the clock state.");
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
