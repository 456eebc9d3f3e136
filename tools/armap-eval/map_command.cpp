#include "map_command.hpp"

#include <cstdio>
#include <filesystem>

#include "armap/io/durable_file.hpp"
#include "armap/tools/json_output.hpp"
#include "armap/tools/number_options.hpp"
#include "armap/tools/tool_cli.hpp"

namespace armap::tools {

CLI::App* declare_map(CLI::App& app, MapCommandOptions& o) {
  CLI::App* sub = app.add_subcommand(
      "map",
      "Mean / median / RMS distance of a map's points to the ground-truth surface (errors above --ignore-above "
      "ignored and counted), completeness of the surface the walk could see, error_topview.png and "
      "error_histogram.png.");
  MapEvalRequest& r = o.request;
  sub->add_option("--gt", r.gt_path, "ground-truth map (PLY with normals: BUNDLE/ground_truth/map.ply)")->required();
  sub->add_option("--est", r.est_path, "the estimated map (PLY), in the ground truth's frame")->required();
  sub->add_flag("--align", r.align, "align the estimate first (point-to-plane ICP from its own pose)");
  sub->add_option("--visible", r.visible_path,
                  "the ground-truth samples the walk could see (default: visible_map.ply beside --gt, else cast from "
                  "trajectory.tum and extrinsics.yaml beside it)");
  sub->add_option("--out", r.out_dir, "folder for eval_map.json and the PNGs (created; default: the --est folder)");
  add_real_option(*sub, "--ignore-above", r.ignore_above_m, "errors above this are ignored (and counted), m",
                  {0.0, 10.0, true, false, "a distance to the surface"});
  add_real_option(*sub, "--complete-within", r.complete_within_m,
                  "a visible sample is covered by an estimated point this near, m",
                  {0.0, 1.0, true, false, "a distance to the surface"});
  sub->add_flag("--quiet", o.quiet, "no progress on stderr");
  return sub;
}

ExitCode run_map(const MapCommandOptions& o) {
  MapEvalRequest r = o.request;
  if (r.out_dir.empty()) r.out_dir = std::filesystem::path(r.est_path).parent_path().string();
  if (r.out_dir.empty()) r.out_dir = ".";
  std::filesystem::create_directories(r.out_dir);
  ProgressReporter progress("armap-eval", o.quiet);
  const MapEvalOutcome out = evaluate_map_files(r, progress);
  progress.finish();
  nlohmann::json doc = json_document("armap-eval");
  doc.update(out.json);
  const std::string json_path = (std::filesystem::path(r.out_dir) / "eval_map.json").string();
  io::write_file_durably(json_path, doc.dump(2) + "\n");
  std::fputs(out.table.c_str(), stdout);
  std::printf("%-22s %s\n", "written", json_path.c_str());
  return ExitCode::kOk;
}

}  // namespace armap::tools
