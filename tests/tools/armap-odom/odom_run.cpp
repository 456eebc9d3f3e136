#include "odom_run.hpp"

#include <fstream>

#include <gtest/gtest.h>

#include "armap/eval/association.hpp"
#include "armap/eval/trajectory.hpp"
#include "armap/test/file_bytes.hpp"
#include "armap/test/scratch_dir.hpp"

namespace armap::test {

namespace fs = std::filesystem;

fs::path odom_work_dir() {
  static const ScratchDir dir("armap_odom_e2e");
  return dir.root();
}

fs::path simulate_bundle(const std::string& name, const std::string& scene, int seed, double duration_s) {
  const fs::path out = odom_work_dir() / name;
  if (fs::exists(out / "manifest.json")) return out;
  const CommandResult r =
      run_command(std::string(ARMAP_SIM_EXE) + " --scene " + scene + " --seed " + std::to_string(seed) +
                  " --duration " + std::to_string(duration_s) + " --out " + out.string() + " --quiet --no-map");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out;
}

OdomRun run_odom(const fs::path& bundle, const std::string& name, const std::string& options, eval::AlignMode align) {
  OdomRun r;
  r.out = odom_work_dir() / ("odom_" + name);
  r.command = run_command(std::string(ARMAP_ODOM_EXE) + " " + bundle.string() + " -o " + r.out.string() + " --quiet " +
                          options);
  if (r.command.exit_code != 0) return r;
  std::ifstream lines(r.out / "sweeps.jsonl");
  for (std::string line; std::getline(lines, line);) r.sweeps.push_back(nlohmann::json::parse(line));
  r.summary = nlohmann::json::parse(read_text((r.out / "summary.json").string()));
  const auto est = eval::load_tum_trajectory((r.out / "trajectory.tum").string());
  const auto ref = eval::load_tum_trajectory((bundle / "ground_truth/trajectory.tum").string());
  const auto pairs = eval::associate(est, ref);
  r.ate = eval::compute_ate(pairs, align);
  return r;
}

int count_flag(const OdomRun& r, const std::string& flag) {
  int n = 0;
  for (const auto& s : r.sweeps) n += s["flags"].get<std::string>().find(flag) != std::string::npos;
  return n;
}

int count_health(const OdomRun& r, const std::string& health) {
  int n = 0;
  for (const auto& s : r.sweeps) n += s["health"] == health;
  return n;
}

}  // namespace armap::test
