// `armap-eval sharpness ODOM_DIR ...`: the map sharpness of an odometry run (core/eval
// map_sharpness.hpp), for captures without ground truth.
#pragma once

namespace armap::tools {

// argv[0] is "sharpness"; returns the exit status (throws on bad input, like run()).
int run_sharpness(int argc, char** argv);

}  // namespace armap::tools
