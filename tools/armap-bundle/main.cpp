// armap-bundle: inspects capture bundles.
//   armap-bundle check DIR [--rig FILE] [--allow-open]   validate against the bundle spec
//   armap-bundle info DIR                                what the manifest says
//   armap-bundle recover DIR [--rig FILE]                close a bundle cut off mid-recording
#include <cstdio>
#include <exception>
#include <string>

#include "../common/cli_args.hpp"
#include "armap/bundle/bundle_check.hpp"
#include "armap/bundle/bundle_layout.hpp"
#include "armap/bundle/bundle_recovery.hpp"
#include "armap/bundle/manifest.hpp"

namespace {

constexpr const char* kUsage =
    "usage: armap-bundle check DIR [--rig FILE] [--allow-open]\n"
    "       armap-bundle info DIR\n"
    "       armap-bundle recover DIR [--rig FILE]\n"
    "  check   validates every stream of the bundle against capture-bundle.md and the rig, prints\n"
    "          what it counted and exits 1 on any violation\n"
    "  info    prints the manifest: software, closing state, time span and per-file counts\n"
    "  recover rewrites the manifest of a bundle whose recording was cut off (state 'recording')\n"
    "          with the records really there and state 'recovered'; the streams are not touched\n";

int run_check(const std::string& dir, const armap::bundle::CheckOptions& options) {
  const armap::bundle::CheckReport report = armap::bundle::check_bundle(dir, options);
  std::printf("bundle %s\n", dir.c_str());
  for (const auto& [name, value] : report.figures()) std::printf("  %-24s %s\n", name.c_str(), value.c_str());
  for (const auto& w : report.warnings()) std::printf("warning: %s\n", w.c_str());
  for (const auto& e : report.errors()) std::printf("error: %s\n", e.c_str());
  for (const auto& [kind, n] : report.suppressed()) {
    std::printf("  (%llu more %s of kind %s)\n", static_cast<unsigned long long>(n),
                kind[0] == 'E' ? "errors" : "warnings", kind.substr(2).c_str());
  }
  std::printf("%s: %llu errors, %llu warnings\n", report.ok() ? "OK" : "INVALID",
              static_cast<unsigned long long>(report.error_count()),
              static_cast<unsigned long long>(report.warning_count()));
  return report.ok() ? 0 : 1;
}

int run_recover(const std::string& dir, const std::string& rig_path) {
  armap::bundle::BundleOpenOptions options;
  options.rig_path = rig_path;
  const auto result = armap::bundle::recover_bundle(dir, options);
  std::printf("recovered %s\n", dir.c_str());
  for (const auto& t : result.tails) {
    std::printf("  %-24s %10llu complete records\n", t.file.c_str(), static_cast<unsigned long long>(t.records));
  }
  // The streams stay as they are (append-only): readers drop these tails again, and say so.
  for (const auto& t : result.tails) {
    if (!t.tail.empty()) std::printf("dropped: %s (left in the file)\n", t.describe().c_str());
  }
  return 0;
}

int run_info(const std::string& dir) {
  const auto m = armap::bundle::read_manifest(dir + "/" + armap::bundle::kManifest);
  std::printf("bundle         %s\n", dir.c_str());
  std::printf("format         %d\n", m.format_version);
  std::printf("software       %s\n", m.software_version.c_str());
  std::printf("closing state  %s\n", armap::bundle::to_string(m.closing_state));
  std::printf("host time      %s .. %s (%.1f s)\n", armap::format_iso8601(m.start_host_ns / 1000).c_str(),
              armap::format_iso8601(m.end_host_ns / 1000).c_str(),
              static_cast<double>(m.end_host_ns - m.start_host_ns) * 1e-9);
  std::printf("rig            %s\n", m.rig_source.c_str());
  for (const auto& [name, st] : m.files) {
    std::printf("  %-30s %12llu bytes %10llu records\n", name.c_str(), static_cast<unsigned long long>(st.bytes),
                static_cast<unsigned long long>(st.records));
  }
  if (!m.extra.empty()) std::printf("extra          %s\n", m.extra.dump().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  armap::tools::CliArgs args(argc, argv, kUsage);
  try {
    armap::bundle::CheckOptions options;
    options.rig_path = args.value("--rig", "");
    options.allow_open = args.flag("--allow-open");
    const auto pos = args.positional();
    args.reject_unknown();
    if (pos.size() != 2) throw std::runtime_error("expected a command and a bundle folder");
    if (pos[0] == "check") return run_check(pos[1], options);
    if (pos[0] == "info") return run_info(pos[1]);
    if (pos[0] == "recover") return run_recover(pos[1], options.rig_path);
    throw std::runtime_error("unknown command '" + pos[0] + "'");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "armap-bundle: %s\n%s", e.what(), kUsage);
    return 2;
  }
}
