// armap-mti3-emulator: an MTi-3 on a pseudo-terminal, reachable through a symlink like udev's
// /dev/armap-imu, for bench runs of the daemon without the device.
//   armap-mti3-emulator --link PATH [--rate HZ] [--stream FILE] [--garbage N] [--silent]
#include <csignal>
#include <cstdio>
#include <fstream>
#include <thread>

#include "../common/cli_args.hpp"
#include "armap/drivers/xsens/emulator/mti3_emulator.hpp"

namespace {

constexpr const char* kUsage =
    "usage: armap-mti3-emulator --link PATH [--rate HZ] [--stream FILE] [--garbage N] [--silent]\n"
    "  --link PATH    symlink to create for the pty slave (open this as the IMU device)\n"
    "  --rate HZ      SYNC_IN pulse rate in measurement state (default 100)\n"
    "  --stream FILE  send this recorded Xbus byte stream (imu.xbus), one message per pulse,\n"
    "                 instead of generated samples\n"
    "  --garbage N    N random bytes before every answer and every generated message\n"
    "  --silent       never answer (a dead device)\n"
    "Runs until SIGINT/SIGTERM; prints the device state when it changes.\n";

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

const char* state_name(armap::xsens::emulator::EmulatorState s) {
  using armap::xsens::emulator::EmulatorState;
  switch (s) {
    case EmulatorState::kUnplugged:
      return "unplugged";
    case EmulatorState::kWaking:
      return "waking";
    case EmulatorState::kConfig:
      return "config";
    case EmulatorState::kMeasurement:
      return "measurement";
  }
  return "?";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace armap::xsens::emulator;
  using Clock = Mti3Emulator::Clock;
  try {
    armap::tools::CliArgs args(argc, argv, kUsage);
    Mti3EmulatorOptions options;
    options.link_path = args.required("--link");
    const double rate_hz = args.double_value("--rate", 100.0);
    const std::string stream = args.value("--stream", "");
    const auto garbage = static_cast<std::size_t>(args.unsigned_value("--garbage", 0));
    options.garbage_before_answers = garbage;
    options.garbage_between_messages = garbage;
    options.answers = !args.flag("--silent");
    args.reject_unknown();
    if (rate_hz <= 0) throw std::runtime_error("--rate must be positive");

    Mti3Emulator emu(options);
    if (!stream.empty()) {
      std::ifstream in(stream, std::ios::binary);
      if (!in) throw std::runtime_error("cannot read " + stream);
      emu.set_stream({std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()});
    }
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::printf("MTi-3 emulator: %s -> %s\n", options.link_path.c_str(), emu.slave_path().c_str());
    std::fflush(stdout);
    // Pulses on an absolute schedule, so the rate never drifts with scheduling delays.
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
    auto next = Clock::now();
    auto last_state = emu.state();
    while (g_stop == 0) {
      next += period;
      std::this_thread::sleep_until(next);
      emu.pulse();
      const auto s = emu.state();
      if (s != last_state) {
        std::printf("state: %s\n", state_name(s));
        std::fflush(stdout);
        last_state = s;
      }
      if (!stream.empty() && emu.stream_messages_left() == 0) {
        std::printf("stream sent: %llu messages\n", static_cast<unsigned long long>(emu.messages_sent()));
        break;
      }
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "armap-mti3-emulator: %s\n", e.what());
    return 2;
  }
}
