// What the mapper's topview.png costs and looks like, on a real map: the map by height (ceiling
// clipped), the trajectory, optional loop edges, the scale bar and the legend, rasterised by
// core/render and written by io::write_png; prints the time of each step and the picture's size.
//   topview_bench MAP.ply TRAJECTORY.tum OUT.png [--clip-above Z] [--max-side PX]
// Loop edges are drawn between the poses 1/4 and 3/4 along the trajectory, as a stand-in for
// loops.json, so the picture shows how an edge reads over the map.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "armap/eval/trajectory.hpp"
#include "armap/io/ply.hpp"
#include "armap/io/png.hpp"
#include "armap/render/top_view.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: topview_bench MAP.ply TRAJECTORY.tum OUT.png [--clip-above Z] [--max-side PX]\n");
    return 2;
  }
  try {
    armap::render::TopViewParams params;
    params.legend = true;
    for (int i = 4; i + 1 < argc; i += 2) {
      const std::string opt = argv[i];
      if (opt == "--clip-above") {
        params.clip_above_z = std::stof(argv[i + 1]);
      } else if (opt == "--max-side") {
        params.max_side_px = std::stoi(argv[i + 1]);
      } else {
        throw std::invalid_argument("unknown option " + opt);
      }
    }
    auto t = Clock::now();
    const armap::io::PointCloud map = armap::io::read_ply(argv[1]);
    const std::vector<armap::eval::StampedPose> traj = armap::eval::load_tum_trajectory(argv[2]);
    const double read_ms = ms_since(t);
    std::vector<Eigen::Vector3d> path;
    for (const auto& p : traj) path.push_back(p.pose.translation());

    t = Clock::now();
    armap::render::TopView view(map.points, params);
    const armap::render::ValueRange range = view.draw_points_by_height(map.points);
    view.draw_polyline(path, armap::render::kBlack, 2);
    if (path.size() >= 4) view.draw_segment(path[path.size() / 4], path[3 * path.size() / 4], {220, 0, 0}, 2);
    view.draw_scale_bar();
    view.draw_legend(range, armap::render::ColourMap::kViridis, "z m");
    const double draw_ms = ms_since(t);

    t = Clock::now();
    const armap::render::Image& im = view.image();
    armap::io::write_png(argv[3], im.width(), im.height(), im.pixels());
    const double png_ms = ms_since(t);
    std::printf("map %zu points, trajectory %zu poses\n", map.size(), path.size());
    std::printf("picture %d x %d px at %.4f m/px, heights %.2f .. %.2f m, %ju bytes\n", im.width(), im.height(),
                view.metres_per_pixel(), range.lo, range.hi,
                static_cast<std::uintmax_t>(std::filesystem::file_size(argv[3])));
    std::printf("time: read %.1f ms, draw %.1f ms, png %.1f ms\n", read_ms, draw_ms, png_ms);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "topview_bench: %s\n", e.what());
    return 1;
  }
}
