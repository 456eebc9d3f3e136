#include "report.hpp"

#include <cstdarg>
#include <cstdio>
#include <numbers>

namespace armap::tools {

std::string line(const char* fmt, ...) {
  char buf[320];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof(buf), fmt, args);
  va_end(args);
  return buf;
}

namespace {

// "rmse mean median max" of one error, or why there is none.
std::string stats_row(const char* label, const eval::ErrorStats& s, const char* unit, const char* none_reason) {
  if (s.n == 0) return line("%-18s n/a (%s)\n", label, none_reason);
  return line("%-18s rmse %9.4f  mean %9.4f  median %9.4f  max %9.4f  %s\n", label, s.rmse, s.mean, s.median, s.max,
              unit);
}

nlohmann::json stats_json(const eval::ErrorStats& s) {
  return {{"n", s.n},         {"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median},
          {"std", s.std_dev}, {"min", s.min},   {"max", s.max}};
}

}  // namespace

std::string format_table(const EvalReport& r) {
  const eval::Alignment& a = r.ate.alignment;
  std::string out;
  out += line("%-18s %zu (estimate %zu poses, reference %zu)\n", "pairs", r.ate.pairs, r.est_poses, r.ref_poses);
  out += line("%-18s %.3f s\n", "duration", r.duration_s);
  out += line("%-18s %.3f m (reference, over the pairs)\n", "path length", r.path_length_m);
  out += line("%-18s %s  |t| %.4f m  rot %.4f deg  scale %.6f\n", "alignment", eval::align_mode_name(r.align),
              a.T.translation().norm(), so3_log(a.T.rotation()).norm() * 180.0 / std::numbers::pi, a.scale);
  out += stats_row("ATE translation", r.ate.translation_m, "m", "");
  out += stats_row("ATE rotation", r.ate.rotation_deg, "deg", "");
  const std::string short_path = line("path shorter than %.1f m", r.drift.segment_m);
  out += stats_row(line("drift %g m t", r.drift.segment_m).c_str(), r.drift.translation_pct, "%", short_path.c_str());
  out += stats_row(line("drift %g m r", r.drift.segment_m).c_str(), r.drift.rotation_deg_per_m, "deg/m",
                   short_path.c_str());
  out += line("%-18s %zu\n", "drift segments", r.drift.segments);
  const std::string short_time = line("trajectory shorter than %.2f s", r.rpe_delta_s);
  out += stats_row(line("RPE %g s t", r.rpe_delta_s).c_str(), r.rpe.translation_m, "m", short_time.c_str());
  out += stats_row(line("RPE %g s r", r.rpe_delta_s).c_str(), r.rpe.rotation_deg, "deg", short_time.c_str());
  return out;
}

nlohmann::json to_json(const EvalReport& r) {
  const eval::Alignment& a = r.ate.alignment;
  const Eigen::Quaterniond& q = a.T.rotation();
  const Eigen::Vector3d& t = a.T.translation();
  return {
      {"reference", r.ref_path},
      {"estimate", r.est_path},
      {"reference_poses", r.ref_poses},
      {"estimate_poses", r.est_poses},
      {"pairs", r.ate.pairs},
      {"duration_s", r.duration_s},
      {"path_length_m", r.path_length_m},
      {"alignment",
       {{"mode", eval::align_mode_name(r.align)},
        {"translation_m", {t.x(), t.y(), t.z()}},
        {"quaternion_xyzw", {q.x(), q.y(), q.z(), q.w()}},
        {"scale", a.scale}}},
      {"ate", {{"translation_m", stats_json(r.ate.translation_m)}, {"rotation_deg", stats_json(r.ate.rotation_deg)}}},
      {"drift",
       {{"segment_m", r.drift.segment_m},
        {"segments", r.drift.segments},
        {"translation_pct", stats_json(r.drift.translation_pct)},
        {"rotation_deg_per_m", stats_json(r.drift.rotation_deg_per_m)}}},
      {"rpe",
       {{"delta_s", r.rpe_delta_s},
        {"pairs", r.rpe.pairs},
        {"translation_m", stats_json(r.rpe.translation_m)},
        {"rotation_deg", stats_json(r.rpe.rotation_deg)}}},
  };
}

}  // namespace armap::tools
