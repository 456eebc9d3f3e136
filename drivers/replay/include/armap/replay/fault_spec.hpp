// Faults a replay injects into the daemon it plays to (`armap-replay --fault KIND@TIME[:ARGS]`,
// `--faults FILE`): what the backpack meets in the field, at a time of the replay. Pure parsing
// and the table of kinds; fault_plan.hpp decides, record by record, what each one does.
//
//   KIND@TIME[:KEY=VALUE[,KEY=VALUE...]]
//
// TIME is seconds of the bundle's recorded time from its first record (the same at any --speed),
// `for=S` how long a fault lasts (kinds with a duration; default in the table), `lidar=ID` limits
// a lidar fault to one lidar of the rig (default: every lidar). A file holds one specification per
// line; `#` starts a comment; blank lines are skipped. Every error names the text (and the file's
// line) and what was expected.
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace armap::replay {

enum class FaultKind : std::uint8_t {
  // lidar datagrams
  kLidarLoss,       // bursts of `burst` datagrams dropped, `gap` sent between bursts
  kLidarReorder,    // each pair of datagrams of a socket sent in swapped order
  kLidarDuplicate,  // every `every`-th datagram sent twice
  kLidarCorrupt,    // every `every`-th datagram damaged: how=magic | tail | random (same length)
  kLidarForeign,    // `rate` datagrams/s to the lidar ports from `from` (an address of no lidar)
  kLidarSilent,     // nothing from the lidar
  kLidarClockStep,  // the MSOP/DIFOP header clock `step` s off the time server's
  kLidarUnsynced,   // the lidar free-runs (header in 2017, DIFOP "not synced"), then syncs
  // IMU on the serial line
  kImuGarbage,      // `bytes` random bytes on the line
  kImuBadChecksum,  // the next `count` messages with a wrong checksum byte
  kImuUnplug,       // the pty goes away, and a new one at the same link after `for`
  kImuMute,         // the IMU stops answering anything for `for`
  kImuReboot,       // a brown-out: WakeUp on the line, the device's power-up sequence
  // time server on CAN
  kPpsLoss,         // the next `count` TS_PPS frames lost
  kPulseLoss,       // the next `count` TS_IMU_PULSE frames lost (the electrical pulse still fires)
  kPpsStop,         // no TS_PPS for `for` (GNSS gone, the board on its oscillator)
  kCanGone,         // the CAN transport disappears for `for`, then comes back
  // camera (the next trigger at or after TIME)
  kLensFail,        // lens `lens` delivers no image
  kCaptureTimeout,  // TS_CAM_FIRED, but no image ever arrives
  kNoFired,         // the trigger is never answered
};

inline constexpr std::size_t kFaultKindCount = 20;

// "lidar_loss", ... (the spelling on the command line).
const char* to_string(FaultKind kind);
// Which device the fault hits: "lidar", "imu", "time_server", "camera".
const char* device_of(FaultKind kind);
// Whether the fault lasts (`for`) or happens once.
bool has_duration(FaultKind kind);

struct Fault {
  FaultKind kind = FaultKind::kLidarLoss;
  double at_s = 0;    // recorded seconds from the replay's first record
  double for_s = 0;   // 0 for one-shot kinds
  std::string lidar;  // lidar faults: one lidar's id, empty = every lidar
  std::map<std::string, double> numbers;  // every numeric argument, defaults filled in
  std::string how;    // lidar_corrupt: "magic", "tail" or "random"
  std::string from;   // lidar_foreign: the sender's IPv4 address
  std::string text;   // as written (normalised: no spaces)

  double end_s() const { return at_s + for_s; }
  double number(const std::string& key) const;  // throws std::out_of_range for a key the kind lacks
  bool active_at(double t_s) const { return t_s >= at_s && t_s < end_s(); }
};

class FaultSpecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One specification; throws FaultSpecError naming the text and what was expected.
Fault parse_fault(std::string_view text);
// A file of specifications; throws FaultSpecError "FILE:LINE: ..." (or naming the unreadable file).
std::vector<Fault> load_fault_file(const std::string& path);
// Faults sorted by time, the kind when times tie (a stable order for the plan and the report).
void sort_faults(std::vector<Fault>& faults);

// One line per kind with its arguments and defaults: the --help text of --fault.
std::string fault_kinds_help();

}  // namespace armap::replay
