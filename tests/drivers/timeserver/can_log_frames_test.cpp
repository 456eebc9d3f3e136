// can.log glue: frames received from a transport, written with core/io's candump writer, read back
// with its reader, are the frames that were received (µs-floored host time), with the direction of
// rig.md's table.
#include "armap/timeserver/can_log_frames.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <vector>

#include "armap/timeserver/ts_codec.hpp"
#include "armap/timeserver/unix_can_transport.hpp"
#include "armap/io/candump_reader.hpp"
#include "armap/io/candump_writer.hpp"
#include "armap/sim/sensors/time_server_simulator.hpp"
#include "ts_test_util.hpp"

namespace armap::timeserver {
namespace {

using test::raw_frame;
using test::TempDir;

bool same_frame(const struct can_frame& a, const struct can_frame& b) {
  return a.can_id == b.can_id && a.len == b.len && std::memcmp(a.data, b.data, a.len) == 0;
}

TEST(CanLogFrames, OneRecordPerKindOfFrame) {
  const TsIds ids;
  const io::CanLogRecord pps =
      to_can_log_record(encode_ts_frame(PpsEvent{0x0102030405060708}, ids), 1'700'000'000'123'456'789, "can0");
  EXPECT_EQ(io::format_candump_line(pps), "(1700000000.123456) can0 080#0807060504030201");
  const io::CanLogRecord trig = to_can_log_record(encode_ts_frame(CamTriggerCommand{3, 0x0F}, ids), 5'000'000, "can0");
  EXPECT_EQ(io::format_candump_line(trig), "(0000000000.005000) can0 090#030F");
  EXPECT_EQ(io::format_candump_line(to_can_log_record(raw_frame(0x1ABCDE | CAN_EFF_FLAG, {0xAA}), 0, "can0")),
            "(0000000000.000000) can0 001ABCDE#AA");
  EXPECT_EQ(io::format_candump_line(to_can_log_record(raw_frame(0x081 | CAN_RTR_FLAG, {}, 8), 0, "can0")),
            "(0000000000.000000) can0 081#R8");
  struct can_frame too_long = raw_frame(0x080, {}, 9);
  EXPECT_THROW(to_can_log_record(too_long, 0, "can0"), std::invalid_argument);
}

TEST(CanLogFrames, DirectionFollowsTheRigTable) {
  const TsIds ids;
  LoggedCanFrame f;
  io::CanLogRecord r;
  ASSERT_TRUE(io::parse_candump_line("(1.000000) can0 090#010F", r, nullptr));
  ASSERT_TRUE(from_can_log_record(r, ids, f, nullptr));
  EXPECT_EQ(f.direction, CanDirection::kHostToTs);
  ASSERT_TRUE(io::parse_candump_line("(1.000000) can0 082#010F000000000000", r, nullptr));
  ASSERT_TRUE(from_can_log_record(r, ids, f, nullptr));
  EXPECT_EQ(f.direction, CanDirection::kTsToHost);
  // An extended frame whose low bits spell the trigger id is not the trigger.
  ASSERT_TRUE(io::parse_candump_line("(1.000000) can0 00000090#010F", r, nullptr));
  ASSERT_TRUE(from_can_log_record(r, ids, f, nullptr));
  EXPECT_EQ(f.frame.can_id, 0x090u | CAN_EFF_FLAG);
  EXPECT_EQ(f.direction, CanDirection::kTsToHost);
  r.dlc = 9;
  std::string why;
  const LoggedCanFrame before = f;
  EXPECT_FALSE(from_can_log_record(r, ids, f, &why));
  EXPECT_NE(why.find("DLC 9"), std::string::npos) << why;
  EXPECT_EQ(f.frame.can_id, before.frame.can_id);
}

TEST(CanLogFrames, FlagsRoundTripThroughALine) {
  const TsIds ids;
  const struct can_frame frames[] = {raw_frame(0x080, {1, 2, 3, 4, 5, 6, 7, 8}),
                                     raw_frame(0x090, {9, 10}),
                                     raw_frame(0x7FF, {}),
                                     raw_frame(0x1FFFFFFF | CAN_EFF_FLAG, {1, 2, 3}),
                                     raw_frame(0x123 | CAN_RTR_FLAG, {}, 3),
                                     raw_frame(CAN_ERR_FLAG | 0x40, {0, 0, 0, 0, 0, 0, 0, 0})};
  for (const struct can_frame& f : frames) {
    io::CanLogRecord parsed;
    const std::string line = io::format_candump_line(to_can_log_record(f, 42'000'999, "can0"));
    ASSERT_TRUE(io::parse_candump_line(line, parsed, nullptr)) << line;
    LoggedCanFrame back;
    ASSERT_TRUE(from_can_log_record(parsed, ids, back, nullptr)) << line;
    EXPECT_TRUE(same_frame(back.frame, f)) << line;
    EXPECT_EQ(back.host_ns, 42'000'000) << "host time floored to the log's µs";
  }
}

// The recorder's path end to end: the simulated board's frames go over the UNIX transport, the
// received frames are logged with their receive stamps, and the log reads back to the same frames.
TEST(CanLogFrames, TransportReceivedFramesReadBackIdentical) {
  TempDir dir;
  const TsIds ids;
  sim::TimeServerSimConfig c;
  c.frame_loss_probability = 0.0;
  const TstUs start = 1'778'578'200'000'000;
  const sim::TimeServerOutput bus =
      sim::simulate_time_server(c, start, start + 3 * kUsPerSecond, {{9, start + 1'500'000, 0x0F}}, 3);
  UnixCanTransport board({dir.path("ts.sock"), dir.path("host.sock"), "can0", 0});
  UnixCanTransport host({dir.path("host.sock"), dir.path("ts.sock"), "can0", 0});
  io::CandumpWriter writer(dir.path("can.log"));
  std::vector<ReceivedCanFrame> received, batch(16);
  for (const sim::CanWireFrame& w : bus.frames) {
    struct can_frame f {};
    f.can_id = w.id;
    f.len = w.dlc;
    std::memcpy(f.data, w.data.data(), 8);
    while (board.send(f) == CanSendStatus::kWouldBlock) {
      const std::size_t k = host.receive(batch);
      received.insert(received.end(), batch.begin(), batch.begin() + static_cast<std::ptrdiff_t>(k));
    }
  }
  for (std::size_t k; (k = host.receive(batch)) > 0;) {
    received.insert(received.end(), batch.begin(), batch.begin() + static_cast<std::ptrdiff_t>(k));
  }
  ASSERT_EQ(received.size(), bus.frames.size());
  for (const ReceivedCanFrame& r : received) writer.write(to_can_log_record(r.frame, r.host_ns, host.interface_name()));
  writer.close();

  io::CandumpReader reader(dir.path("can.log"));
  io::CanLogRecord rec;
  std::size_t i = 0;
  while (reader.next(rec)) {
    ASSERT_LT(i, received.size());
    LoggedCanFrame back;
    std::string why;
    ASSERT_TRUE(from_can_log_record(rec, ids, back, &why)) << why;
    EXPECT_TRUE(same_frame(back.frame, received[i].frame)) << "record " << i;
    EXPECT_EQ(back.host_ns, received[i].host_ns / 1000 * 1000) << "record " << i;
    EXPECT_EQ(back.direction, bus.frames[i].host_to_ts ? CanDirection::kHostToTs : CanDirection::kTsToHost);
    EXPECT_EQ(rec.interface, "can0");
    ++i;
  }
  EXPECT_EQ(i, received.size());
  EXPECT_EQ(reader.truncated_tail_bytes(), 0u);
}

}  // namespace
}  // namespace armap::timeserver
