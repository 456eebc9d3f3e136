// armap-mti3-emulator: an MTi-3 on a pseudo-terminal, reachable through a symlink like udev's
// /dev/armap-imu, for bench runs of the daemon without the device.
//   armap-mti3-emulator --link PATH [--rate HZ] [--stream FILE] [--garbage N] [--silent]
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <thread>

#include "armap/xsens/emulator/mti3_emulator.hpp"
#include "armap/tools/number_options.hpp"
#include "armap/tools/tool_cli.hpp"

namespace {

namespace tools = armap::tools;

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
  tools::ToolCli cli("armap-mti3-emulator",
                     "An MTi-3 on a pseudo-terminal (for tests and replay). Runs until SIGINT/SIGTERM; prints the "
                     "device state when it changes.");
  CLI::App& app = cli.app();
  Mti3EmulatorOptions options;
  double rate_hz = 100.0;
  std::string stream;
  std::size_t garbage = 0;
  bool silent = false;
  app.add_option("--link", options.link_path, "symlink to create for the pty slave (open this as the IMU device)")
      ->required();
  tools::add_real_option(app, "--rate", rate_hz, "SYNC_IN pulse rate in measurement state, Hz",
                         {0.1, 1000.0, false, false, "the rig pulses at 100 Hz (rig.md); this covers any bench run"});
  app.add_option("--stream", stream,
                 "send this recorded Xbus byte stream (imu.xbus), one message per pulse, instead of generated samples");
  tools::add_uint_option(app, "--garbage", garbage, "random bytes before every answer and every generated message",
                         {0, 65536, "64 KiB, over 5 s of the 115200-baud line, for every message"});
  app.add_flag("--silent", silent, "never answer (a dead device)");

  return cli.run(argc, argv, [&] {
    options.garbage_before_answers = garbage;
    options.garbage_between_messages = garbage;
    options.answers = !silent;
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
    return tools::ExitCode::kOk;
  });
}
