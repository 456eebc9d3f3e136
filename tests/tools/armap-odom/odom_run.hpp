// What the end-to-end odometry tests share: simulate a bundle (cached per test process), run
// armap-odom on it as a user does, and read back its sweeps, summary and ATE against the truth.
// ARMAP_SIM_EXE and ARMAP_ODOM_EXE are the tools under test (compile definitions).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "armap/eval/ate.hpp"
#include "armap/eval/umeyama.hpp"
#include "armap/test/run_command.hpp"

namespace armap::test {

// This test process's scratch folder (removed at exit).
std::filesystem::path odom_work_dir();

// A bundle of `scene` (a name or a scene file) under odom_work_dir()/name; simulated once.
std::filesystem::path simulate_bundle(const std::string& name, const std::string& scene, int seed, double duration_s);

struct OdomRun {
  CommandResult command;
  std::filesystem::path out;
  std::vector<nlohmann::json> sweeps;
  nlohmann::json summary;
  eval::AteResult ate;
};

// armap-odom BUNDLE -o odom_work_dir()/odom_<name> --quiet <options>; the ATE with `align`.
OdomRun run_odom(const std::filesystem::path& bundle, const std::string& name, const std::string& options = "--no-scans",
                 eval::AlignMode align = eval::AlignMode::kSE3);

int count_flag(const OdomRun& r, const std::string& flag);
int count_health(const OdomRun& r, const std::string& health);

}  // namespace armap::test
