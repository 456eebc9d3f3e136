// armap-eval: how far an estimated trajectory is from ground truth. ATE after Umeyama alignment
// (evo_ape), KITTI drift over path segments and evo_rpe over a time delta; a table on stdout and
// optionally JSON for scripts and the aligned estimate as TUM for plots.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../common/cli_args.hpp"
#include "armap/eval/association.hpp"
#include "armap/eval/ate.hpp"
#include "armap/eval/rpe.hpp"
#include "armap/io/tum.hpp"
#include "report.hpp"
#include "sharpness_command.hpp"

namespace {

constexpr const char* kUsage =
    "usage: armap-eval --ref REF.tum --est EST.tum [options]\n"
    "       armap-eval BUNDLE_DIR ODOM_DIR [options]\n"
    "       armap-eval sharpness ODOM_DIR [--radius 0.15] [--ply OUT.ply]  (no ground truth needed;\n"
    "                  see armap-eval sharpness --help)\n"
    "  (ref = BUNDLE_DIR/ground_truth/trajectory.tum, est = ODOM_DIR/trajectory.tum,\n"
    "   JSON to ODOM_DIR/eval.json unless --json is given)\n"
    "options:\n"
    "  --align se3|sim3|none  alignment of the estimate before ATE and RPE (default se3, as evo_ape -a)\n"
    "  --segment M            drift segment length in metres of reference path (default 10)\n"
    "  --delta S              RPE delta in seconds (default 1)\n"
    "  --max-gap S            reject an estimated pose farther than S from a reference sample (default 0.02)\n"
    "  --json OUT.json        write all figures as JSON\n"
    "  --aligned OUT.tum      write the whole estimate moved by the alignment\n"
    "  --allow-partial        score a run that did not complete (ODOM_DIR/trajectory.tum.partial);\n"
    "                         without it such a run is refused with exit status 1\n";

namespace fs = std::filesystem;
namespace eval = armap::eval;

void require_file(const std::string& path, const char* what) {
  if (!fs::is_regular_file(path)) throw std::runtime_error(std::string(what) + " " + path + ": no such file");
}

void write_aligned(const std::string& path, const std::vector<eval::StampedPose>& est, const eval::Alignment& a) {
  std::vector<armap::io::TumPose> out;
  out.reserve(est.size());
  for (const eval::StampedPose& p : est) out.push_back({p.t_s, eval::apply(a, p.pose)});
  armap::io::write_tum(path, out);
}

int run(int argc, char** argv) {
  armap::tools::CliArgs args(argc, argv, kUsage);
  std::string ref_path = args.value("--ref", "");
  std::string est_path = args.value("--est", "");
  std::string json_path = args.value("--json", "");
  const std::string aligned_path = args.value("--aligned", "");
  const eval::AlignMode align = eval::parse_align_mode(args.value("--align", "se3"));
  const double segment_m = args.double_value("--segment", 10.0);
  const double delta_s = args.double_value("--delta", 1.0);
  const double max_gap_s = args.double_value("--max-gap", 0.02);
  const bool allow_partial = args.flag("--allow-partial");
  const std::vector<std::string> dirs = args.positional();
  args.reject_unknown();
  if (!dirs.empty()) {
    if (dirs.size() != 2 || !ref_path.empty() || !est_path.empty()) {
      throw std::runtime_error("give either --ref and --est, or BUNDLE_DIR ODOM_DIR");
    }
    ref_path = (fs::path(dirs[0]) / "ground_truth" / "trajectory.tum").string();
    est_path = (fs::path(dirs[1]) / "trajectory.tum").string();
    if (json_path.empty()) json_path = (fs::path(dirs[1]) / "eval.json").string();
  }
  if (ref_path.empty() || est_path.empty()) throw std::runtime_error("--ref and --est are required (see --help)");
  require_file(ref_path, "reference");
  est_path = eval::complete_trajectory_path(est_path, allow_partial);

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
  if (!json_path.empty()) {
    std::ofstream f(json_path, std::ios::trunc);
    f << armap::tools::to_json(r).dump(2) << '\n';
    f.close();
    if (!f) throw std::runtime_error("cannot write " + json_path);
  }
  if (!aligned_path.empty()) write_aligned(aligned_path, est, r.ate.alignment);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc >= 2 && std::string(argv[1]) == "sharpness") return armap::tools::run_sharpness(argc - 1, argv + 1);
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "armap-eval: %s\n", e.what());
    return 1;
  }
}
