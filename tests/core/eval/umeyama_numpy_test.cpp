// Cross-check of the C++ Umeyama against an independent numpy implementation on noisy points
// (where the fit is a genuine least-squares compromise). Skipped where Debian's python3-numpy is
// not installed (it is a docs-only dependency, see scripts/install-deps.sh).
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "armap/eval/umeyama.hpp"
#include "armap/test/file_bytes.hpp"
#include "armap/test/scratch_dir.hpp"
#include "trajectory_fixtures.hpp"

namespace armap::eval {
namespace {

constexpr const char* kPython = "/usr/bin/python3";

// Umeyama 1991 written from the paper in numpy; prints R row-major, t, s.
constexpr const char* kScript = R"PY(
import sys
import numpy as np
d = np.loadtxt(sys.argv[1])
with_scale = sys.argv[2] == "1"
x, y = d[:, 0:3].T, d[:, 3:6].T
mx, my = x.mean(axis=1, keepdims=True), y.mean(axis=1, keepdims=True)
n = x.shape[1]
cov = (y - my) @ (x - mx).T / n
u, dd, vt = np.linalg.svd(cov)
S = np.eye(3)
if np.linalg.det(u) * np.linalg.det(vt) < 0:
    S[2, 2] = -1
R = u @ S @ vt
s = np.trace(np.diag(dd) @ S) / ((x - mx) ** 2).sum(axis=0).mean() if with_scale else 1.0
t = my[:, 0] - s * R @ mx[:, 0]
print(" ".join("%.17g" % v for v in list(R.ravel()) + list(t) + [s]))
)PY";

std::string run(const std::string& command) {
  std::string out;
  FILE* p = ::popen(command.c_str(), "r");
  if (p == nullptr) return out;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  ::pclose(p);
  return out;
}

TEST(UmeyamaNumpy, MatchesAnIndependentNumpyImplementation) {
  if (run(std::string(kPython) + " -c 'import numpy; print(1)' 2>/dev/null") != "1\n") {
    GTEST_SKIP() << kPython << " with numpy not available";
  }
  armap::test::ScratchDir dir("eval_numpy");
  armap::test::write_text(dir.path("umeyama.py"), kScript);
  for (unsigned seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE(seed);
    std::mt19937 rng(seed);
    std::vector<Eigen::Vector3d> src, dst;
    const Alignment truth{test::random_pose(rng, 20.0), 1.5};
    std::ostringstream text;
    text.precision(17);
    for (int k = 0; k < 50; ++k) {
      src.push_back(test::random_vector(rng, 10.0));
      dst.push_back(apply(truth, src.back()) + test::random_vector(rng, 0.3));
      text << src.back().transpose() << ' ' << dst.back().transpose() << '\n';
    }
    armap::test::write_text(dir.path("points.txt"), text.str());
    for (const bool with_scale : {false, true}) {
      std::istringstream out(run(std::string(kPython) + " " + dir.path("umeyama.py") + " " + dir.path("points.txt") +
                                 (with_scale ? " 1" : " 0")));
      Eigen::Matrix3d R;
      Eigen::Vector3d t;
      double s = 0;
      for (int k = 0; k < 9; ++k) out >> R(k / 3, k % 3);
      out >> t.x() >> t.y() >> t.z() >> s;
      ASSERT_TRUE(out) << "numpy script gave no result";
      const Alignment ours = umeyama(src, dst, with_scale);
      // Two double-precision SVDs of the same well-conditioned 3x3 matrix agree to ~1e-14.
      EXPECT_LT((ours.T.rotation_matrix() - R).cwiseAbs().maxCoeff(), 1e-10);
      EXPECT_LT((ours.T.translation() - t).norm(), 1e-9);
      EXPECT_NEAR(ours.scale, s, 1e-10);
    }
  }
}

}  // namespace
}  // namespace armap::eval
