// armap-sim's command line: --opt=value, its numeric ranges (a seed is a uint64, the map spacing
// has a lower bound from the scene's area, the image scale is a fraction of the lens, a size that
// rounds to no pixel is refused), --json, its exit statuses, and its progress both in a log (plain
// lines) and on a terminal (a bar that runs to the end, through the ground-truth map).
#include <chrono>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "armap/test/pty_command.hpp"
#include "armap/test/scratch_dir.hpp"
#include "../tool_test.hpp"

namespace armap::test {
namespace {

namespace fs = std::filesystem;

class SimCli : public ::testing::Test {
 protected:
  SplitResult sim(const std::vector<std::string>& args) { return run_tool(ARMAP_SIM_EXE, args, dir_.path()); }
  // A usage error: exit 2, nothing on stdout, the reason on stderr, and no bundle started.
  void expect_usage_error(const std::vector<std::string>& args, const std::string& reason) {
    const std::string out = dir_.path("never");
    std::vector<std::string> all = {"--out", out};
    all.insert(all.end(), args.begin(), args.end());
    const SplitResult r = sim(all);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_NE(r.err.find(reason), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << "a refused run must not start the bundle";
  }

  ScratchDir dir_{"armap_sim_cli"};
};

TEST_F(SimCli, SeedIsAUint64NotClamped) {
  expect_usage_error({"--seed", "18446744073709551616"},
                     "--seed: 18446744073709551616 is out of range: expected 0 .. 18446744073709551615 (a seed is a "
                     "64-bit unsigned integer)");
  expect_usage_error({"--seed=-1"}, "--seed: expected a whole number in decimal digits, got '-1'");
  expect_usage_error({"--seed", "1e3"}, "--seed: expected a whole number in decimal digits, got '1e3'");
  expect_usage_error({"--seed", "0x10"}, "--seed: expected a whole number in decimal digits, got '0x10'");
}

TEST_F(SimCli, DurationMustBeFiniteAndInRange) {
  expect_usage_error({"--duration", "nan"}, "--duration: nan is not a finite number");
  expect_usage_error({"--duration=inf"}, "--duration: inf is not a finite number");
  expect_usage_error({"--duration", "0"}, "--duration: 0 is out of range: expected 0 < x <= 3600");
  expect_usage_error({"--duration", "7200"}, "--duration: 7200 is out of range");
  expect_usage_error({"--duration", "ten"}, "--duration: expected a number, got 'ten'");
}

TEST_F(SimCli, TinyMapSpacingIsRefusedWithTheSceneBoundAtOnce) {
  const auto t0 = std::chrono::steady_clock::now();
  expect_usage_error({"--map-spacing", "1e-6", "--duration", "5"},
                     "--map-spacing: map spacing 1e-06 m is too fine for the office scene");
  // Refused before anything is simulated (the old tool would sample ~1e15 points).
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 60.0);
  const SplitResult r = sim({"--out", dir_.path("never2"), "--map-spacing=0.0001", "--scene", "campus"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("the smallest spacing for this scene is 0.01"), std::string::npos) << r.err;
  expect_usage_error({"--map-spacing", "nan"}, "--map-spacing: nan is not a finite number");
  expect_usage_error({"--map-spacing", "0"}, "--map-spacing: 0 is out of range: expected 0 < x <= 1");
}

TEST_F(SimCli, ImageScaleIsAFractionOfTheLensThatLeavesPixels) {
  expect_usage_error({"--image-scale", "0"}, "--image-scale: 0 is out of range: expected 0 < x <= 1");
  expect_usage_error({"--image-scale", "1.5"}, "--image-scale: 1.5 is out of range: expected 0 < x <= 1");
  expect_usage_error({"--image-scale", "nan"}, "--image-scale: nan is not a finite number");
  expect_usage_error({"--image-scale", "1e-5", "--duration", "5"},
                     "--image-scale: image scale 0.000010 leaves lens cam0 without pixels");
  expect_usage_error({"--threads", "0"}, "--threads: 0 is out of range: expected 1 .. 256");
}

TEST_F(SimCli, UnknownSceneIsAUsageErrorListingTheBuiltInOnes) {
  expect_usage_error({"--scene", "moon"}, "--scene: unknown scene 'moon' (built-in: campus, corridor_l, corridor_narrow, corridor_ring, "
                     "office, outdoor");
}

TEST_F(SimCli, BothOptionSpellingsAndJsonOnStdout) {
  const std::string out = dir_.path("b");
  const SplitResult r =
      sim({"--scene=office", "--seed=18446744073709551615", "--duration=2", "--out=" + out, "--no-map", "--json",
           "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const nlohmann::json j = nlohmann::json::parse(r.out);  // one document, nothing else on stdout
  EXPECT_EQ(j["tool"], "armap-sim");
  EXPECT_EQ(j["version"].get<std::string>().rfind("armap-sim ", 0), 0u);
  EXPECT_EQ(j["bundle"], out);
  EXPECT_EQ(j["scene"], "office");
  EXPECT_EQ(j["seed"].get<std::uint64_t>(), 18446744073709551615ull);
  EXPECT_DOUBLE_EQ(j["duration_s"].get<double>(), 2.0);
  ASSERT_EQ(j["lidars"].size(), 2u);
  EXPECT_GT(j["lidars"][0]["msop_packets"].get<std::uint64_t>(), 1000u);
  EXPECT_GT(j["imu"]["messages"].get<std::uint64_t>(), 150u);
  EXPECT_EQ(j["ground_truth"]["map_points"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(j["bytes"]["lidar_pcap"].get<std::uint64_t>(), fs::file_size(fs::path(out) / "lidar.pcap"));
  EXPECT_GT(j["seconds"]["total"].get<double>(), 0.0);
  // Four lens images a capture (this seed's walk stops for its first within 2 s).
  EXPECT_EQ(j["images"]["lens_images"].get<std::uint64_t>(), 4 * j["captures"].get<std::uint64_t>());
  EXPECT_GE(j["seconds"]["camera"].get<double>(), 0.0);
}

TEST_F(SimCli, TheJsonCountsTheLensImagesAndTheirBytes) {
  const std::string out = dir_.path("images");
  const SplitResult r = sim({"--duration", "5.5", "--out", out, "--no-map", "--image-scale", "0.1", "--json", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["captures"].get<std::uint64_t>(), 1u);
  EXPECT_EQ(j["images"]["lens_images"].get<std::uint64_t>(), 4u);
  std::uint64_t jpeg = 0, depth = 0;
  for (int k = 0; k < 4; ++k) {
    jpeg += fs::file_size(fs::path(out) / ("camera/1/lens" + std::to_string(k) + ".jpg"));
    depth += fs::file_size(fs::path(out) / ("ground_truth/depth/1/lens" + std::to_string(k) + ".png"));
  }
  EXPECT_EQ(j["images"]["jpeg_bytes"].get<std::uint64_t>(), jpeg);
  EXPECT_EQ(j["images"]["depth_bytes"].get<std::uint64_t>(), depth);
  EXPECT_GT(j["seconds"]["camera"].get<double>(), 0.0);
}

TEST_F(SimCli, FailuresExitOne) {
  // An output folder that already holds a bundle: bad input, not bad usage.
  const std::string out = dir_.path("twice");
  ASSERT_EQ(sim({"--duration", "1", "--out", out, "--no-map", "--quiet"}).exit_code, 0);
  SplitResult r = sim({"--duration", "1", "--out", out, "--no-map", "--quiet"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err.rfind("armap-sim: ", 0), 0u) << r.err;
  // A rig file that does not exist.
  r = sim({"--duration", "1", "--out", dir_.path("norig"), "--rig", dir_.path("missing.yaml"), "--quiet"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("missing.yaml"), std::string::npos) << r.err;
}

TEST_F(SimCli, ProgressInALogIsPlainLines) {
  const SplitResult r = sim({"--duration", "2", "--out", dir_.path("log"), "--map-spacing", "0.05"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << r.err;
  // The run is shorter than the 10 s between lines: only the closing one.
  EXPECT_EQ(r.err.rfind("armap-sim: done in "), 0u) << r.err;
  EXPECT_NE(r.out.find("speed       "), std::string::npos) << r.out;
}

TEST_F(SimCli, ProgressOnATerminalIsABarThatRunsToTheEnd) {
  const PtyResult r = run_on_pty({ARMAP_SIM_EXE, "--duration", "6", "--out", dir_.path("tty"), "--map-spacing", "0.03"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\rarmap-sim ["), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" %  lidars"), std::string::npos) << r.output;
  // The ground-truth map (4.4 M samples, about a second here) has frames of its own.
  EXPECT_NE(r.output.find(" %  map"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ETA"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sim-s/s"), std::string::npos) << r.output;  // the stage's rate
  // The last frame is full and ends its line before the summary.
  const auto done = r.output.find("] 100 %  done");
  ASSERT_NE(done, std::string::npos) << r.output;
  EXPECT_LT(done, r.output.find("bundle      "));
  const PtyResult quiet = run_on_pty({ARMAP_SIM_EXE, "--duration", "1", "--out", dir_.path("tty_q"), "--no-map", "--quiet"});
  ASSERT_EQ(quiet.exit_code, 0) << quiet.output;
  EXPECT_EQ(quiet.output.find("\rarmap-sim ["), std::string::npos) << quiet.output;
}

}  // namespace
}  // namespace armap::test
