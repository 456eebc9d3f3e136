// The helpers that fill and read the generated C structs (no DDS traffic): bounded strings,
// sentences cut at a character, sequences within their bounds, Samples freeing what they hold
// (ASan build: no leak, no double free), commands to messages and back, enumerator names.
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "armap/daemon/dds/command_messages.hpp"
#include "armap/daemon/dds/fields.hpp"
#include "armap/daemon/dds/message_names.hpp"
#include "armap/daemon/dds/sample.hpp"

namespace armap::daemon::dds {
namespace {

TEST(DdsFields, BoundedStringsTakeWhatFitsAndRefuseTheRest) {
  armap_msg_RigName name{};
  set_string(name, "backpack-01", "rig name");
  EXPECT_EQ(get_string(name), "backpack-01");
  set_string(name, std::string(32, 'x'), "rig name");  // exactly the bound
  EXPECT_EQ(get_string(name).size(), 32U);
  try {
    set_string(name, std::string(33, 'y'), "rig name");
    ADD_FAILURE() << "33 bytes went into a string<32>";
  } catch (const std::length_error& e) {
    EXPECT_NE(std::string(e.what()).find("rig name is 33 bytes, at most 32 fit"), std::string::npos) << e.what();
  }
  EXPECT_EQ(get_string(name), std::string(32, 'x'));  // unchanged by the refusal
  EXPECT_THROW(set_string(name, std::string("a\0b", 3), "rig name"), std::invalid_argument);
  // A peer's array without a NUL is read to its end, not beyond.
  char raw[4] = {'a', 'b', 'c', 'd'};
  EXPECT_EQ(get_string(raw), "abcd");
}

TEST(DdsFields, SentencesAreCutAtACharacterBoundary) {
  armap_msg_Reason reason{};
  set_text(reason, "short");
  EXPECT_EQ(get_string(reason), "short");
  // 255 ASCII bytes then a 2-byte character: the character would end at byte 257, so it goes.
  const std::string text = std::string(255, 'a') + "\xC3\xA9" + "tail";
  set_text(reason, text);
  EXPECT_EQ(get_string(reason), std::string(255, 'a'));
  EXPECT_EQ(utf8_prefix("\xE2\x82\xAC\xE2\x82\xAC", 4), "\xE2\x82\xAC");  // two euro signs, room for 1.33
  EXPECT_EQ(utf8_prefix("abc", 3), "abc");
}

TEST(DdsFields, SequencesStayWithinTheirBoundAndOwnTheirBuffer) {
  Sample<armap_msg_DaemonState> s;
  auto lidars = resize_sequence(s->lidars, 2, armap_msg_kMaxLidars);
  ASSERT_EQ(lidars.size(), 2U);
  EXPECT_EQ(lidars[1].packets_per_s, 0.0F);  // zeroed
  lidars[1].packets_per_s = 754.0F;
  EXPECT_EQ(view_sequence(s->lidars)[1].packets_per_s, 754.0F);
  EXPECT_TRUE(s->lidars._release);
  // Resizing frees the old buffer (ASan: no leak) and an oversize request changes nothing.
  resize_sequence(s->lidars, 8, armap_msg_kMaxLidars);
  EXPECT_THROW(resize_sequence(s->lidars, 9, armap_msg_kMaxLidars), std::length_error);
  EXPECT_EQ(view_sequence(s->lidars).size(), 8U);
  resize_sequence(s->lidars, 0, armap_msg_kMaxLidars);
  EXPECT_TRUE(view_sequence(s->lidars).empty());

  Sample<armap_msg_MapPreview> preview;
  const std::vector<float> xyz = {1, 2, 3, 4, 5, 6};
  assign_sequence(preview->xyz, std::span<const float>(xyz), armap_msg_kMaxPreviewFloats);
  EXPECT_EQ(std::vector<float>(view_sequence(preview->xyz).begin(), view_sequence(preview->xyz).end()), xyz);
}

TEST(DdsFields, SamplesMoveTheirBuffersAndFreeThemOnce) {
  Sample<armap_msg_MapPreview> a;
  resize_sequence(a->xyz, 30000, armap_msg_kMaxPreviewFloats)[29999] = 7.0F;
  Sample<armap_msg_MapPreview> b(std::move(a));
  EXPECT_EQ(a->xyz._buffer, nullptr);  // NOLINT(bugprone-use-after-move): moved-from is empty by design
  EXPECT_EQ(view_sequence(b->xyz)[29999], 7.0F);
  Sample<armap_msg_MapPreview> c;
  resize_sequence(c->xyz, 3, armap_msg_kMaxPreviewFloats);
  c = std::move(b);  // c's 3 floats freed, b's 30000 now c's
  EXPECT_EQ(view_sequence(c->xyz).size(), 30000U);
  std::vector<Sample<armap_msg_MapPreview>> many;
  for (int i = 0; i < 20; ++i) {
    many.emplace_back();
    resize_sequence(many.back()->xyz, 300, armap_msg_kMaxPreviewFloats);
  }
}

TEST(DdsFields, CommandResultsSurviveTheTripThroughTheMessage) {
  CommandResultData r;
  r.request_id = 0xFEDCBA9876543210ULL;
  r.kind = CommandKind::kCapture;
  r.ok = true;
  r.reason = "fine";
  r.capture.capture_id = 3;
  r.capture.tst_us = -5;
  r.capture.position = {1, 2, 3};
  r.capture.orientation = {0, 0, 0.7071, 0.7071};
  r.capture.lenses = {{0, true, ""}, {3, false, "lens 3: no image within 2 s"}};
  r.bundle_path = "/data/bundles/b1";
  const Sample<armap_msg_CommandResult> m = to_message(r, "backpack-01");
  EXPECT_EQ(get_string(m->rig_name), "backpack-01");
  const std::optional<CommandResultData> back = from_message(*m);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->request_id, r.request_id);
  EXPECT_EQ(back->kind, r.kind);
  EXPECT_EQ(back->ok, true);
  EXPECT_EQ(back->capture.capture_id, 3U);
  EXPECT_EQ(back->capture.tst_us, -5);
  EXPECT_EQ(back->capture.orientation, r.capture.orientation);
  ASSERT_EQ(back->capture.lenses.size(), 2U);
  EXPECT_EQ(back->capture.lenses[1].lens, 3);
  EXPECT_EQ(back->capture.lenses[1].reason, "lens 3: no image within 2 s");
  EXPECT_EQ(back->bundle_path, r.bundle_path);

  // Too many lenses or too long a path is refused, a long reason is shortened.
  r.capture.lenses.resize(armap_msg_kMaxLenses + 1);
  EXPECT_THROW(to_message(r, "backpack-01"), std::length_error);
  r.capture.lenses.clear();
  r.bundle_path = std::string(armap_msg_kPathMax + 1, 'p');
  EXPECT_THROW(to_message(r, "backpack-01"), std::length_error);
  r.bundle_path.clear();
  r.reason = std::string(1000, 'r');
  EXPECT_EQ(from_message(*to_message(r, "backpack-01"))->reason.size(), armap_msg_kReasonMax);
}

TEST(DdsFields, CommandsSurviveTheTripAndUnknownKindsAreNoticed) {
  const CommandRequest request{42, CommandKind::kStartSession, "corridor-2"};
  Sample<armap_msg_Command> m = to_message(request, "backpack-01");
  const std::optional<CommandRequest> back = from_message(*m);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->request_id, 42U);
  EXPECT_EQ(back->kind, CommandKind::kStartSession);
  EXPECT_EQ(back->argument, "corridor-2");
  set_enum_value(m->kind, 7);  // a newer pad's kind
  EXPECT_FALSE(from_message(*m));
  EXPECT_THROW(to_message(CommandRequest{1, CommandKind::kStartSession, std::string(300, 'n')}, "r"),
               std::length_error);
}

TEST(DdsFields, EnumeratorsHaveTheirIdlNames) {
  EXPECT_EQ(session_state_name(armap_msg_SESSION_RECORDING), "RECORDING");
  EXPECT_EQ(lidar_sync_name(armap_msg_LIDAR_SILENT), "SILENT");
  EXPECT_EQ(imu_state_name(armap_msg_IMU_GONE), "GONE");
  EXPECT_EQ(filter_state_name(armap_msg_FILTER_TRACKING), "TRACKING");
  EXPECT_EQ(pose_health_name(armap_msg_POSE_PRIOR_ONLY), "PRIOR_ONLY");
  EXPECT_EQ(guidance_flag_name(armap_msg_GUIDANCE_NOT_COVERED_BY_TILTED), "NOT_COVERED_BY_TILTED");
  armap_msg_SessionState newer{};
  set_enum_value(newer, 9);  // a newer daemon's state
  EXPECT_EQ(session_state_name(newer), "UNKNOWN(9)");
  EXPECT_EQ(enum_value(newer), 9U);
  for (int f = armap_msg_GUIDANCE_WALKING_TOO_FAST; f <= armap_msg_GUIDANCE_CAPTURE_FAILED; ++f) {
    const auto flag = static_cast<armap_msg_GuidanceFlag>(f);
    EXPECT_EQ(guidance_flag_from_name(guidance_flag_name(flag)), flag);
  }
  EXPECT_FALSE(guidance_flag_from_name("disk_low"));
}

}  // namespace
}  // namespace armap::daemon::dds
