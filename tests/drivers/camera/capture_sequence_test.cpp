// The capture sequence end to end on real sockets: the daemon's side on the UNIX CAN transport, a
// fake time-server board on the other socket answering (or not) HOST_CAM_TRIGGER, the directory
// backend serving the lens images of a scratch bundle. Monotonic time is driven by the test.
#include "armap/camera/capture_sequence.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include "armap/config/rig_config.hpp"
#include "armap/camera/directory_camera_backend.hpp"
#include "camera_test_util.hpp"

namespace armap::camera {
namespace {

using test::FakeTimeServer;
using Mode = FakeTimeServer::Mode;
using timeserver::CamFiredEvent;
using timeserver::PpsEvent;

constexpr TstUs kT = 1'778'578'200'000'000;
constexpr HostNs kMs = 1'000'000;

// Stands in for a camera that never delivers: only to reach the sequence's image timeout.
class SilentBackend final : public CameraBackend {
 public:
  void begin(std::uint32_t id, std::uint8_t mask, HostNs, LensFetch& fetch) override {
    fetch = LensFetch{};
    fetch.capture_id = id;
    for (int k = 0; k < kLensCount; ++k) {
      if ((mask >> k) & 1) fetch.lenses[static_cast<std::size_t>(k)].state = LensState::kPending;
    }
  }
  void poll(LensFetch&, HostNs) override { ++polls; }
  void cancel() override { ++cancels; }
  const char* name() const override { return "silent"; }
  int polls = 0, cancels = 0;
};

class CaptureSequenceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* src = std::getenv("ARMAP_SOURCE_DIR");
    ASSERT_NE(src, nullptr) << "ARMAP_SOURCE_DIR not set (run through ctest)";
    rig_ = config::load_rig_config(std::string(src) + "/firmware_config/rig.yaml");
    config_ = capture_sequence_config(rig_);
  }

  void write_images(std::uint32_t capture_id, std::uint8_t lens_mask) {
    for (int k = 0; k < kLensCount; ++k) {
      if ((lens_mask >> k) & 1) {
        test::write_file(dir_.path(lens_image_path(capture_id, k, ImageFormat::kJpeg)), test::fake_jpeg(capture_id, k));
      }
    }
  }

  // The daemon's time-server loop: every frame decoded; PPS and pulses to the resolver, shutter
  // answers to the sequence; then the sequence's own timers.
  void pump(CaptureSequence& seq) {
    timeserver::ReceivedCanFrame in[16];
    for (std::size_t n; (n = host_.receive(in)) > 0;) {
      for (std::size_t i = 0; i < n; ++i) {
        const auto d = timeserver::decode_ts_frame(in[i].frame, config_.ids);
        ASSERT_TRUE(d.ok());
        if (const auto* p = std::get_if<PpsEvent>(&d.message)) resolver_.on_pps(*p, in[i].host_ns);
        if (const auto* f = std::get_if<CamFiredEvent>(&d.message)) seq.on_cam_fired(*f, in[i].host_ns, now_);
      }
    }
    seq.poll(now_);
  }

  std::optional<CaptureResult> run(CaptureSequence& seq, Mode mode, std::uint32_t us_since_pps, int max_ms = 500) {
    for (int step = 0; step < max_ms; ++step) {
      board_.serve(mode, us_since_pps);
      pump(seq);
      if (auto r = seq.take_result()) return r;
      now_ += kMs;
    }
    return std::nullopt;
  }

  void send_pps(TstUs tst) { board_.send(PpsEvent{tst}); }

  test::TempDir dir_;
  timeserver::UnixCanTransport host_{{dir_.path("host.sock"), dir_.path("ts.sock"), "can0", 0}};
  FakeTimeServer board_{dir_.path("ts.sock"), dir_.path("host.sock")};
  timeserver::PpsOffsetResolver resolver_{100};
  DirectoryCameraBackend backend_{dir_.path()};
  config::RigConfig rig_;
  CaptureSequenceConfig config_;
  HostNs now_ = 5'000 * kMs;
};

TEST_F(CaptureSequenceTest, ConfigComesFromTheRigFile) {
  EXPECT_EQ(config_.cam_fire_timeout_ms, 50);
  EXPECT_EQ(config_.capture_timeout_ms, 3000);
  EXPECT_EQ(config_.lens_mask, 0x0F);
  EXPECT_EQ(config_.ids.cam_trigger, 0x090);
}

TEST_F(CaptureSequenceTest, OkCaptureSharesTheFiredTst) {
  write_images(1, 0x0F);
  CaptureSequence seq(config_, host_, backend_, resolver_);
  send_pps(kT);
  pump(seq);
  std::string why;
  const auto id = seq.request(now_, &why);
  ASSERT_TRUE(id) << why;
  EXPECT_EQ(*id, 1u);
  EXPECT_EQ(seq.phase(), CapturePhase::kAwaitingFired);
  EXPECT_EQ(seq.deadline_mono_ns(), now_ + 50 * kMs);
  const auto r = run(seq, Mode::kAnswer, 123'456);
  ASSERT_TRUE(r);
  // The trigger on the wire: id 0x090, DLC 2, capture id, lens mask (rig.md).
  ASSERT_EQ(board_.raw_triggers.size(), 1u);
  EXPECT_EQ(board_.raw_triggers[0].can_id, 0x090u);
  EXPECT_EQ(board_.raw_triggers[0].len, 2);
  EXPECT_EQ(board_.raw_triggers[0].data[0], 1);
  EXPECT_EQ(board_.raw_triggers[0].data[1], 0x0F);
  EXPECT_EQ(r->event.status, CaptureStatus::kOk) << r->why;
  EXPECT_TRUE(r->why.empty()) << r->why;
  EXPECT_EQ(r->event.capture_id, 1u);
  EXPECT_EQ(r->event.tst_us, kT + 123'456);
  EXPECT_EQ(r->event.lens_mask, 0x0F);
  ASSERT_EQ(r->event.files.size(), 4u);
  for (int k = 0; k < kLensCount; ++k) {
    EXPECT_EQ(r->event.files[static_cast<std::size_t>(k)], "camera/1/lens" + std::to_string(k) + ".jpg");
    ASSERT_TRUE(r->lenses[static_cast<std::size_t>(k)].ok);
    EXPECT_EQ(r->lenses[static_cast<std::size_t>(k)].image.bytes, test::fake_jpeg(1, k));
  }
  EXPECT_GE(r->fired_mono_ns, r->trigger_mono_ns);
  EXPECT_EQ(seq.phase(), CapturePhase::kIdle);
  EXPECT_EQ(seq.stats().ok, 1u);
}

TEST_F(CaptureSequenceTest, NoAnswerIsATimeoutAndALateAnswerIsStray) {
  write_images(1, 0x0F);
  write_images(2, 0x0F);
  CaptureSequence seq(config_, host_, backend_, resolver_);
  send_pps(kT);
  pump(seq);
  const HostNs t0 = now_;
  ASSERT_TRUE(seq.request(now_, nullptr));
  const auto r = run(seq, Mode::kSilent, 0);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->event.status, CaptureStatus::kTimeout);
  EXPECT_EQ(r->why, "no TS_CAM_FIRED for capture 1 within 50 ms");
  EXPECT_GT(r->done_mono_ns - t0, 50 * kMs);
  EXPECT_LE(r->done_mono_ns - t0, 52 * kMs) << "the timeout fired late";
  EXPECT_TRUE(r->event.files.empty());
  EXPECT_EQ(r->event.tst_us, 0);
  // The board's answer to capture 1 arrives after all: ignored, counted; capture 2 is unaffected.
  board_.send(CamFiredEvent{1, 0x0F, 1000});
  ASSERT_TRUE(seq.request(now_, nullptr));
  const auto r2 = run(seq, Mode::kAnswer, 777);
  ASSERT_TRUE(r2);
  EXPECT_EQ(seq.stats().stray_fired, 1u);
  EXPECT_EQ(r2->event.capture_id, 2u);
  EXPECT_EQ(r2->event.status, CaptureStatus::kOk) << r2->why;
  EXPECT_EQ(r2->event.tst_us, kT + 777);
}

TEST_F(CaptureSequenceTest, LensMissingFromTheFiredMaskFails) {
  write_images(1, 0x0F);
  CaptureSequence seq(config_, host_, backend_, resolver_);
  send_pps(kT);
  pump(seq);
  ASSERT_TRUE(seq.request(now_, nullptr));
  const auto r = run(seq, Mode::kDropLens2, 500'000);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->event.status, CaptureStatus::kLensFailed);
  EXPECT_EQ(r->event.lens_mask, 0x0B);
  EXPECT_EQ(r->event.tst_us, kT + 500'000);
  EXPECT_FALSE(r->lenses[2].ok);
  EXPECT_EQ(r->lenses[2].why, "lens 2 did not fire (TS_CAM_FIRED lens mask 0x0B)");
  EXPECT_EQ(r->why, r->lenses[2].why);
  const std::vector<std::string> files = {"camera/1/lens0.jpg", "camera/1/lens1.jpg", "camera/1/lens3.jpg"};
  EXPECT_EQ(r->event.files, files);
}

TEST_F(CaptureSequenceTest, AnswerWithAnotherIdDoesNotCount) {
  write_images(1, 0x0F);
  CaptureSequence seq(config_, host_, backend_, resolver_);
  send_pps(kT);
  pump(seq);
  ASSERT_TRUE(seq.request(now_, nullptr));
  const auto r = run(seq, Mode::kWrongId, 1000);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->event.status, CaptureStatus::kTimeout);
  EXPECT_EQ(seq.stats().stray_fired, 1u);
  EXPECT_EQ(seq.stats().timeouts, 1u);
}

TEST_F(CaptureSequenceTest, MissingLensImageFailsThatLens) {
  write_images(1, 0x07);  // no lens3.jpg
  test::write_file(dir_.path("camera/1/lens1.jpg"), {'n', 'o', 't', ' ', 'j', 'p', 'e', 'g'});
  CaptureSequence seq(config_, host_, backend_, resolver_);
  send_pps(kT);
  pump(seq);
  ASSERT_TRUE(seq.request(now_, nullptr));
  const auto r = run(seq, Mode::kAnswer, 42);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->event.status, CaptureStatus::kLensFailed);
  EXPECT_TRUE(r->lenses[0].ok);
  EXPECT_TRUE(r->lenses[2].ok);
  EXPECT_EQ(r->lenses[1].why, "lens 1: camera/1/lens1.jpg: not a JPEG (first bytes)");
  EXPECT_EQ(r->lenses[3].why, "lens 3: no image: neither camera/1/lens3.jpg nor camera/1/lens3.png exists");
  EXPECT_EQ(r->why, r->lenses[1].why + "; " + r->lenses[3].why);
  const std::vector<std::string> files = {"camera/1/lens0.jpg", "camera/1/lens2.jpg"};
  EXPECT_EQ(r->event.files, files);
  EXPECT_EQ(r->event.lens_mask, 0x0F) << "all four fired; two images were bad";
}

TEST_F(CaptureSequenceTest, OneCaptureAtATime) {
  write_images(1, 0x0F);
  CaptureSequence seq(config_, host_, backend_, resolver_);
  send_pps(kT);
  pump(seq);
  ASSERT_TRUE(seq.request(now_, nullptr));
  std::string why;
  EXPECT_FALSE(seq.request(now_, &why));
  EXPECT_EQ(why, "capture 1 is not done (awaiting TS_CAM_FIRED)");
  board_.serve(Mode::kAnswer, 10);
  // The directory backend reads one lens per poll: a few rounds of the loop.
  for (int i = 0; i < 10 && seq.phase() != CapturePhase::kResultReady; ++i) pump(seq);
  EXPECT_EQ(seq.phase(), CapturePhase::kResultReady);
  EXPECT_FALSE(seq.request(now_, &why)) << "a result not taken yet blocks the next capture";
  ASSERT_TRUE(seq.take_result());
  EXPECT_FALSE(seq.take_result());
  EXPECT_TRUE(seq.request(now_, &why)) << why;
  EXPECT_EQ(seq.stats().refused_busy, 2u);
}

TEST_F(CaptureSequenceTest, TriggerThatCannotBeSentEndsAtOnce) {
  write_images(1, 0x0F);
  timeserver::UnixCanTransport lonely({dir_.path("lonely.sock"), dir_.path("nobody.sock"), "can0", 0});
  CaptureSequence seq(config_, lonely, backend_, resolver_);
  ASSERT_TRUE(seq.request(now_, nullptr));
  const auto r = seq.take_result();
  ASSERT_TRUE(r);
  EXPECT_EQ(r->event.status, CaptureStatus::kTimeout);
  EXPECT_EQ(r->why.rfind("HOST_CAM_TRIGGER not sent on can0: would-block", 0), 0u) << r->why;
}

TEST_F(CaptureSequenceTest, CaptureIdWrapsOnTheWire) {
  config_.first_capture_id = 255;
  write_images(255, 0x0F);
  write_images(256, 0x0F);
  CaptureSequence seq(config_, host_, backend_, resolver_);
  send_pps(kT);
  pump(seq);
  for (std::uint32_t expected : {255u, 256u}) {
    ASSERT_EQ(seq.request(now_, nullptr), expected);
    const auto r = run(seq, Mode::kAnswer, 5);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->event.status, CaptureStatus::kOk) << r->why;
    EXPECT_EQ(r->event.capture_id, expected);
    EXPECT_EQ(r->event.files[0], "camera/" + std::to_string(expected) + "/lens0.jpg");
  }
  ASSERT_EQ(board_.raw_triggers.size(), 2u);
  EXPECT_EQ(board_.raw_triggers[0].data[0], 255);
  EXPECT_EQ(board_.raw_triggers[1].data[0], 0);
}

// docs/simulator.md "Known limits": a TS_CAM_FIRED due just before a PPS, sent after it.
TEST_F(CaptureSequenceTest, ShotJustBeforeAPpsSentAfterItKeepsItsSecond) {
  write_images(1, 0x0F);
  CaptureSequence seq(config_, host_, backend_, resolver_);
  send_pps(kT);
  pump(seq);
  ASSERT_TRUE(seq.request(now_, nullptr));
  // The board fires at kT + 999800 µs; the next PPS wins arbitration, the answer follows it.
  board_.serve(Mode::kSilent, 0);
  send_pps(kT + kUsPerSecond);
  board_.send(CamFiredEvent{1, 0x0F, 999'800});
  const auto r = run(seq, Mode::kSilent, 0);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->event.status, CaptureStatus::kOk) << r->why;
  EXPECT_EQ(r->event.tst_us, kT + 999'800) << "resolved against the newest PPS: a second late";
}

TEST_F(CaptureSequenceTest, ShotBeforeAnyPpsWaitsForOne) {
  write_images(1, 0x0F);
  SilentBackend silent;
  CaptureSequence seq(config_, host_, silent, resolver_);
  ASSERT_TRUE(seq.request(now_, nullptr));
  board_.serve(Mode::kAnswer, 900'000);
  pump(seq);
  EXPECT_EQ(seq.phase(), CapturePhase::kFetching);
  // Images take the whole timeout and no PPS ever comes: undatable, so the pad hears timeout.
  const auto r = run(seq, Mode::kSilent, 0, 3100);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->event.status, CaptureStatus::kTimeout);
  EXPECT_NE(r->why.find("no image from the silent backend within 3000 ms"), std::string::npos) << r->why;
  EXPECT_NE(r->why.find("no TS_PPS received: the shot of capture 1 cannot be dated"), std::string::npos) << r->why;
  EXPECT_GE(silent.cancels, 1);
  EXPECT_GT(silent.polls, 1000) << "the backend was not driven by poll()";
}

TEST_F(CaptureSequenceTest, PpsAfterTheShotStillDatesIt) {
  write_images(1, 0x0F);
  CaptureSequence seq(config_, host_, backend_, resolver_);
  ASSERT_TRUE(seq.request(now_, nullptr));
  // Shot at 0.9 s into a second whose PPS the host never saw; the next PPS (kT + 1 s) comes after.
  board_.serve(Mode::kSilent, 0);
  board_.send(CamFiredEvent{1, 0x0F, 900'000});
  pump(seq);
  send_pps(kT + kUsPerSecond);
  const auto r = run(seq, Mode::kSilent, 0);
  ASSERT_TRUE(r);
  // The host received that PPS µs after the answer, so of the instants with offset 900000 on the
  // PPS grid the one nearest the host clock is 0.1 s before the PPS: kT + 0.9 s.
  EXPECT_EQ(r->event.tst_us, kT + 900'000);
  EXPECT_EQ(r->event.status, CaptureStatus::kOk) << r->why;
}

}  // namespace
}  // namespace armap::camera
