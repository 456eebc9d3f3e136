#include "armap/io/colmap_text.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "armap/io/durable_file.hpp"
#include "armap/io/io_error.hpp"

namespace armap::io {
namespace {

// The shortest text that reads back to the same double.
std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string f; in >> f;) out.push_back(f);
  return out;
}

double to_double(const std::string& s, const std::string& where) {
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc{} || r.ptr != s.data() + s.size()) throw IoError(where, "not a number: " + s);
  return v;
}

std::uint32_t to_id(const std::string& s, const std::string& where) {
  std::uint32_t v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc{} || r.ptr != s.data() + s.size()) throw IoError(where, "not an id: " + s);
  return v;
}

// The data lines of a COLMAP text file with their line numbers (comments and, for images.txt,
// nothing else skipped: its second line per image may be empty).
std::vector<std::pair<std::size_t, std::string>> data_lines(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path, "cannot open");
  std::vector<std::pair<std::size_t, std::string>> out;
  std::string line;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    if (!line.empty() && line[0] == '#') continue;
    out.emplace_back(n, line);
  }
  return out;
}

}  // namespace

void write_colmap_text(const std::string& dir, std::span<const ColmapCamera> cameras,
                       std::span<const ColmapImage> images, std::span<const Eigen::Vector3f> points) {
  std::set<std::uint32_t> camera_ids;
  std::string c = "# Camera list with one line of data per camera:\n#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
                  "# Number of cameras: " + std::to_string(cameras.size()) + "\n";
  for (const ColmapCamera& cam : cameras) {
    camera_ids.insert(cam.id);
    c += std::to_string(cam.id) + " " + cam.model + " " + std::to_string(cam.width) + " " + std::to_string(cam.height);
    for (const double p : cam.params) c += " " + num(p);
    c += "\n";
  }
  std::string m = "# Image list with two lines of data per image:\n"
                  "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
                  "# Number of images: " + std::to_string(images.size()) + ", mean observations per image: 0\n";
  for (const ColmapImage& im : images) {
    if (im.name.empty() || im.name.find_first_of(" \t\r\n") != std::string::npos) {
      throw std::invalid_argument("COLMAP image name \"" + im.name + "\": empty or with whitespace");
    }
    if (!camera_ids.count(im.camera_id)) {
      throw std::invalid_argument("COLMAP image " + im.name + ": camera " + std::to_string(im.camera_id) + " is not listed");
    }
    const Eigen::Quaterniond q = im.T_cam_world.rotation().normalized();
    const Eigen::Vector3d& t = im.T_cam_world.translation();
    m += std::to_string(im.id) + " " + num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z()) + " " +
         num(t.x()) + " " + num(t.y()) + " " + num(t.z()) + " " + std::to_string(im.camera_id) + " " + im.name + "\n\n";
  }
  std::filesystem::create_directories(dir);
  write_file_durably(dir + "/cameras.txt", c);
  write_file_durably(dir + "/images.txt", m);
  std::string p = "# 3D point list with one line of data per point:\n"
                  "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
                  "# Number of points: " + std::to_string(points.size()) + ", mean track length: 0\n";
  p.reserve(p.size() + points.size() * 48);
  char line[128];
  for (std::size_t i = 0; i < points.size(); ++i) {
    const int n = std::snprintf(line, sizeof line, "%zu %.4f %.4f %.4f 128 128 128 0\n", i + 1,
                                static_cast<double>(points[i].x()), static_cast<double>(points[i].y()),
                                static_cast<double>(points[i].z()));
    p.append(line, static_cast<std::size_t>(n));
  }
  write_file_durably(dir + "/points3D.txt", p);
}

std::vector<ColmapCamera> read_colmap_cameras(const std::string& path) {
  std::vector<ColmapCamera> out;
  for (const auto& [n, line] : data_lines(path)) {
    const std::string where = path + ":" + std::to_string(n);
    const std::vector<std::string> f = fields(line);
    if (f.empty()) continue;
    if (f.size() < 4) throw IoError(where, "expected CAMERA_ID MODEL WIDTH HEIGHT PARAMS...");
    ColmapCamera cam;
    cam.id = to_id(f[0], where);
    cam.model = f[1];
    cam.width = static_cast<int>(to_id(f[2], where));
    cam.height = static_cast<int>(to_id(f[3], where));
    for (std::size_t i = 4; i < f.size(); ++i) cam.params.push_back(to_double(f[i], where));
    out.push_back(cam);
  }
  return out;
}

std::vector<ColmapImage> read_colmap_images(const std::string& path) {
  std::vector<ColmapImage> out;
  const auto lines = data_lines(path);
  for (std::size_t k = 0; k < lines.size(); k += 2) {  // the image line, then its 2D points line
    const std::string where = path + ":" + std::to_string(lines[k].first);
    const std::vector<std::string> f = fields(lines[k].second);
    if (f.size() != 10) throw IoError(where, "expected IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME");
    ColmapImage im;
    im.id = to_id(f[0], where);
    const Eigen::Quaterniond q(to_double(f[1], where), to_double(f[2], where), to_double(f[3], where),
                               to_double(f[4], where));
    if (std::abs(q.norm() - 1.0) > 1e-6) throw IoError(where, "the quaternion is not unit");
    im.T_cam_world = Pose3d(q, Eigen::Vector3d(to_double(f[5], where), to_double(f[6], where), to_double(f[7], where)));
    im.camera_id = to_id(f[8], where);
    im.name = f[9];
    out.push_back(im);
  }
  return out;
}

}  // namespace armap::io
