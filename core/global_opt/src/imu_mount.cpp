#include "armap/global_opt/imu_mount.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace armap::global_opt {
namespace {

constexpr double kGravity = 9.80665;
constexpr double kHeld = 1e16;  // the prior weight that holds an axis at the rig's value

struct Sample {
  double t = 0.0;  // s since the first stamp
  Eigen::Vector3d gyro, accel;
};

// The trajectory, interpolated between its stamps (slerp, linear position).
class Track {
 public:
  Track(std::vector<double> t, const std::vector<Pose3d>& poses) : t_(std::move(t)), poses_(poses) {}
  double front() const { return t_.front(); }
  double back() const { return t_.back(); }
  std::size_t size() const { return t_.size(); }
  double time(std::size_t k) const { return t_[k]; }
  const Pose3d& pose(std::size_t k) const { return poses_[k]; }
  Eigen::Quaterniond rotation_at(double s) const {
    const auto it = std::upper_bound(t_.begin(), t_.end(), s);
    if (it == t_.begin()) return poses_.front().rotation();
    if (it == t_.end()) return poses_.back().rotation();
    const std::size_t j = static_cast<std::size_t>(it - t_.begin()) - 1;
    const double u = (s - t_[j]) / (t_[j + 1] - t_[j]);
    return poses_[j].rotation().slerp(u, poses_[j + 1].rotation());
  }

 private:
  std::vector<double> t_;
  const std::vector<Pose3d>& poses_;
};

// The IMU's samples, with the segments between neighbours as the unit of integration: the signals
// are taken as linear between samples, a segment longer than max_gap means the IMU was silent.
class Signals {
 public:
  Signals(std::vector<Sample> samples, double max_gap) : s_(std::move(samples)), max_gap_(max_gap) {}

  // Calls f(mid, length, gyro, accel) for each piece of [a, b] between samples (cut at a and b),
  // the signals at the piece's midpoint; false when [a, b] is not covered without a gap.
  template <typename F>
  bool for_each_piece(double a, double b, F&& f) const {
    if (s_.size() < 2 || s_.front().t > a || s_.back().t < b) return false;
    auto it = std::upper_bound(s_.begin(), s_.end(), a, [](double x, const Sample& s) { return x < s.t; });
    std::size_t i = static_cast<std::size_t>(it - s_.begin()) - 1;  // s_[i].t <= a < s_[i+1].t
    for (; i + 1 < s_.size() && s_[i].t < b; ++i) {
      const Sample& p = s_[i];
      const Sample& q = s_[i + 1];
      if (q.t - p.t > max_gap_) return false;
      const double lo = std::max(a, p.t), hi = std::min(b, q.t);
      if (hi <= lo) continue;
      const double mid = 0.5 * (lo + hi);
      const double u = (mid - p.t) / (q.t - p.t);
      f(mid, hi - lo, ((1 - u) * p.gyro + u * q.gyro).eval(), ((1 - u) * p.accel + u * q.accel).eval());
    }
    return true;
  }

 private:
  std::vector<Sample> s_;
  double max_gap_;
};

double median_step(const Track& track) {
  std::vector<double> d;
  for (std::size_t k = 1; k < track.size(); ++k) d.push_back(track.time(k) - track.time(k - 1));
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

// The first stamp at least `span` after stamp k (or size()).
std::size_t stamp_after(const Track& track, std::size_t k, double span) {
  std::size_t j = k + 1;
  while (j < track.size() && track.time(j) - track.time(k) < span) ++j;
  return j;
}

struct RotationWindow {
  double t0, t1;
  Eigen::Vector3d phi_trajectory;  // log(R'(t0)^T R'(t1)), the trajectory's base axes
};

struct RotationSolution {
  Eigen::Quaterniond R_C = Eigen::Quaterniond::Identity();
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  std::size_t windows = 0, outliers = 0;
  double rms = 0.0;
};

// Gauss-Newton on (R_C, b_g): e = R_C^T phi' - log(gyro increment with bias b_g), with the rig's
// mounting tolerance as a prior on R_C; the gyro is integrated again at each iteration's bias.
// held[k]: axis k of R_C's rotation vector is pinned at 0 (the rig's value).
RotationSolution solve_rotation(const std::vector<RotationWindow>& windows, const Signals& signals,
                                const ImuMountParams& params, double overlap, const std::array<bool, 3>& held = {}) {
  RotationSolution sol;
  double sigma = 1e-3;  // rad; replaced by the residual RMS after the first iteration
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  for (int iteration = 0; iteration < 8; ++iteration) {
    H.setZero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    double sum_sq = 0.0;
    std::size_t used = 0, outliers = 0;
    const Eigen::Quaterniond R_C_inv = sol.R_C.conjugate();
    for (std::size_t w = 0; w < windows.size(); ++w) {
      Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
      signals.for_each_piece(windows[w].t0, windows[w].t1, [&](double, double len, const Eigen::Vector3d& gyro, const Eigen::Vector3d&) {
        q = q * so3_exp((gyro - sol.gyro_bias) * len);
      });
      const Eigen::Vector3d v = R_C_inv * windows[w].phi_trajectory;
      const Eigen::Vector3d e = v - so3_log(q.normalized());
      if (iteration > 0 && e.norm() > params.outlier_sigmas * sigma * std::sqrt(3.0)) {
        ++outliers;
        continue;
      }
      Eigen::Matrix<double, 3, 6> J;
      J << so3_hat(v), (windows[w].t1 - windows[w].t0) * Eigen::Matrix3d::Identity();
      H += J.transpose() * J / (sigma * sigma);
      g += J.transpose() * e / (sigma * sigma);
      sum_sq += e.squaredNorm();
      ++used;
    }
    if (used == 0) break;
    const Eigen::Vector3d theta = so3_log(sol.R_C);
    for (int k = 0; k < 3; ++k) {
      const double prior_w = held[static_cast<std::size_t>(k)] ? kHeld : 1.0 / (params.prior_rotation_sigma_rad * params.prior_rotation_sigma_rad);
      H(k, k) += prior_w;
      g(k) += prior_w * theta(k);
    }
    const Eigen::Matrix<double, 6, 1> delta = -H.ldlt().solve(g);
    sol.R_C = (sol.R_C * so3_exp(delta.head<3>())).normalized();
    sol.gyro_bias += delta.tail<3>();
    sol.windows = used;
    sol.outliers = outliers;
    sol.rms = std::sqrt(sum_sq / (3.0 * static_cast<double>(used)));
    sigma = std::max(sol.rms, 1e-6);
  }
  sol.covariance = H.inverse().topLeftCorner<3, 3>() * overlap;
  return sol;
}

struct TranslationSolution {
  Eigen::Vector3d t_C = Eigen::Vector3d::Zero(), bias_mid = Eigen::Vector3d::Zero(),
                  bias_slope = Eigen::Vector3d::Zero(), gravity = Eigen::Vector3d(0, 0, -kGravity);
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  std::size_t windows = 0, outliers = 0;
  double rms = 0.0;
};

// One second divided difference: A x = b with x = (t_C, bias_mid, bias_slope, g).
struct TranslationRow {
  Eigen::Matrix<double, 3, 12> A;
  Eigen::Vector3d b;
};

TranslationSolution solve_translation(const std::vector<TranslationRow>& rows, const ImuMountParams& params,
                                      double overlap, const std::array<bool, 3>& held = {}) {
  using Vec12 = Eigen::Matrix<double, 12, 1>;
  using Mat12 = Eigen::Matrix<double, 12, 12>;
  Vec12 prior_mean = Vec12::Zero();
  prior_mean(11) = -kGravity;
  Vec12 prior_w;
  for (int k = 0; k < 3; ++k) {
    prior_w(k) = held[static_cast<std::size_t>(k)] ? kHeld : 1.0 / std::pow(params.prior_translation_sigma_m, 2);
  }
  prior_w.segment<6>(3).setConstant(1.0 / std::pow(params.prior_accel_bias_sigma, 2));
  prior_w.segment<2>(9).setConstant(1.0 / std::pow(params.prior_gravity_tilt_sigma, 2));
  prior_w(11) = 1.0 / std::pow(params.prior_gravity_z_sigma, 2);
  TranslationSolution sol;
  Vec12 x = prior_mean;
  double sigma = 0.01;  // m/s; replaced by the residual RMS of the first pass
  Mat12 H = Mat12::Zero();
  for (int pass = 0; pass < 3; ++pass) {
    H = prior_w.asDiagonal();
    Vec12 g = prior_w.cwiseProduct(prior_mean);
    double sum_sq = 0.0;
    std::size_t used = 0, outliers = 0;
    for (const TranslationRow& r : rows) {
      if (pass > 0 && (r.A * x - r.b).norm() > params.outlier_sigmas * sigma * std::sqrt(3.0)) {
        ++outliers;
        continue;
      }
      H += r.A.transpose() * r.A / (sigma * sigma);
      g += r.A.transpose() * r.b / (sigma * sigma);
      ++used;
    }
    x = H.ldlt().solve(g);
    for (const TranslationRow& r : rows) {
      const double e = (r.A * x - r.b).norm();
      if (pass > 0 && e > params.outlier_sigmas * sigma * std::sqrt(3.0)) continue;
      sum_sq += e * e;
    }
    sol.windows = used;
    sol.outliers = outliers;
    sol.rms = used > 0 ? std::sqrt(sum_sq / (3.0 * static_cast<double>(used))) : 0.0;
    sigma = std::max(sol.rms, 1e-6);
  }
  sol.t_C = x.segment<3>(0);
  sol.bias_mid = x.segment<3>(3);
  sol.bias_slope = x.segment<3>(6);
  sol.gravity = x.segment<3>(9);
  sol.covariance = H.inverse().topLeftCorner<3, 3>() * overlap;
  return sol;
}

// The axes whose sigma the walk did not bring below prior / ratio.
std::array<bool, 3> unobserved(const Eigen::Matrix3d& covariance, double prior_sigma, double ratio) {
  std::array<bool, 3> held{};
  for (int k = 0; k < 3; ++k) held[static_cast<std::size_t>(k)] = std::sqrt(covariance(k, k)) > prior_sigma / ratio;
  return held;
}

}  // namespace

std::optional<ImuMountEstimate> estimate_imu_mount(const std::vector<TstUs>& stamps,
                                                   const std::vector<Pose3d>& T_map_base,
                                                   const std::vector<ImuSample>& imu, const ImuMountParams& params,
                                                   std::string* why_not) {
  auto fail = [&](const std::string& why) -> std::optional<ImuMountEstimate> {
    if (why_not != nullptr) *why_not = why;
    return std::nullopt;
  };
  if (stamps.size() != T_map_base.size()) return fail("stamps and poses differ in number");
  if (stamps.size() < 3) return fail("fewer than 3 poses");
  const TstUs origin = stamps.front();
  std::vector<double> t;
  t.reserve(stamps.size());
  for (std::size_t k = 0; k < stamps.size(); ++k) {
    if (k > 0 && stamps[k] <= stamps[k - 1]) return fail("stamps not strictly increasing");
    if (!pose_finite(T_map_base[k])) return fail("a pose is not finite");
    t.push_back(1e-6 * static_cast<double>(stamps[k] - origin));
  }
  std::vector<Sample> samples;
  samples.reserve(imu.size());
  for (const ImuSample& s : imu) {
    if (!s.gyro_rad_s.allFinite() || !s.accel_m_s2.allFinite()) continue;
    const double ts = 1e-6 * static_cast<double>(s.tst_us - origin);
    if (!samples.empty() && ts <= samples.back().t) continue;
    samples.push_back({ts, s.gyro_rad_s, s.accel_m_s2});
  }
  if (samples.size() < 2) return fail("no IMU samples");
  const Track track(std::move(t), T_map_base);
  const Signals signals(std::move(samples), params.max_imu_gap_s);
  const double step = median_step(track);

  // Rotation: every window of rotation_window_s that starts at a stamp and has the IMU throughout.
  std::vector<RotationWindow> rotation_windows;
  for (std::size_t k = 0; k + 1 < track.size(); ++k) {
    const std::size_t j = stamp_after(track, k, params.rotation_window_s);
    if (j >= track.size()) break;
    const double t0 = track.time(k), t1 = track.time(j);
    if (!signals.for_each_piece(t0, t1, [](double, double, const Eigen::Vector3d&, const Eigen::Vector3d&) {})) {
      continue;
    }
    rotation_windows.push_back(
        {t0, t1, so3_log(track.pose(k).rotation().conjugate() * track.pose(j).rotation())});
  }
  if (rotation_windows.size() < params.min_windows) {
    return fail(std::to_string(rotation_windows.size()) + " rotation windows with the IMU throughout (fewer than " +
                std::to_string(params.min_windows) + ")");
  }
  const double rotation_overlap = std::max(1.0, params.rotation_window_s / step);
  const RotationSolution free_rotation = solve_rotation(rotation_windows, signals, params, rotation_overlap);
  const std::array<bool, 3> rotation_held =
      unobserved(free_rotation.covariance, params.prior_rotation_sigma_rad, params.observed_prior_ratio);
  const RotationSolution rotation = rotation_held == std::array<bool, 3>{}
                                        ? free_rotation
                                        : solve_rotation(rotation_windows, signals, params, rotation_overlap, rotation_held);

  // Translation: second divided differences about every stamp.
  const double t_first = track.front(), span = std::max(track.back() - track.front(), 1e-9);
  std::vector<TranslationRow> rows;
  for (std::size_t k = 1; k + 1 < track.size(); ++k) {
    std::size_t lo = k;
    while (lo > 0 && track.time(k) - track.time(lo) < params.translation_window_s) --lo;
    const std::size_t hi = stamp_after(track, k, params.translation_window_s);
    if (hi >= track.size() || track.time(k) - track.time(lo) < params.translation_window_s) continue;
    const double tm = track.time(lo), t0 = track.time(k), tp = track.time(hi);
    const double h1 = t0 - tm, h2 = tp - t0;
    const Pose3d &Pm = track.pose(lo), &P0 = track.pose(k), &Pp = track.pose(hi);
    const Eigen::Vector3d dv = (Pp.translation() - P0.translation()) / h2 - (P0.translation() - Pm.translation()) / h1;
    const Eigen::Matrix3d dR = (Pp.rotation_matrix() - P0.rotation_matrix()) / h2 -
                               (P0.rotation_matrix() - Pm.rotation_matrix()) / h1;
    Eigen::Vector3d I_f = Eigen::Vector3d::Zero();
    Eigen::Matrix3d I_R = Eigen::Matrix3d::Zero(), I_Rtau = Eigen::Matrix3d::Zero();
    const bool covered = signals.for_each_piece(tm, tp, [&](double s, double len, const Eigen::Vector3d&, const Eigen::Vector3d& accel) {
      const double kernel = s < t0 ? (s - tm) / h1 : (tp - s) / h2;
      const Eigen::Matrix3d R_B = (track.rotation_at(s) * rotation.R_C).toRotationMatrix();
      const double tau = (s - t_first) / span - 0.5;
      I_f += kernel * len * (R_B * accel);
      I_R += kernel * len * R_B;
      I_Rtau += kernel * len * tau * R_B;
    });
    if (!covered) continue;
    TranslationRow row;
    row.A << dR, I_R, I_Rtau, -0.5 * (h1 + h2) * Eigen::Matrix3d::Identity();
    row.b = I_f - dv;
    rows.push_back(row);
  }
  if (rows.size() < params.min_windows) {
    return fail(std::to_string(rows.size()) + " translation windows with the IMU throughout (fewer than " +
                std::to_string(params.min_windows) + ")");
  }
  const double translation_overlap = std::max(1.0, 2.0 * params.translation_window_s / step);
  const TranslationSolution free_translation = solve_translation(rows, params, translation_overlap);
  const std::array<bool, 3> translation_held =
      unobserved(free_translation.covariance, params.prior_translation_sigma_m, params.observed_prior_ratio);
  const TranslationSolution translation = translation_held == std::array<bool, 3>{}
                                              ? free_translation
                                              : solve_translation(rows, params, translation_overlap, translation_held);

  ImuMountEstimate out;
  out.correction = Pose3d(rotation.R_C, translation.t_C);
  out.sigma_rotation_rad = free_rotation.covariance.diagonal().cwiseSqrt();
  out.sigma_translation_m = free_translation.covariance.diagonal().cwiseSqrt();
  for (std::size_t k = 0; k < 3; ++k) {
    out.rotation_observed[k] = !rotation_held[k];
    out.translation_observed[k] = !translation_held[k];
  }
  out.gyro_bias = rotation.gyro_bias;
  out.accel_bias_start = translation.bias_mid - 0.5 * translation.bias_slope;
  out.accel_bias_end = translation.bias_mid + 0.5 * translation.bias_slope;
  out.gravity_map = translation.gravity;
  out.rotation_windows = rotation.windows;
  out.translation_windows = translation.windows;
  out.rotation_outliers = rotation.outliers;
  out.translation_outliers = translation.outliers;
  out.rotation_rms_rad = rotation.rms;
  out.translation_rms_m_s = translation.rms;
  return out;
}

}  // namespace armap::global_opt
