// The tools on bundles armap-sim wrote and the tests then broke the way the field does: what the
// readers drop and tolerate reaches what armap-bundle recover/check, armap-decode and armap-odom
// print; rig files that would make a tool write outside -o or fail late are refused at load; the
// IMU emulator never replaces a file by its link.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/test/file_bytes.hpp"
#include "armap/test/run_command.hpp"
#include "armap/test/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;
using armap::test::CommandResult;
using armap::test::read_text;
using armap::test::run_command;
using armap::test::write_text;

fs::path work() {
  static const armap::test::ScratchDir dir("armap_readers_tools");
  return dir.root();
}

std::string rig_path() {
  const char* src = std::getenv("ARMAP_SOURCE_DIR");
  return (fs::path(src ? src : ".") / "firmware_config" / "rig.yaml").string();
}

// armap-sim --scene office --duration 10 without map or lens images (its captures are no_images), once.
const fs::path& clean() {
  static const fs::path dir = [] {
    const fs::path out = work() / "clean";
    const CommandResult r = run_command(std::string(ARMAP_SIM_EXE) + " --scene office --seed 7 --duration 10 --out " +
                                        out.string() + " --quiet --no-map --no-images");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return out;
  }();
  return dir;
}

fs::path copy(const std::string& name) {
  const fs::path to = work() / name;
  fs::remove_all(to);
  fs::copy(clean(), to, fs::copy_options::recursive);
  return to;
}

void append(const fs::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary | std::ios::app) << bytes;
}

std::string garbage(std::size_t n) {
  std::string s(n, '\0');
  for (std::size_t i = 0; i < n; ++i) s[i] = static_cast<char>(i * 7919 % 251 + 3);
  return s;
}

void replace_in(const fs::path& file, const std::string& from, const std::string& to) {
  std::string text = read_text(file.string());
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from << " not in " << file;
  text.replace(at, from.size(), to);
  write_text(file.string(), text);
}

TEST(ReadersTools, RecoverAndCheckSayWhatThePowerCutLeft) {
  const fs::path dir = copy("power_cut");
  replace_in(dir / armap::bundle::kManifest, "\"closing_state\": \"clean\"", "\"closing_state\": \"recording\"");
  append(dir / armap::bundle::kCanLog, std::string(65536, '\0'));
  append(dir / armap::bundle::kImuXbus, std::string(1024, '\0'));
  append(dir / armap::bundle::kLidarPcap, garbage(3000));
  append(dir / armap::bundle::kCapturesJsonl, "{\"capture_id\": 9, \"tst");
  const CommandResult rec = run_command(std::string(ARMAP_BUNDLE_EXE) + " recover " + dir.string());
  EXPECT_EQ(rec.exit_code, 0) << rec.output;
  for (const char* line :
       {"dropped: lidar.pcap: 3,000 bytes after the last complete record dropped (garbage) (left in the file)",
        "dropped: can.log: 65,536 bytes after the last complete line dropped (zero-filled) (left in the file)",
        "dropped: imu.xbus: 1,024 bytes after the last complete message dropped (zero-filled) (left in the file)",
        "dropped: camera/captures.jsonl: 22 bytes after the last complete line dropped (an incomplete line)"}) {
    EXPECT_NE(rec.output.find(line), std::string::npos) << line << "\n" << rec.output;
  }
  const CommandResult check = run_command(std::string(ARMAP_BUNDLE_EXE) + " check " + dir.string());
  EXPECT_EQ(check.exit_code, 0) << check.output;
  EXPECT_NE(check.output.find("warning: can.log: 65,536 bytes after the last complete line dropped (zero-filled)"),
            std::string::npos)
      << check.output;
}

TEST(ReadersTools, DecodeReadsOnlyLidarAndSaysWhatItDropped) {
  const fs::path dir = copy("decode_tail");
  append(dir / armap::bundle::kLidarPcap, std::string(65536, '\0'));
  replace_in(dir / armap::bundle::kCanLog, ") can0 ", ") can0 GARBAGE ");  // damage can.log's first line
  fs::remove(dir / armap::bundle::kImuXbus);
  const CommandResult r = run_command(std::string(ARMAP_DECODE_EXE) + " " + dir.string() + " --lidar lidar_h -o " +
                                      (work() / "decode_tail_out").string() + " --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("dropped: lidar.pcap: 65,536 bytes after the last complete record dropped (zero-filled)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("MSOP put back in order 0, duplicates dropped 0, too late to put back 0"), std::string::npos)
      << r.output;
}

TEST(ReadersTools, ForeignManifestUnknownStatusAndTailsDoNotStopTheOdometry) {
  const fs::path dir = copy("odom_input");
  replace_in(dir / armap::bundle::kManifest, "\"format_version\": 1", "\"format_version\": \"2.1\"");
  replace_in(dir / armap::bundle::kCapturesJsonl, "\"no_images\"", "\"smudged\"");
  append(dir / armap::bundle::kCanLog, std::string(65536, '\0'));
  const std::string out = (work() / "odom_out").string();
  const CommandResult refused = run_command(std::string(ARMAP_ODOM_EXE) + " " + dir.string() + " -o " + out + " --quiet");
  EXPECT_EQ(refused.exit_code, 1) << refused.output;
  EXPECT_NE(refused.output.find("--rig FILE"), std::string::npos) << refused.output;
  const CommandResult r =
      run_command(std::string(ARMAP_ODOM_EXE) + " " + dir.string() + " --rig " + rig_path() + " -o " + out + " --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("format_version: expected an integer; manifest ignored"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("status \"smudged\" is none of ok, lens_failed, timeout, no_images"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("dropped can.log: 65,536 bytes after the last complete line dropped (zero-filled)"),
            std::string::npos)
      << r.output;
  const CommandResult decode = run_command(std::string(ARMAP_DECODE_EXE) + " " + dir.string() + " --rig " +
                                           rig_path() + " --lidar lidar_t -o " + out + "/decode --quiet");
  EXPECT_EQ(decode.exit_code, 0) << decode.output;
  EXPECT_NE(decode.output.find("warning: "), std::string::npos) << decode.output;
}

TEST(ReadersTools, UnsafeLidarIdIsRefusedBeforeAnythingIsWritten) {
  const fs::path dir = copy("unsafe_id");
  fs::create_directories(work() / "a" / "b");
  const fs::path rig = work() / "a" / "b" / "evil_rig.yaml";
  write_text(rig.string(), std::regex_replace(read_text(rig_path()), std::regex("- id: lidar_t"), "- id: ../../x"));
  const fs::path out = work() / "a" / "b" / "out";
  const CommandResult r = run_command(std::string(ARMAP_DECODE_EXE) + " " + dir.string() + " --rig " + rig.string() +
                                      " --lidar ../../x -o " + out.string() + " --quiet");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("lidars[1].id: expected an id of ASCII letters, digits, '_' and '-'"), std::string::npos)
      << r.output;
  // Decoding would have written <out>/../../x_000000.pcd, i.e. into work()/a.
  for (const auto& e : fs::recursive_directory_iterator(work() / "a")) {
    EXPECT_EQ(e.path().filename().string().rfind("x_", 0), std::string::npos) << e.path();
  }
}

TEST(ReadersTools, Latin1RigIsRefusedAtLoadWithItsLine) {
  const fs::path rig = work() / "latin1_rig.yaml";
  std::string text = read_text(rig_path());
  const auto at = text.find("rig_name: backpack-01");
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
  text.replace(at, 21, "rig_name: r\xFC" "cken-01");
  write_text(rig.string(), text);
  const fs::path out = work() / "latin1_bundle";
  const CommandResult r = run_command(std::string(ARMAP_SIM_EXE) + " --scene office --seed 1 --duration 1 --rig " +
                                      rig.string() + " --out " + out.string() + " --quiet --no-map");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(rig.string() + ":" + std::to_string(line) + ": not UTF-8: byte 0xFC at column 12"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out / armap::bundle::kLidarPcap));
}

TEST(ReadersTools, EmulatorLinkNeverReplacesAFile) {
  const fs::path file = work() / "precious.txt";
  write_text(file.string(), "keep me\n");
  const CommandResult r = run_command(std::string(ARMAP_EMULATOR_EXE) + " --link " + file.string() + " --rate 100");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("exists and is not a link to a pseudo-terminal"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(file)));
  EXPECT_EQ(read_text(file.string()), "keep me\n");
}

}  // namespace
