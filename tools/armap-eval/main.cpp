// armap-eval: how far an estimated trajectory is from ground truth. ATE after Umeyama alignment
// (evo_ape), KITTI drift over path segments and evo_rpe over a time delta; a table on stdout and
// optionally JSON for scripts and the aligned estimate as TUM for plots.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "armap/eval/association.hpp"
#include "armap/eval/ate.hpp"
#include "armap/eval/rpe.hpp"
#include "armap/io/durable_file.hpp"
#include "armap/io/tum.hpp"
#include "armap/mapping/report_page.hpp"
#include "armap/tools/number_options.hpp"
#include "armap/tools/tool_cli.hpp"
#include "armap/tools/progress.hpp"
#include "map_command.hpp"
#include "report.hpp"
#include "run_evaluation.hpp"
#include "sharpness_command.hpp"

namespace {

namespace fs = std::filesystem;
namespace eval = armap::eval;
namespace tools = armap::tools;
using tools::ExitCode;

struct Options {
  std::string ref_path, est_path, json_path, aligned_path, align = "se3";
  std::string bundle_dir, odom_dir;
  double segment_m = 10.0, delta_s = 1.0, max_gap_s = 0.02;
  bool allow_partial = false;
  bool no_map = false, map_icp = false, quiet = false;
};

void declare_options(CLI::App& app, Options& o) {
  app.add_option("BUNDLE_DIR", o.bundle_dir, "a simulated bundle: ref = BUNDLE_DIR/ground_truth/trajectory.tum");
  app.add_option("ODOM_DIR", o.odom_dir,
                 "an armap-odom or armap-map output: est = ODOM_DIR/trajectory.tum, and map.ply, mounts.yaml, "
                 "loops.json when there; JSON to ODOM_DIR/eval.json unless --json");
  app.add_option("--ref", o.ref_path, "reference trajectory (TUM)");
  app.add_option("--est", o.est_path, "estimated trajectory (TUM)");
  app.add_option("--align", o.align, "alignment of the estimate before ATE and RPE (as evo_ape -a)")
      ->check(CLI::IsMember({"se3", "sim3", "none"}))
      ->capture_default_str();
  tools::add_real_option(app, "--segment", o.segment_m, "drift segment length in metres of reference path",
                         {0.0, 1e5, true, false, "a length of path"});
  tools::add_real_option(app, "--delta", o.delta_s, "RPE delta in seconds", {0.0, 86400.0, true, false, "a time span"});
  tools::add_real_option(app, "--max-gap", o.max_gap_s,
                         "reject an estimated pose farther than this many seconds from a reference sample",
                         {0.0, 60.0, true, false, "an association tolerance"});
  app.add_option("--json", o.json_path, "write all figures as JSON to this file");
  app.add_option("--aligned", o.aligned_path, "write the whole estimate moved by the alignment (TUM)");
  app.add_flag("--no-map", o.no_map, "BUNDLE_DIR DIR: do not evaluate DIR/map.ply (the slow part)");
  app.add_flag("--map-icp", o.map_icp,
               "BUNDLE_DIR DIR: refine the map's alignment (the trajectory's) by point-to-plane ICP onto the truth");
  app.add_flag("--quiet", o.quiet, "no progress on stderr");
  app.add_flag("--allow-partial", o.allow_partial,
               "score a run that did not complete (ODOM_DIR/trajectory.tum.partial); without it such a run is "
               "refused with exit status 1");
}

void require_file(const std::string& path, const char* what) {
  if (!fs::is_regular_file(path)) throw std::runtime_error(std::string(what) + " " + path + ": no such file");
}

void write_aligned(const std::string& path, const std::vector<eval::StampedPose>& est, const eval::Alignment& a) {
  std::vector<armap::io::TumPose> out;
  out.reserve(est.size());
  for (const eval::StampedPose& p : est) out.push_back({p.t_s, eval::apply(a, p.pose)});
  armap::io::write_tum(path, out);
}

// An AR Map folder's report.html again, now with the evaluation (armap-map wrote it without one).
// A folder armap-map did not write (an armap-odom run: no armap.json) gets none.
void write_report_page(const std::string& dir, const std::string& table) {
  const fs::path index = fs::path(dir) / "armap.json";
  if (!fs::is_regular_file(index)) return;
  const auto read = [](const fs::path& p) {
    std::ifstream in(p);
    return in ? nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false) : nlohmann::json();
  };
  armap::mapping::ReportPage page;
  page.ar_map = read(index);
  page.summary = read(fs::path(dir) / "summary.json");
  page.title = "AR Map of " + fs::path(page.ar_map.value("bundle", std::string(dir))).filename().string();
  page.evaluation = table;
  for (const char* picture : {"error_topview.png", "error_histogram.png", "mesh_eval/error_topview.png"}) {
    if (fs::is_regular_file(fs::path(dir) / picture)) page.evaluation_pictures.emplace_back(picture);
  }
  armap::io::write_file_durably((fs::path(dir) / "report.html").string(), armap::mapping::report_html(page));
}

ExitCode run(const Options& o) {
  std::string ref_path = o.ref_path, est_path = o.est_path, json_path = o.json_path;
  const std::string& aligned_path = o.aligned_path;
  const eval::AlignMode align = eval::parse_align_mode(o.align);
  const double segment_m = o.segment_m, delta_s = o.delta_s, max_gap_s = o.max_gap_s;
  if (!o.bundle_dir.empty()) {
    if (o.odom_dir.empty() || !ref_path.empty() || !est_path.empty()) {
      throw tools::UsageError("give either --ref and --est, or BUNDLE_DIR ODOM_DIR");
    }
    const std::vector<std::string> dirs = {o.bundle_dir, o.odom_dir};
    ref_path = (fs::path(dirs[0]) / "ground_truth" / "trajectory.tum").string();
    est_path = (fs::path(dirs[1]) / "trajectory.tum").string();
    if (json_path.empty()) json_path = (fs::path(dirs[1]) / "eval.json").string();
  }
  if (ref_path.empty() || est_path.empty()) throw tools::UsageError("--ref and --est are required");
  require_file(ref_path, "reference");
  est_path = eval::complete_trajectory_path(est_path, o.allow_partial);

  const std::vector<eval::StampedPose> ref = eval::load_tum_trajectory(ref_path);
  const std::vector<eval::StampedPose> est = eval::load_tum_trajectory(est_path);
  const std::vector<eval::PosePair> pairs = eval::associate(est, ref, max_gap_s);
  if (pairs.empty()) {
    char buf[512];
    std::snprintf(buf, sizeof(buf),
                  "no estimated pose lies within %.3f s of reference samples -- do the time bases differ?\n"
                  "  reference %s: t = %.6f .. %.6f s\n  estimate  %s: t = %.6f .. %.6f s",
                  max_gap_s, ref_path.c_str(), ref.front().t_s, ref.back().t_s, est_path.c_str(), est.front().t_s,
                  est.back().t_s);
    throw std::runtime_error(buf);
  }

  armap::tools::EvalReport r;
  r.ref_path = ref_path;
  r.est_path = est_path;
  r.ref_poses = ref.size();
  r.est_poses = est.size();
  r.align = align;
  r.duration_s = pairs.back().t_s - pairs.front().t_s;
  r.path_length_m = eval::reference_distance_m(pairs).back();
  r.ate = eval::compute_ate(pairs, align);
  // Relative errors are invariant to the rigid part; the Sim(3) scale still matters (evo_rpe -as).
  const std::vector<eval::PosePair> aligned = eval::apply_alignment(pairs, r.ate.alignment);
  r.drift = eval::compute_drift(aligned, segment_m);
  r.rpe_delta_s = delta_s;
  r.rpe = eval::compute_rpe_delta(aligned, delta_s);

  std::fputs(armap::tools::format_table(r).c_str(), stdout);
  nlohmann::json doc = armap::tools::to_json(r);
  std::string run_table;
  if (!o.bundle_dir.empty()) {
    // The rest of the run: the map, ghosts, mounts and loops, each where DIR has it.
    armap::tools::RunEvalRequest run_request;
    run_request.bundle_dir = o.bundle_dir;
    run_request.run_dir = o.odom_dir;
    run_request.T_gt_est = r.ate.alignment.T;
    run_request.align_map = o.map_icp;
    run_request.skip_map = o.no_map;
    tools::ProgressReporter progress("armap-eval", o.quiet);
    armap::tools::evaluate_run_pieces(run_request, doc, run_table, progress);
    progress.finish();
    std::fputs(run_table.c_str(), stdout);
  }
  if (!json_path.empty()) {
    std::ofstream f(json_path, std::ios::trunc);
    f << doc.dump(2) << '\n';
    f.close();
    if (!f) throw std::runtime_error("cannot write " + json_path);
  }
  if (!aligned_path.empty()) write_aligned(aligned_path, est, r.ate.alignment);
  if (!o.bundle_dir.empty()) write_report_page(o.odom_dir, armap::tools::format_table(r) + run_table);
  return ExitCode::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  tools::ToolCli cli("armap-eval",
                     "ATE (Umeyama SE(3)/Sim(3)), drift over path segments and RPE of an estimated trajectory "
                     "against ground truth (evo_ape, KITTI, evo_rpe); a table on stdout, JSON for scripts.");
  Options o;
  declare_options(cli.app(), o);
  tools::SharpnessOptions sharpness;
  CLI::App* sharpness_cmd = tools::declare_sharpness(cli.app(), sharpness);
  tools::MapCommandOptions map_options;
  CLI::App* map_cmd = tools::declare_map(cli.app(), map_options);
  return cli.run(argc, argv, [&] {
    if (sharpness_cmd->parsed()) return tools::run_sharpness(sharpness);
    if (map_cmd->parsed()) return tools::run_map(map_options);
    return run(o);
  });
}
