#include "armap/bundle/captures_log.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace armap::bundle {
namespace {

namespace fs = std::filesystem;

std::string temp_file(const std::string& name) {
  return (fs::temp_directory_path() / ("armap_captures_" + name + "_" + std::to_string(::getpid()) + ".jsonl"))
      .string();
}

CaptureEvent event(std::uint32_t id) {
  CaptureEvent e;
  e.capture_id = id;
  e.tst_us = 1'778'578'212'345'678 + id;
  e.lens_mask = 0x0F;
  e.files = {"camera/" + std::to_string(id) + "/lens0.jpg"};
  e.status = id % 2 ? CaptureStatus::kOk : CaptureStatus::kLensFailed;
  return e;
}

TEST(CapturesLog, RoundTripAndTruncatedTail) {
  const std::string path = temp_file("rt");
  {
    std::ofstream out(path, std::ios::binary);
    for (std::uint32_t i = 1; i <= 3; ++i) out << format_capture_line(event(i));
    const std::string partial = format_capture_line(event(4));
    out << partial.substr(0, partial.size() / 2);  // power cut mid-line
  }
  const CapturesLog log = read_captures_log(path);
  ASSERT_EQ(log.captures.size(), 3u);
  EXPECT_EQ(log.captures[2].capture_id, 3u);
  EXPECT_EQ(log.captures[2].tst_us, event(3).tst_us);
  EXPECT_EQ(log.captures[1].status, CaptureStatus::kLensFailed);
  EXPECT_EQ(log.captures[0].files, event(1).files);
  EXPECT_EQ(log.truncated_tail_bytes, format_capture_line(event(4)).size() / 2);
  fs::remove(path);
}

TEST(CapturesLog, MalformedLineNamesFileAndLine) {
  const std::string path = temp_file("bad");
  {
    std::ofstream out(path, std::ios::binary);
    out << format_capture_line(event(1));
    out << "{\"capture_id\": -3, \"tst_us\": 5, \"lens_mask\": 15, \"files\": [], \"status\": \"ok\"}\n";
    out << format_capture_line(event(3));  // a valid line after it: damage in the middle
  }
  try {
    read_captures_log(path);
    FAIL() << "accepted a negative capture id";
  } catch (const CapturesLogError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path + ":2: capture_id"), std::string::npos) << msg;
    EXPECT_NE(msg.find("line 3 is a valid capture again"), std::string::npos) << msg;
  }
  // Readers that need no capture keep what came before the damage.
  const CapturesLog kept = read_captures_log(path, true);
  EXPECT_EQ(kept.captures.size(), 1u);
  EXPECT_NE(kept.damage.find(path + ":2: capture_id"), std::string::npos) << kept.damage;
  for (const char* bad : {"[1,2]", "{\"capture_id\":1}", "not json",
                          "{\"capture_id\":1,\"tst_us\":1,\"lens_mask\":300,\"files\":[],\"status\":\"ok\"}",
                          "{\"capture_id\":1,\"tst_us\":1,\"lens_mask\":1,\"files\":[3],\"status\":\"ok\"}",
                          "{\"capture_id\":1,\"tst_us\":1,\"lens_mask\":1,\"files\":[],\"status\":4}"}) {
    EXPECT_THROW(parse_capture_line(bad, 1), CapturesLogError) << bad;
  }
  fs::remove(path);
}

// capture-bundle.md: no_images is a status; any other is a capture without usable images, said
// so, never a reason to refuse the log.
TEST(CapturesLog, NoImagesAndUnknownStatusesAreRead) {
  const std::string path = temp_file("status");
  {
    std::ofstream out(path, std::ios::binary);
    CaptureEvent none = event(1);
    none.files.clear();
    none.status = CaptureStatus::kNoImages;
    out << format_capture_line(none);
    out << "{\"capture_id\":2,\"tst_us\":7,\"lens_mask\":15,\"files\":[\"camera/2/lens0.jpg\"],"
           "\"status\":\"blurred\",\"extra\":1}\n";
  }
  const CapturesLog log = read_captures_log(path);
  ASSERT_EQ(log.captures.size(), 2u);
  EXPECT_EQ(log.captures[0].status, CaptureStatus::kNoImages);
  EXPECT_NE(format_capture_line(log.captures[0]).find("\"status\":\"no_images\""), std::string::npos);
  EXPECT_EQ(log.captures[1].status, CaptureStatus::kUnknown);
  EXPECT_FALSE(has_usable_images(log.captures[0]));
  EXPECT_FALSE(has_usable_images(log.captures[1]));
  ASSERT_EQ(log.warnings.size(), 1u);
  EXPECT_EQ(log.warnings[0], path +
                                 ":2: capture 2: status \"blurred\" is none of ok, lens_failed, timeout, no_images: "
                                 "read as a capture without usable images");
  fs::remove(path);
}

TEST(CapturesLog, GarbageAndZeroTailsAreDropped) {
  const std::string path = temp_file("tails");
  const std::string good = format_capture_line(event(1)) + format_capture_line(event(2));
  for (const std::string& tail : {std::string(1024, '\0'), std::string("{\"capture_id\":3,\"tst\x01\x02garbage\n\x7f")}) {
    {
      std::ofstream out(path, std::ios::binary);
      out << good << tail;
    }
    const CapturesLog log = read_captures_log(path);
    EXPECT_EQ(log.captures.size(), 2u);
    EXPECT_EQ(log.tail.offset, good.size());
    EXPECT_EQ(log.tail.bytes, tail.size());
    EXPECT_EQ(log.truncated_tail_bytes, tail.size());
    EXPECT_EQ(log.tail.garbage, tail[0] != '\0');
  }
  fs::remove(path);
}

TEST(CapturesLog, MissingFileMeansNoCaptures) {
  const CapturesLog log = read_captures_log(temp_file("absent"));
  EXPECT_TRUE(log.captures.empty());
  EXPECT_EQ(log.truncated_tail_bytes, 0u);
}

}  // namespace
}  // namespace armap::bundle
