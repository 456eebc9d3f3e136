// The MTi-3 session's protocol on virtual time: no pty, no sleeping. The test plays the device
// (acks, DeviceID, firmware, echoes, Error answers, WakeUp, silence) and the clock, and checks the
// requests, retries, deadlines and backoff to the millisecond. The same session on a real
// pseudo-terminal against the emulator is mti3_session_test.cpp.
#include "armap/xsens/mti3_session_machine.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "armap/xsens/emulator/mtdata2_writer.hpp"
#include "armap/xsens/message_ids.hpp"
#include "armap/xsens/status_word.hpp"
#include "armap/io/byte_order.hpp"
#include "armap/io/xbus_framer.hpp"
#include "armap/io/xbus_message.hpp"
#include "session_harness.hpp"

namespace armap::xsens {
namespace {

using namespace std::chrono_literals;
using TimePoint = Mti3SessionMachine::TimePoint;

// The rig file's IMU session, with its real timeouts (300 ms x 3, backoff 100 ms .. 5 s).
Mti3SessionConfig rig_config() { return testing::rig_file_session_config(); }

std::vector<std::uint8_t> frame(std::uint8_t mid, std::span<const std::uint8_t> payload = {}) {
  return io::xbus_encode(mid, payload);
}

// A session on a virtual clock, with everything its callbacks and its output produced.
struct VirtualSession {
  explicit VirtualSession(Mti3SessionConfig config = rig_config())
      : machine(std::move(config),
                Mti3SessionCallbacks{[this](const ImuSample& s, const Mtdata2Values&) { samples.push_back(s); },
                                     [this](std::span<const std::uint8_t> b, HostNs host_ns) {
                                       raw.insert(raw.end(), b.begin(), b.end());
                                       raw_host_ns.push_back(host_ns);
                                     },
                                     [this](const SessionEvent& e) { events.push_back(e); }},
                start) {}

  // Host time of the virtual instant (the shell would read CLOCK_MONOTONIC).
  HostNs host_ns() const { return std::chrono::duration_cast<std::chrono::nanoseconds>(now - start).count(); }
  void advance_to(TimePoint t) {
    now = t;
    machine.on_tick(now);
  }
  void receive(std::span<const std::uint8_t> bytes) { machine.on_bytes(bytes, now, host_ns()); }
  // The requests written since the last call, as MIDs (payloads kept in `last_requests`).
  std::vector<std::uint8_t> written() {
    framer.push(machine.output());
    machine.clear_output();
    std::vector<std::uint8_t> mids;
    last_requests.clear();
    io::XbusMessage m;
    while (framer.next(m)) {
      mids.push_back(m.mid);
      last_requests.push_back(m);
    }
    return mids;
  }
  // Answers the one pending request the way an MTi-3 does (ETH write_ack: MID + 1, with the
  // identity, the applied configuration or the echoed sync setting).
  std::vector<std::uint8_t> answer_to(const io::XbusMessage& request) const {
    switch (request.mid) {
      case mid::kReqDid: {
        std::uint8_t id[4];
        io::store_be32(id, 0x03880B2A);
        return frame(mid::kDeviceId, id);
      }
      case mid::kReqFirmwareRevision: {
        const std::uint8_t fw[3] = {1, 8, 2};
        return frame(mid::kFirmwareRevision, fw);
      }
      default:
        return frame(mid::ack_of(request.mid), request.payload);
    }
  }
  // Opens the port and answers the first `steps` requests; the next one waits in output().
  void open_and_answer(int steps) {
    machine.on_opened(now);
    for (int step = 0; step < steps; ++step) {
      written();
      receive(answer_to(last_requests.back()));
    }
  }
  // Answers every request as it comes until the session measures; returns the MIDs requested.
  std::vector<std::uint8_t> configure() {
    std::vector<std::uint8_t> all;
    for (int guard = 0; guard < 16 && machine.state() != SessionState::kMeasuring; ++guard) {
      for (std::uint8_t m : written()) all.push_back(m);
      if (last_requests.empty()) break;
      receive(answer_to(last_requests.back()));
    }
    return all;
  }
  std::vector<const SessionEvent*> of_kind(SessionEventKind k) const { return testing::events_of_kind(events, k); }

  TimePoint start = TimePoint{} + 1000h;  // any origin: the machine only compares and adds
  TimePoint now = start;
  std::vector<ImuSample> samples;
  std::vector<std::uint8_t> raw;
  std::vector<HostNs> raw_host_ns;
  std::vector<SessionEvent> events;
  io::XbusFramer framer;
  std::vector<io::XbusMessage> last_requests;
  Mti3SessionMachine machine;  // last: its callbacks use the members above
};

// One MTData2 message with the rig's outputs (or, with `outputs`, only those).
std::vector<std::uint8_t> mtdata2(const OutputConfiguration& outputs, std::uint16_t counter) {
  Mtdata2Values v;
  v.packet_counter = counter;
  v.sample_time_fine = 1000u + 100u * counter;
  v.quaternion.value = {1.0, 0.0, 0.0, 0.0};
  v.acceleration_m_s2.value = {0.0, 0.0, 9.81};
  v.rate_of_turn_rad_s.value = {0.0, 0.0, 0.1};
  v.status_word = status_bit::kSelfTestOk | status_bit::kOrientationValid;
  std::vector<std::uint8_t> payload;
  emulator::write_mtdata2(outputs, v, payload);
  return frame(mid::kMtData2, payload);
}

TEST(Mti3SessionMachine, ConfiguresInTheRigsOrderAndStreamsFromTheAckOn) {
  VirtualSession s;
  EXPECT_EQ(s.machine.state(), SessionState::kClosed);
  EXPECT_EQ(s.machine.next_deadline(), s.start);  // open at once
  s.machine.on_opened(s.now);
  EXPECT_EQ(s.machine.next_deadline(), s.start + 300ms);

  const std::vector<std::uint8_t> requests = s.configure();
  const std::vector<std::uint8_t> expected = {mid::kGoToConfig,          mid::kReqDid,
                                              mid::kReqFirmwareRevision, mid::kSetOutputConfiguration,
                                              mid::kSetSyncSettings,     mid::kGoToMeasurement};
  EXPECT_EQ(requests, expected);
  EXPECT_EQ(s.machine.state(), SessionState::kMeasuring);
  EXPECT_EQ(s.machine.device().device_id, 0x03880B2Au);
  ASSERT_EQ(s.of_kind(SessionEventKind::kDeviceInfo).size(), 1u);
  EXPECT_EQ(s.of_kind(SessionEventKind::kDeviceInfo)[0]->text, "device id 0x03880B2A, firmware 1.8.2");
  EXPECT_TRUE(s.of_kind(SessionEventKind::kConfigMismatch).empty());
  EXPECT_TRUE(s.raw.empty());  // the GoToMeasurementAck itself is not measurement data

  // The configuration requests carried exactly the rig file's outputs and sync setting (checked
  // on a second session that stops before each answer).
  VirtualSession t;
  t.open_and_answer(3);
  t.written();
  ASSERT_EQ(t.last_requests.size(), 1u);
  OutputConfiguration asked;
  ASSERT_TRUE(parse_output_configuration(t.last_requests[0].payload, asked).ok());
  EXPECT_EQ(asked, t.machine.config().outputs);
  t.receive(t.answer_to(t.last_requests[0]));
  t.written();
  ASSERT_EQ(t.last_requests.size(), 1u);
  EXPECT_EQ(parse_sync_setting(t.last_requests[0].payload), t.machine.config().sync);

  // Measurement: bytes are passed on as read, stamped with the host time given with them.
  s.advance_to(s.now + 10ms);
  const auto m0 = mtdata2(s.machine.config().outputs, 7);
  s.receive(m0);
  ASSERT_EQ(s.samples.size(), 1u);
  EXPECT_EQ(s.samples[0].packet_counter, 7);
  EXPECT_EQ(s.samples[0].host_ns, 10'000'000);
  EXPECT_EQ(s.samples[0].tst_us, 0);  // the clock stamps it, not the session
  EXPECT_EQ(s.raw, m0);
  EXPECT_EQ(s.raw_host_ns, std::vector<HostNs>{10'000'000});
  EXPECT_EQ(s.machine.stats().samples, 1u);
  EXPECT_EQ(s.machine.stats().measurement_bytes, m0.size());
  EXPECT_TRUE(s.written().empty());  // measuring: nothing to say to the device
}

TEST(Mti3SessionMachine, BytesAfterTheMeasurementAckInTheSameChunkAreMeasurementData) {
  VirtualSession s;
  s.open_and_answer(5);
  ASSERT_EQ(s.written(), std::vector<std::uint8_t>{mid::kGoToMeasurement});
  // The ack and the first two messages in one read, then the next message one byte at a time.
  std::vector<std::uint8_t> chunk = frame(mid::kGoToMeasurementAck);
  const auto m1 = mtdata2(s.machine.config().outputs, 1), m2 = mtdata2(s.machine.config().outputs, 2);
  chunk.insert(chunk.end(), m1.begin(), m1.end());
  chunk.insert(chunk.end(), m2.begin(), m2.end());
  s.receive(chunk);
  EXPECT_EQ(s.machine.state(), SessionState::kMeasuring);
  ASSERT_EQ(s.samples.size(), 2u);
  const auto m3 = mtdata2(s.machine.config().outputs, 3);
  for (const std::uint8_t b : m3) s.receive(std::span<const std::uint8_t>(&b, 1));
  ASSERT_EQ(s.samples.size(), 3u);
  std::vector<std::uint8_t> expected_raw(m1);
  expected_raw.insert(expected_raw.end(), m2.begin(), m2.end());
  expected_raw.insert(expected_raw.end(), m3.begin(), m3.end());
  EXPECT_EQ(s.raw, expected_raw);
}

TEST(Mti3SessionMachine, UnansweredRequestIsResentAtEachTimeoutThenFailsWithDoublingBackoff) {
  VirtualSession s;
  std::vector<std::chrono::milliseconds> backoffs;
  for (int open = 0; open < 8; ++open) {
    const TimePoint opened = s.now;
    s.machine.on_opened(opened);
    ASSERT_EQ(s.written(), std::vector<std::uint8_t>{mid::kGoToConfig});
    s.advance_to(opened + 299ms);
    EXPECT_TRUE(s.written().empty());
    s.advance_to(opened + 300ms);  // attempt 2
    EXPECT_EQ(s.written(), std::vector<std::uint8_t>{mid::kGoToConfig});
    EXPECT_EQ(s.machine.next_deadline(), opened + 600ms);
    s.advance_to(opened + 600ms);  // attempt 3
    EXPECT_EQ(s.written(), std::vector<std::uint8_t>{mid::kGoToConfig});
    s.advance_to(opened + 900ms);  // gives up
    EXPECT_TRUE(s.written().empty());
    ASSERT_EQ(s.machine.state(), SessionState::kClosed);
    backoffs.push_back(std::chrono::duration_cast<std::chrono::milliseconds>(s.machine.reopen_at() - s.now));
    EXPECT_EQ(s.machine.next_deadline(), s.machine.reopen_at());
    s.advance_to(s.machine.reopen_at());
  }
  const std::vector<std::chrono::milliseconds> expected = {100ms, 200ms, 400ms, 800ms, 1600ms, 3200ms, 5000ms, 5000ms};
  EXPECT_EQ(backoffs, expected);

  const auto timeouts = s.of_kind(SessionEventKind::kCommandTimeout);
  ASSERT_EQ(timeouts.size(), 16u);
  EXPECT_EQ(timeouts[0]->text, "no answer to GoToConfig (0x30) within 300 ms; sending again (attempt 2 of 3)");
  EXPECT_EQ(timeouts[1]->text, "no answer to GoToConfig (0x30) within 300 ms; sending again (attempt 3 of 3)");
  EXPECT_EQ(timeouts[0]->mid, mid::kGoToConfig);
  const auto failed = s.of_kind(SessionEventKind::kCommandFailed);
  ASSERT_EQ(failed.size(), 8u);
  EXPECT_EQ(failed[0]->text, "GoToConfig (0x30): no answer after 3 attempts of 300 ms");
  EXPECT_EQ(s.events.back().kind, SessionEventKind::kStateChanged);
  EXPECT_EQ(s.events.back().text, "GoToConfig (0x30): no answer after 3 attempts of 300 ms; reopening in 5000 ms");
  EXPECT_EQ(s.machine.stats().command_timeouts, 24u);  // every expired wait, the last of each open too
  EXPECT_EQ(s.machine.stats().opens, 8u);
}

TEST(Mti3SessionMachine, OpenFailuresBackOffAndAnUnplugRetriesAfterTheShortestWait) {
  VirtualSession s;
  for (int i = 0; i < 3; ++i) {
    s.advance_to(s.machine.reopen_at());
    s.machine.on_open_failed("open /dev/armap-imu: No such file or directory", s.now);
  }
  EXPECT_EQ(s.machine.reopen_at(), s.now + 400ms);  // 100, 200, 400
  ASSERT_EQ(s.of_kind(SessionEventKind::kOpenFailed).size(), 3u);
  EXPECT_EQ(s.of_kind(SessionEventKind::kOpenFailed)[2]->text,
            "open /dev/armap-imu: No such file or directory; next try in 400 ms");

  // Measuring resets the backoff; an unplug then waits the shortest time, and a failing reopen
  // doubles from there.
  s.advance_to(s.machine.reopen_at());
  s.machine.on_opened(s.now);
  s.configure();
  ASSERT_EQ(s.machine.state(), SessionState::kMeasuring);
  s.advance_to(s.now + 20ms);
  s.machine.on_line_lost("read: Input/output error (device unplugged?)", s.now);
  EXPECT_EQ(s.machine.state(), SessionState::kClosed);
  EXPECT_EQ(s.machine.reopen_at(), s.now + 100ms);
  EXPECT_EQ(s.machine.stats().disconnects, 1u);
  ASSERT_EQ(s.of_kind(SessionEventKind::kDisconnected).size(), 1u);
  EXPECT_EQ(s.events.back().text, "read: Input/output error (device unplugged?)");
  s.machine.on_line_lost("a second report of the same loss", s.now);  // closed already: ignored
  EXPECT_EQ(s.machine.stats().disconnects, 1u);
  s.advance_to(s.machine.reopen_at());
  s.machine.on_open_failed("open /dev/armap-imu: No such file or directory", s.now);
  EXPECT_EQ(s.machine.reopen_at(), s.now + 200ms);
  s.advance_to(s.machine.reopen_at());
  s.machine.on_opened(s.now);
  s.configure();
  EXPECT_EQ(s.machine.state(), SessionState::kMeasuring);
  EXPECT_EQ(s.machine.stats().opens, 2u);
  EXPECT_EQ(s.of_kind(SessionEventKind::kDeviceInfo).size(), 2u);
}

TEST(Mti3SessionMachine, OnlyTheAckOfThePendingRequestAdvancesTheConfiguration) {
  VirtualSession s;
  s.machine.on_opened(s.now);
  s.written();
  s.receive(frame(mid::kGoToConfigAck));
  ASSERT_EQ(s.written(), std::vector<std::uint8_t>{mid::kReqDid});
  // A late second GoToConfigAck (an answer to a resent request) and an MTData2 from a device
  // still measuring change nothing: the DeviceID request keeps waiting, with its deadline.
  s.advance_to(s.now + 50ms);
  s.receive(frame(mid::kGoToConfigAck));
  s.receive(mtdata2(s.machine.config().outputs, 1));
  EXPECT_TRUE(s.written().empty());
  EXPECT_EQ(s.machine.next_deadline(), s.start + 300ms);
  EXPECT_EQ(s.machine.stats().config_state_messages, 1u);
  EXPECT_TRUE(s.samples.empty());
  EXPECT_TRUE(s.raw.empty());
  // The answer, split over two reads, is taken.
  std::uint8_t id[4];
  io::store_be32(id, 0x01020304);
  const auto answer = frame(mid::kDeviceId, id);
  s.receive(std::span(answer).first(3));
  EXPECT_TRUE(s.written().empty());
  s.receive(std::span(answer).subspan(3));
  EXPECT_EQ(s.written(), std::vector<std::uint8_t>{mid::kReqFirmwareRevision});
  EXPECT_EQ(s.machine.device().device_id, 0x01020304u);
  EXPECT_EQ(s.machine.next_deadline(), s.now + 300ms);  // a new request, a new wait
}

TEST(Mti3SessionMachine, ErrorAnswerFailsTheRequestButOverflowNoticesDoNot) {
  VirtualSession s;
  s.open_and_answer(3);
  ASSERT_EQ(s.written(), std::vector<std::uint8_t>{mid::kSetOutputConfiguration});
  const std::uint8_t overflow[1] = {0x29};
  s.receive(frame(mid::kError, overflow));
  EXPECT_EQ(s.machine.state(), SessionState::kConfiguring);
  ASSERT_EQ(s.of_kind(SessionEventKind::kDeviceError).size(), 1u);
  EXPECT_TRUE(s.of_kind(SessionEventKind::kCommandFailed).empty());

  const std::uint8_t invalid[1] = {0x21};
  s.receive(frame(mid::kError, invalid));
  const auto errors = s.of_kind(SessionEventKind::kDeviceError);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[1]->mid, mid::kSetOutputConfiguration);
  EXPECT_EQ(errors[1]->error_code, 0x21);
  EXPECT_EQ(errors[1]->text, "device error 0x21 (invalid parameter)");
  ASSERT_EQ(s.of_kind(SessionEventKind::kCommandFailed).size(), 1u);
  EXPECT_EQ(s.of_kind(SessionEventKind::kCommandFailed)[0]->text,
            "SetOutputConfiguration (0xC0) answered with device error 0x21 (invalid parameter)");
  EXPECT_EQ(s.machine.state(), SessionState::kClosed);
  EXPECT_EQ(s.machine.reopen_at(), s.now + 100ms);
  EXPECT_EQ(s.machine.stats().device_errors, 2u);
  EXPECT_TRUE(s.written().empty());
}

TEST(Mti3SessionMachine, AppliedOutputsOtherThanAskedAreReportedAndConfigurationGoesOn) {
  VirtualSession s;
  s.open_and_answer(3);
  s.written();
  OutputConfiguration applied = s.machine.config().outputs;
  applied.entries[2].rate_hz = 50;  // the quaternion at half rate
  std::uint8_t payload[4 * kMaxOutputEntries];
  const std::size_t n = encode_output_configuration(applied, payload);
  s.receive(frame(mid::kOutputConfiguration, std::span<const std::uint8_t>(payload, n)));
  const auto mismatch = s.of_kind(SessionEventKind::kConfigMismatch);
  ASSERT_EQ(mismatch.size(), 1u);
  EXPECT_EQ(mismatch[0]->text,
            "device applied outputs 1020@65535 1060@65535 2010@50 4020@100 8020@100 E020@65535, asked for "
            "1020@65535 1060@65535 2010@100 4020@100 8020@100 E020@65535");
  EXPECT_EQ(s.written(), std::vector<std::uint8_t>{mid::kSetSyncSettings});
}

TEST(Mti3SessionMachine, WakeUpIsAnsweredAndConfigurationStartsAgainEvenWhileMeasuring) {
  VirtualSession s;
  s.machine.on_opened(s.now);
  s.written();
  s.receive(frame(mid::kWakeUp));  // power-up while the first request was on its way
  EXPECT_EQ(s.written(), (std::vector<std::uint8_t>{mid::kWakeUpAck, mid::kGoToConfig}));
  s.receive(s.answer_to(s.last_requests.back()));
  s.configure();
  ASSERT_EQ(s.machine.state(), SessionState::kMeasuring);

  s.advance_to(s.now + 1s);
  s.receive(frame(mid::kWakeUp));  // a brown-out: the device would measure with what it stored
  EXPECT_EQ(s.machine.state(), SessionState::kConfiguring);
  EXPECT_EQ(s.written(), (std::vector<std::uint8_t>{mid::kWakeUpAck, mid::kGoToConfig}));
  EXPECT_EQ(s.events.back().kind, SessionEventKind::kWakeUp);
  const auto transitions = s.of_kind(SessionEventKind::kStateChanged);
  EXPECT_EQ(transitions.back()->text, "device rebooted (WakeUp) while measuring");
  s.receive(s.answer_to(s.last_requests.back()));
  s.configure();
  EXPECT_EQ(s.machine.state(), SessionState::kMeasuring);
  EXPECT_EQ(s.machine.stats().opens, 1u);  // the port stayed open
  EXPECT_EQ(s.of_kind(SessionEventKind::kWakeUp).size(), 2u);
}

TEST(Mti3SessionMachine, SilenceWhileMeasuringIsReportedOnceAndItsEndToo) {
  VirtualSession s;
  s.machine.on_opened(s.now);
  s.configure();
  const TimePoint measuring_since = s.now;
  EXPECT_EQ(s.machine.next_deadline(), measuring_since + 1000ms);
  s.advance_to(measuring_since + 999ms);
  EXPECT_TRUE(s.of_kind(SessionEventKind::kNoData).empty());
  s.advance_to(measuring_since + 1000ms);
  ASSERT_EQ(s.of_kind(SessionEventKind::kNoData).size(), 1u);
  EXPECT_EQ(s.of_kind(SessionEventKind::kNoData)[0]->text,
            "measuring but no bytes for 1000 ms (is the time server pulsing SYNC_IN?)");
  EXPECT_EQ(s.machine.next_deadline(), TimePoint::max());  // reported; nothing more to time
  s.advance_to(measuring_since + 60s);
  EXPECT_EQ(s.of_kind(SessionEventKind::kNoData).size(), 1u);
  EXPECT_EQ(s.machine.state(), SessionState::kMeasuring);  // silence is not an unplug

  s.receive(mtdata2(s.machine.config().outputs, 1));
  EXPECT_EQ(s.of_kind(SessionEventKind::kDataResumed).size(), 1u);
  EXPECT_EQ(s.samples.size(), 1u);
  EXPECT_EQ(s.machine.next_deadline(), s.now + 1000ms);
}

TEST(Mti3SessionMachine, IncompleteMessagesAreReportedAtMostOncePerSecond) {
  VirtualSession s;
  s.machine.on_opened(s.now);
  s.configure();
  OutputConfiguration counter_only;
  counter_only.entries[0] = {0x1020, 0xFFFF};
  counter_only.count = 1;
  for (int k = 0; k < 5; ++k) {
    s.advance_to(s.now + 10ms);
    s.receive(mtdata2(counter_only, static_cast<std::uint16_t>(k)));
  }
  ASSERT_EQ(s.of_kind(SessionEventKind::kBadMessage).size(), 1u);
  const std::string& first = s.of_kind(SessionEventKind::kBadMessage)[0]->text;
  EXPECT_EQ(first.rfind("MTData2 at stream byte ", 0), 0u) << first;
  EXPECT_NE(first.find("; lacks rig outputs (field mask 0x"), std::string::npos) << first;
  s.advance_to(s.now + 960ms);  // 1 s after the first report
  s.receive(mtdata2(counter_only, 5));
  const auto bad = s.of_kind(SessionEventKind::kBadMessage);
  ASSERT_EQ(bad.size(), 2u);
  EXPECT_NE(bad[1]->text.find(" (+4 more)"), std::string::npos) << bad[1]->text;
  EXPECT_EQ(s.machine.stats().incomplete_messages, 6u);
  EXPECT_TRUE(s.samples.empty());
  EXPECT_EQ(s.raw.size(), 6 * mtdata2(counter_only, 0).size());  // the recorder still gets them
}

TEST(Mti3SessionMachine, GarbageOnTheLineIsCountedAndSkipped) {
  VirtualSession s;
  s.machine.on_opened(s.now);
  s.written();
  const std::vector<std::uint8_t> junk = {0x00, 0x13, 0x42, 0x77, 0x10};  // no preamble (FA) in it
  s.receive(junk);
  s.receive(frame(mid::kGoToConfigAck));
  EXPECT_EQ(s.written(), std::vector<std::uint8_t>{mid::kReqDid});
  EXPECT_EQ(s.machine.stats().framer_garbage_bytes, junk.size());
  EXPECT_EQ(s.machine.stats().bytes_read, junk.size() + 5);
}

}  // namespace
}  // namespace armap::xsens
