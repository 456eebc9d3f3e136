// armap-bundle: inspects capture bundles.
//   armap-bundle check DIR [--rig FILE] [--allow-open] [--json]   validate against the bundle spec
//   armap-bundle info DIR                                         what the manifest says
//   armap-bundle recover DIR [--rig FILE]                         close a bundle cut off mid-recording
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "armap/bundle/bundle_check.hpp"
#include "armap/bundle/bundle_layout.hpp"
#include "armap/bundle/bundle_recovery.hpp"
#include "armap/bundle/manifest.hpp"
#include "armap/tools/json_output.hpp"
#include "armap/tools/tool_cli.hpp"

namespace {

namespace tools = armap::tools;
using tools::ExitCode;

void print_check(const std::string& dir, const armap::bundle::CheckReport& report) {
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
}

// The --json document of `check` (README, "Tool output as JSON").
nlohmann::json check_json(const std::string& dir, const armap::bundle::CheckReport& report) {
  nlohmann::json j = tools::json_document("armap-bundle");
  j["command"] = "check";
  j["bundle"] = dir;
  j["ok"] = report.ok();
  j["error_count"] = report.error_count();
  j["warning_count"] = report.warning_count();
  j["figures"] = nlohmann::json::object();
  for (const auto& [name, value] : report.figures()) j["figures"][name] = value;
  j["errors"] = report.errors();
  j["warnings"] = report.warnings();
  j["suppressed"] = nlohmann::json::array();
  for (const auto& [kind, n] : report.suppressed()) {
    j["suppressed"].push_back({{"severity", kind[0] == 'E' ? "error" : "warning"}, {"kind", kind.substr(2)}, {"count", n}});
  }
  return j;
}

ExitCode run_check(const std::string& dir, const armap::bundle::CheckOptions& options, bool json) {
  const armap::bundle::CheckReport report = armap::bundle::check_bundle(dir, options);
  if (json) {
    tools::print_json(check_json(dir, report));
  } else {
    print_check(dir, report);
  }
  return report.ok() ? ExitCode::kOk : ExitCode::kFailure;
}

ExitCode run_recover(const std::string& dir, const std::string& rig_path) {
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
  return ExitCode::kOk;
}

ExitCode run_info(const std::string& dir) {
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
  return ExitCode::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  tools::ToolCli cli("armap-bundle", "Inspects capture bundles (capture-bundle.md).");
  CLI::App& app = cli.app();
  app.require_subcommand(1);

  std::string dir;
  armap::bundle::CheckOptions check_options;
  bool json = false;
  CLI::App* check = app.add_subcommand(
      "check", "Validates every stream of the bundle against capture-bundle.md and the rig, prints what it counted; "
               "exit status 1 on any violation");
  check->add_option("DIR", dir, "the bundle folder")->required();
  check->add_option("--rig", check_options.rig_path, "rig file instead of the one copied into the manifest");
  check->add_flag("--allow-open", check_options.allow_open, "accept a bundle whose manifest still says 'recording'");
  check->add_flag("--json", json, "print the report as one JSON document on stdout");

  CLI::App* info = app.add_subcommand("info", "Prints the manifest: software, closing state, time span, per-file counts");
  info->add_option("DIR", dir, "the bundle folder")->required();

  std::string recover_rig;
  CLI::App* recover = app.add_subcommand(
      "recover", "Rewrites the manifest of a bundle whose recording was cut off (state 'recording') with the records "
                 "really there and state 'recovered'; the streams are not touched");
  recover->add_option("DIR", dir, "the bundle folder")->required();
  recover->add_option("--rig", recover_rig, "rig file instead of the one copied into the manifest");

  return cli.run(argc, argv, [&] {
    if (check->parsed()) return run_check(dir, check_options, json);
    if (info->parsed()) return run_info(dir);
    return run_recover(dir, recover_rig);
  });
}
