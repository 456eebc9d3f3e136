#include "armap/bundle/bundle_check.hpp"

#include <exception>
#include <filesystem>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/io/dropped_tail.hpp"
#include "check_context.hpp"

namespace armap::bundle {

namespace fs = std::filesystem;

void CheckReport::error(const std::string& kind, const std::string& message) {
  ++error_count_;
  if (++per_kind_["E:" + kind] <= kSpelledOutPerKind) errors_.push_back(message);
}

void CheckReport::warning(const std::string& kind, const std::string& message) {
  ++warning_count_;
  if (++per_kind_["W:" + kind] <= kSpelledOutPerKind) warnings_.push_back(message);
}

void CheckReport::figure(const std::string& name, const std::string& value) { figures_.emplace_back(name, value); }

std::map<std::string, std::uint64_t> CheckReport::suppressed() const {
  std::map<std::string, std::uint64_t> out;
  for (const auto& [kind, n] : per_kind_) {
    if (n > kSpelledOutPerKind) out[kind] = n - kSpelledOutPerKind;
  }
  return out;
}

namespace check {

std::string fmt_count(std::uint64_t n) { return std::to_string(n); }

CounterStep counter_step(std::uint64_t previous, std::uint64_t current, int bits) {
  const std::uint64_t modulus_mask = bits >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1;
  const std::uint64_t forward = (current - previous) & modulus_mask;
  CounterStep step;
  if (forward == 0) {
    step.repeated = true;
  } else if (forward > modulus_mask / 2) {
    step.backwards = true;
    step.back_by = (previous - current) & modulus_mask;
  } else {
    step.missing = forward - 1;
  }
  return step;
}

namespace {

void check_manifest_counts(CheckContext& ctx) {
  if (!ctx.manifest) return;
  for (const auto& [name, stats] : ctx.manifest->files) {
    const fs::path p = fs::path(ctx.dir) / name;
    std::error_code ec;
    const auto size = fs::file_size(p, ec);
    if (ec) {
      ctx.report.error("manifest-file", "manifest.json lists " + name + " but it cannot be read: " + ec.message());
      continue;
    }
    if (size != stats.bytes) {
      ctx.report.error("manifest-bytes", "manifest.json says " + name + " has " + fmt_count(stats.bytes) +
                                             " bytes, the file has " + fmt_count(size));
    }
    const auto it = ctx.streams.find(name);
    if (it != ctx.streams.end() && it->second.records != stats.records) {
      ctx.report.error("manifest-records", "manifest.json says " + name + " has " + fmt_count(stats.records) +
                                               " records, " + fmt_count(it->second.records) + " were read");
    }
  }
  for (const char* stream : {kLidarPcap, kCanLog, kImuXbus}) {
    if (!ctx.manifest->files.count(stream))
      ctx.report.error("manifest-file", std::string("manifest.json does not list ") + stream);
  }
}

void check_tails(CheckContext& ctx) {
  for (const auto& [name, s] : ctx.streams) {
    if (s.tail.empty()) continue;
    const std::string msg = io::describe(s.tail, name, s.record_name);
    if (ctx.tails_allowed) {
      ctx.report.warning("tail", msg);
    } else {
      ctx.report.error("tail", msg + " (the manifest says the bundle was closed cleanly)");
    }
  }
}

void check_clock_overlap(CheckContext& ctx) {
  // lidar.pcap and can.log share the host's realtime clock, so their spans must overlap.
  if (ctx.lidar_last_host_ns == 0 || ctx.can_last_host_ns == 0) return;
  const HostNs slack = 2 * kNsPerSecond;
  if (ctx.lidar_first_host_ns > ctx.can_last_host_ns + slack ||
      ctx.can_first_host_ns > ctx.lidar_last_host_ns + slack) {
    ctx.report.error("clock",
                     "lidar.pcap and can.log cover disjoint host-time spans: they were not stamped by one clock");
  }
}

}  // namespace
}  // namespace check

CheckReport check_bundle(const std::string& dir, const CheckOptions& options) {
  CheckReport report;
  if (!fs::is_directory(dir)) {
    report.error("layout", dir + ": not a directory");
    return report;
  }
  check::CheckContext ctx(dir, report);
  const fs::path root(dir);
  // With --rig the manifest is not needed to read the streams (capture-bundle.md "Rules"): its
  // problems are warnings then, errors otherwise.
  const bool have_rig_file = !options.rig_path.empty();
  auto manifest_problem = [&](const std::string& message) {
    if (have_rig_file) {
      report.warning("manifest", message + " (the rig comes from " + options.rig_path + ")");
    } else {
      report.error("manifest", message);
    }
  };
  std::error_code ec;
  if (fs::symlink_status(root / kManifest, ec).type() != fs::file_type::not_found) {
    try {
      ctx.manifest = read_manifest((root / kManifest).string());
    } catch (const std::exception& e) {
      manifest_problem(e.what());
    }
  } else {
    manifest_problem(dir + ": manifest.json is missing");
  }
  if (ctx.manifest) {
    if (ctx.manifest->format_version != kBundleFormatVersion) {
      manifest_problem("manifest.json: format_version " + std::to_string(ctx.manifest->format_version) +
                       " (this software reads " + std::to_string(kBundleFormatVersion) + ")");
    }
    report.figure("closing state", to_string(ctx.manifest->closing_state));
    report.figure("software", ctx.manifest->software_version);
    if (ctx.manifest->closing_state == ClosingState::kRecording && !options.allow_open) {
      report.error("manifest",
                   "manifest.json: closing_state is 'recording': the bundle was never closed "
                   "(run `armap-bundle recover` or pass --allow-open)");
    }
    ctx.tails_allowed = ctx.manifest->closing_state != ClosingState::kClean;
  } else {
    ctx.tails_allowed = true;  // no manifest says the bundle was closed cleanly
  }
  try {
    if (have_rig_file) {
      ctx.rig = config::load_rig_config(options.rig_path);
    } else if (ctx.manifest) {
      ctx.rig = config::parse_rig_config(ctx.manifest->rig_yaml, (root / kManifest).string() + " (rig_yaml)");
    } else {
      report.error("rig", "no rig: the manifest is unreadable and no --rig was given");
      return report;
    }
  } catch (const std::exception& e) {
    report.error("rig", e.what());
    return report;
  }

  for (const char* f : {kLidarPcap, kCanLog, kImuXbus}) {
    if (!fs::exists(root / f)) report.error("layout", std::string(f) + " is missing");
  }
  // CAN first: the IMU and capture checks use the pulses and PPS it found.
  if (fs::exists(root / kCanLog)) check::check_can_stream(ctx);
  if (fs::exists(root / kLidarPcap)) check::check_lidar_stream(ctx);
  if (fs::exists(root / kImuXbus)) check::check_imu_stream(ctx);
  check::check_captures(ctx);
  if (fs::exists(root / kGroundTruthDir)) check::check_ground_truth(ctx);
  check::check_tails(ctx);
  check::check_clock_overlap(ctx);
  check::check_manifest_counts(ctx);
  return report;
}

}  // namespace armap::bundle
