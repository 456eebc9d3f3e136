// imu.xbus cut into the emulator's per-pulse chunks: line garbage stays with the message after it,
// a cut tail is not played, and the emulator frames the same bytes into as many messages.
#include "armap/replay/imu_stream.hpp"

#include <gtest/gtest.h>

#include "armap/io/xbus_message.hpp"
#include "armap/test/file_bytes.hpp"
#include "armap/test/scratch_dir.hpp"
#include "armap/xsens/emulator/mti3_emulator.hpp"

namespace armap::replay {
namespace {

TEST(ImuStream, ChunksEndAtEachMessageAndACutTailIsNotPlayed) {
  const test::ScratchDir dir("armap_imu_stream");
  std::vector<std::uint8_t> bytes;
  const std::vector<std::uint8_t> small(10, 0x11), big(300, 0x22);  // normal and extended length
  io::xbus_encode_append(bytes, 0x36, small);       // 0 .. 15
  bytes.insert(bytes.end(), {0x00, 0x13, 0x37});    // line garbage: 15 .. 18
  io::xbus_encode_append(bytes, 0x36, big);         // 18 .. 325 (7 + 300)
  io::xbus_encode_append(bytes, 0x36, small);       // 325 .. 340
  const std::size_t whole = bytes.size();
  std::vector<std::uint8_t> cut;
  io::xbus_encode_append(cut, 0x36, small);
  bytes.insert(bytes.end(), cut.begin(), cut.begin() + 6);  // the power went in the middle of a message
  test::write_file(dir.path("imu.xbus"), bytes);

  const ImuStream s = load_imu_stream(dir.path("imu.xbus"));
  ASSERT_EQ(s.messages(), 3u);
  EXPECT_EQ(s.message_begin, (std::vector<std::size_t>{0, 18, 325}));
  EXPECT_EQ(s.chunk_end, (std::vector<std::size_t>{15, 325, 340}));
  EXPECT_EQ(s.chunk_begin(1), 15u) << "the garbage goes out with the message after it";
  EXPECT_EQ(s.bytes.size(), whole);
  EXPECT_EQ(s.bytes_after_last_message, 6u);
  EXPECT_TRUE(std::equal(s.bytes.begin(), s.bytes.end(), bytes.begin()));

  xsens::emulator::Mti3EmulatorOptions o;
  o.link_path = dir.path("imu");
  xsens::emulator::Mti3Emulator emu(o);
  emu.set_stream(s.bytes);
  EXPECT_EQ(emu.stream_messages_left(), s.messages()) << "one pulse per message, as the replay counts them";
}

TEST(ImuStream, AMissingFileIsAnErrorNamingIt) {
  try {
    load_imu_stream("/no/such/bundle/imu.xbus");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/bundle/imu.xbus"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace armap::replay
