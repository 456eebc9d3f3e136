#include "armap/stable_map/map_eval.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace armap::stable_map {
namespace {

// Distance from q to the segment a-b (2D).
double segment_distance(const Eigen::Vector2d& q, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double s = l2 > 0.0 ? std::clamp((q - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (q - (a + s * ab)).norm();
}

double ratio(std::size_t num, std::size_t den) {
  return den == 0 ? 1.0 : static_cast<double>(num) / static_cast<double>(den);
}

}  // namespace

std::vector<PersonTrack> load_person_tracks(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<PersonTrack> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    const std::string where = path + ":" + std::to_string(n) + ": ";
    try {
      const nlohmann::json j = nlohmann::json::parse(line);
      PersonTrack p;
      p.id = j.at("id").get<std::string>();
      const auto& shape = j.at("shape");
      if (shape.at("type").get<std::string>() != "cylinder") throw std::runtime_error("shape is not a cylinder");
      p.radius_m = shape.at("radius_m").get<double>();
      p.height_m = shape.at("height_m").get<double>();
      if (!(p.radius_m > 0 && p.height_m > 0 && std::isfinite(p.radius_m) && std::isfinite(p.height_m))) {
        throw std::runtime_error("radius and height must be positive");
      }
      for (const auto& s : j.at("track")) {
        const double t = s.at(0).get<double>();
        if (!p.t_s.empty() && !(t > p.t_s.back())) throw std::runtime_error("track times must increase");
        p.t_s.push_back(t);
        p.base.emplace_back(s.at(1).get<double>(), s.at(2).get<double>(), s.at(3).get<double>());
        if (!p.base.back().allFinite() || !std::isfinite(t)) throw std::runtime_error("non-finite track sample");
      }
      if (p.t_s.empty()) throw std::runtime_error("empty track");
      out.push_back(std::move(p));
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(where + e.what());
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(where + e.what());
    }
  }
  return out;
}

PointGrid::PointGrid(std::span<const Eigen::Vector3f> points, double cell_m)
    : inv_cell_(static_cast<float>(1.0 / cell_m)) {
  std::vector<std::pair<VoxelKey, std::uint32_t>> keyed;
  keyed.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (acceptable_point(points[i])) keyed.emplace_back(key_of(cell_of(points[i], inv_cell_)), static_cast<std::uint32_t>(i));
  }
  std::sort(keyed.begin(), keyed.end());
  points_.reserve(keyed.size());
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    if (i == 0 || keyed[i].first != keyed[i - 1].first) {
      index_.insert(keyed[i].first, static_cast<std::uint32_t>(begin_.size()));
      begin_.push_back(static_cast<std::uint32_t>(points_.size()));
    }
    points_.push_back(points[keyed[i].second]);
  }
  begin_.push_back(static_cast<std::uint32_t>(points_.size()));
}

bool PointGrid::any_within(const Eigen::Vector3f& q, float r) const {
  if (!acceptable_point(q)) return false;
  const Eigen::Vector3i lo = cell_of(q - Eigen::Vector3f::Constant(r), inv_cell_);
  const Eigen::Vector3i hi = cell_of(q + Eigen::Vector3f::Constant(r), inv_cell_);
  const float r2 = r * r;
  for (int x = lo.x(); x <= hi.x(); ++x) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int z = lo.z(); z <= hi.z(); ++z) {
        const std::uint32_t c = index_.find(pack_key(x, y, z));
        if (c == kNoIndex) continue;
        for (std::uint32_t i = begin_[c]; i < begin_[c + 1]; ++i) {
          if ((points_[i] - q).squaredNorm() <= r2) return true;
        }
      }
    }
  }
  return false;
}

MapLabeler::MapLabeler(std::span<const Eigen::Vector3f> static_surface, std::vector<PersonTrack> people, double d_m)
    : d_(static_cast<float>(d_m)), static_grid_(static_surface, d_m > 0.0 ? d_m : 1.0), people_(std::move(people)) {
  if (!(d_m > 0.0 && d_m <= 0.5)) throw std::invalid_argument("MapLabeler: d_m: expected (0, 0.5] m");
  constexpr double kColumn = 0.5;
  inv_column_ = static_cast<float>(1.0 / kColumn);
  for (std::uint32_t k = 0; k < people_.size(); ++k) {
    const PersonTrack& p = people_[k];
    const double reach = p.radius_m + d_m;
    for (std::size_t i = 0; i < p.base.size(); ++i) {
      const Eigen::Vector2d a = p.base[i].head<2>();
      const Eigen::Vector2d b = p.base[std::min(i + 1, p.base.size() - 1)].head<2>();
      if (i + 1 < p.base.size() && (b - a).norm() < 1e-9 && i > 0) continue;  // standing: one segment is enough
      const auto seg = static_cast<std::uint32_t>(segments_.size());
      segments_.push_back({k, a, b});
      const Eigen::Vector2d lo = a.cwiseMin(b).array() - reach, hi = a.cwiseMax(b).array() + reach;
      for (auto x = static_cast<std::int64_t>(std::floor(lo.x() / kColumn)); x <= std::floor(hi.x() / kColumn); ++x) {
        for (auto y = static_cast<std::int64_t>(std::floor(lo.y() / kColumn)); y <= std::floor(hi.y() / kColumn); ++y) {
          const VoxelKey key = pack_key(x, y, 0);
          std::uint32_t c = column_index_.find(key);
          if (c == kNoIndex) {
            c = static_cast<std::uint32_t>(columns_.size());
            column_index_.insert(key, c);
            columns_.emplace_back();
          }
          columns_[c].push_back(seg);
        }
      }
    }
  }
}

bool MapLabeler::near_person_at(const Eigen::Vector3f& p, double t_s) const {
  const double d = d_;
  for (const PersonTrack& person : people_) {
    if (t_s < person.t_s.front() || t_s > person.t_s.back()) continue;
    const auto it = std::upper_bound(person.t_s.begin(), person.t_s.end(), t_s);
    const std::size_t j = std::min<std::size_t>(static_cast<std::size_t>(it - person.t_s.begin()), person.t_s.size() - 1);
    const std::size_t i = j == 0 ? 0 : j - 1;
    const double span = person.t_s[j] - person.t_s[i];
    const double s = span > 0.0 ? (t_s - person.t_s[i]) / span : 0.0;
    const Eigen::Vector3d c = person.base[i] + s * (person.base[j] - person.base[i]);
    const Eigen::Vector3d q = p.cast<double>();
    if (q.z() < c.z() - d || q.z() > c.z() + person.height_m + d) continue;
    if ((q.head<2>() - c.head<2>()).norm() <= person.radius_m + d) return true;
  }
  return false;
}

Label MapLabeler::label_at(const Eigen::Vector3f& p, double t_s) const {
  if (near_static(p)) return Label::kStatic;
  return near_person_at(p, t_s) ? Label::kDynamic : Label::kNoise;
}

Label MapLabeler::label_swept(const Eigen::Vector3f& p) const {
  if (near_static(p)) return Label::kStatic;
  if (!p.allFinite()) return Label::kNoise;
  const auto x = static_cast<std::int64_t>(std::floor(p.x() * inv_column_));
  const auto y = static_cast<std::int64_t>(std::floor(p.y() * inv_column_));
  const std::uint32_t c = column_index_.find(pack_key(x, y, 0));
  if (c == kNoIndex) return Label::kNoise;
  const Eigen::Vector2d q = p.head<2>().cast<double>();
  const double d = d_, z = p.z();
  for (const std::uint32_t s : columns_[c]) {
    const Segment& seg = segments_[s];
    const PersonTrack& person = people_[seg.person];
    const double z0 = person.base.front().z();
    if (z < z0 - d || z > z0 + person.height_m + d) continue;
    if (segment_distance(q, seg.a, seg.b) <= person.radius_m + d) return Label::kDynamic;
  }
  return Label::kNoise;
}

double MapScore::sa() const { return ratio(kept_static, stitched_static); }
double MapScore::da() const { return 1.0 - ratio(kept_dynamic, stitched_dynamic); }
double MapScore::aa() const { return std::sqrt(sa() * da()); }
double MapScore::ghost_share() const { return output_points == 0 ? 0.0 : ratio(output_ghost, output_points); }
double MapScore::coverage() const { return ratio(covered_surface, visible_surface); }

void tally_stitched(MapScore& score, Label label, bool kept) {
  switch (label) {
    case Label::kStatic:
      ++score.stitched_static;
      score.kept_static += kept;
      break;
    case Label::kDynamic:
      ++score.stitched_dynamic;
      score.kept_dynamic += kept;
      break;
    case Label::kNoise:
      ++score.stitched_noise;
      score.kept_noise += kept;
      break;
  }
}

void tally_output(MapScore& score, const MapLabeler& labeler, std::span<const MapPoint> output) {
  for (const MapPoint& m : output) {
    ++score.output_points;
    switch (labeler.label_swept(m.p)) {
      case Label::kStatic: ++score.output_static; break;
      case Label::kDynamic: ++score.output_ghost; break;
      case Label::kNoise: ++score.output_noise; break;
    }
  }
}

void tally_coverage(MapScore& score, std::span<const Eigen::Vector3f> surface, const PointGrid& visible,
                    const PointGrid& output, float d) {
  for (const Eigen::Vector3f& g : surface) {
    if (!visible.any_within(g, d)) continue;
    ++score.visible_surface;
    score.covered_surface += output.any_within(g, d);
  }
}

}  // namespace armap::stable_map
