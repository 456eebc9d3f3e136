#include "armap/replay/fault_spec.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <optional>
#include <fstream>
#include <sstream>

namespace armap::replay {

namespace {

struct NumberArg {
  const char* key;
  double fallback, min, max;
  const char* meaning;
};

struct KindInfo {
  FaultKind kind;
  const char* name;
  const char* device;
  double default_for;  // < 0: a one-shot kind (no `for`)
  std::vector<NumberArg> numbers;
  const char* summary;
};

// Defaults are what a field fault looks like at the rig's rates (750 datagrams/s per lidar,
// 100 IMU messages/s, 1 PPS and 100 pulse frames/s): a loss burst of 10 datagrams is 13 ms.
const std::array<KindInfo, kFaultKindCount>& kinds() {
  static const std::array<KindInfo, kFaultKindCount> table{{
      {FaultKind::kLidarLoss, "lidar_loss", "lidar", 2,
       {{"burst", 10, 1, 1e6, "datagrams dropped in a row"}, {"gap", 40, 0, 1e6, "datagrams sent between bursts"}},
       "bursts of lost datagrams"},
      {FaultKind::kLidarReorder, "lidar_reorder", "lidar", 2, {}, "each pair of a socket's datagrams swapped"},
      {FaultKind::kLidarDuplicate, "lidar_duplicate", "lidar", 2, {{"every", 5, 1, 1e6, "every n-th datagram twice"}},
       "datagrams arriving twice"},
      {FaultKind::kLidarCorrupt, "lidar_corrupt", "lidar", 2, {{"every", 10, 1, 1e6, "every n-th datagram damaged"}},
       "damaged datagrams, how=magic|tail|random (default magic)"},
      {FaultKind::kLidarForeign, "lidar_foreign", "lidar", 2, {{"rate", 100, 1, 10000, "datagrams per second"}},
       "datagrams to the lidar ports from another device, from=IPV4 (default 127.0.0.77)"},
      {FaultKind::kLidarSilent, "lidar_silent", "lidar", 10, {}, "the lidar sends nothing"},
      {FaultKind::kLidarClockStep, "lidar_clock_step", "lidar", 3, {{"step", 1, -86400, 86400, "seconds added"}},
       "the lidar's header clock off by `step` s"},
      {FaultKind::kLidarUnsynced, "lidar_unsynced", "lidar", 3, {},
       "the lidar free-runs (header year 2017, DIFOP not synced), then syncs"},
      {FaultKind::kImuGarbage, "imu_garbage", "imu", -1, {{"bytes", 64, 1, 65536, "random bytes"}},
       "line noise on the IMU's serial line"},
      {FaultKind::kImuBadChecksum, "imu_bad_checksum", "imu", -1, {{"count", 1, 1, 1e6, "messages"}},
       "IMU messages with a wrong checksum"},
      {FaultKind::kImuUnplug, "imu_unplug", "imu", 2, {}, "the IMU's cable out, then in again"},
      {FaultKind::kImuMute, "imu_mute", "imu", 2, {}, "the IMU stops answering"},
      {FaultKind::kImuReboot, "imu_reboot", "imu", -1, {}, "the IMU reboots (WakeUp mid-stream)"},
      {FaultKind::kPpsLoss, "pps_loss", "time_server", -1, {{"count", 1, 1, 1e6, "frames"}}, "lost TS_PPS frames"},
      {FaultKind::kPulseLoss, "pulse_loss", "time_server", -1, {{"count", 10, 1, 1e6, "frames"}},
       "lost TS_IMU_PULSE frames"},
      {FaultKind::kPpsStop, "pps_stop", "time_server", 5, {}, "no TS_PPS (holdover)"},
      {FaultKind::kCanGone, "can_gone", "time_server", 3, {}, "the CAN transport gone, then back"},
      {FaultKind::kLensFail, "lens_fail", "camera", -1, {{"lens", 0, 0, 7, "lens index"}},
       "the next capture's lens gives no image"},
      {FaultKind::kCaptureTimeout, "capture_timeout", "camera", -1, {}, "the next capture's images never come"},
      {FaultKind::kNoFired, "no_fired", "camera", -1, {}, "the next trigger gets no TS_CAM_FIRED"},
  }};
  return table;
}

const KindInfo& info(FaultKind k) { return kinds()[static_cast<std::size_t>(k)]; }

const KindInfo* find_kind(std::string_view name) {
  for (const KindInfo& k : kinds()) {
    if (name == k.name) return &k;
  }
  return nullptr;
}

std::string kind_names() {
  std::string out;
  for (const KindInfo& k : kinds()) out += (out.empty() ? "" : ", ") + std::string(k.name);
  return out;
}

[[noreturn]] void fail(std::string_view text, const std::string& why) {
  throw FaultSpecError("fault `" + std::string(text) + "`: " + why);
}

std::optional<double> to_number(std::string_view s) {
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string trimmed(std::string_view s) {
  std::string out;
  for (const char c : s) {
    if (c != ' ' && c != '\t' && c != '\r') out += c;
  }
  return out;
}

std::string allowed_keys(const KindInfo& k) {
  std::string out = has_duration(k.kind) ? "for" : "";
  for (const NumberArg& a : k.numbers) out += (out.empty() ? "" : ", ") + std::string(a.key);
  if (k.device == std::string_view("lidar")) out += (out.empty() ? "" : ", ") + std::string("lidar");
  if (k.kind == FaultKind::kLidarCorrupt) out += ", how";
  if (k.kind == FaultKind::kLidarForeign) out += ", from";
  return out.empty() ? "none" : out;
}

}  // namespace

const char* to_string(FaultKind kind) { return info(kind).name; }
const char* device_of(FaultKind kind) { return info(kind).device; }
bool has_duration(FaultKind kind) { return info(kind).default_for >= 0; }

double Fault::number(const std::string& key) const { return numbers.at(key); }

Fault parse_fault(std::string_view raw) {
  const std::string text = trimmed(raw);
  const std::size_t at = text.find('@');
  if (at == std::string::npos) fail(text, "expected KIND@TIME[:KEY=VALUE,...], e.g. lidar_silent@5:for=10");
  const std::string name = text.substr(0, at);
  const KindInfo* k = find_kind(name);
  if (k == nullptr) fail(text, "unknown kind `" + name + "`; kinds: " + kind_names());
  const std::size_t colon = text.find(':', at);
  const std::string when = text.substr(at + 1, colon == std::string::npos ? std::string::npos : colon - at - 1);
  const std::optional<double> t = to_number(when);
  if (!t || *t < 0) fail(text, "TIME `" + when + "` is not a number of seconds >= 0");

  Fault f;
  f.kind = k->kind;
  f.at_s = *t;
  f.for_s = std::max(0.0, k->default_for);
  f.text = text;
  for (const NumberArg& a : k->numbers) f.numbers[a.key] = a.fallback;
  if (f.kind == FaultKind::kLidarCorrupt) f.how = "magic";
  if (f.kind == FaultKind::kLidarForeign) f.from = "127.0.0.77";
  if (colon == std::string::npos) return f;

  std::stringstream args(text.substr(colon + 1));
  std::string arg;
  while (std::getline(args, arg, ',')) {
    const std::size_t eq = arg.find('=');
    if (eq == std::string::npos || eq == 0) fail(text, "argument `" + arg + "` is not KEY=VALUE");
    const std::string key = arg.substr(0, eq), value = arg.substr(eq + 1);
    const auto number = [&](double min, double max) {
      const std::optional<double> v = to_number(value);
      if (!v || *v < min || *v > max) {
        std::ostringstream range;
        range << "`" << key << "` must be a number in [" << min << ", " << max << "], not `" << value << "`";
        fail(text, range.str());
      }
      return *v;
    };
    if (key == "for" && has_duration(f.kind)) {
      f.for_s = number(0.001, 86400);
      continue;
    }
    if (key == "lidar" && k->device == std::string_view("lidar")) {
      if (value.empty()) fail(text, "`lidar` needs a lidar id of the rig");
      f.lidar = value;
      continue;
    }
    if (key == "how" && f.kind == FaultKind::kLidarCorrupt) {
      if (value != "magic" && value != "tail" && value != "random") {
        fail(text, "`how` must be magic, tail or random, not `" + value + "`");
      }
      f.how = value;
      continue;
    }
    if (key == "from" && f.kind == FaultKind::kLidarForeign) {
      in_addr a{};
      if (::inet_pton(AF_INET, value.c_str(), &a) != 1) fail(text, "`from` must be an IPv4 address, not `" + value + "`");
      f.from = value;
      continue;
    }
    const auto arg_info = std::find_if(k->numbers.begin(), k->numbers.end(),
                                       [&](const NumberArg& n) { return key == n.key; });
    if (arg_info == k->numbers.end()) fail(text, "`" + key + "` is no argument of " + name + " (it takes: " + allowed_keys(*k) + ")");
    const double v = number(arg_info->min, arg_info->max);
    f.numbers[key] = v;
  }
  return f;
}

std::vector<Fault> load_fault_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FaultSpecError(path + ": cannot read the fault file: " + std::strerror(errno));
  std::vector<Fault> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    if (trimmed(line).empty()) continue;
    try {
      out.push_back(parse_fault(line));
    } catch (const FaultSpecError& e) {
      throw FaultSpecError(path + ":" + std::to_string(number) + ": " + e.what());
    }
  }
  return out;
}

void sort_faults(std::vector<Fault>& faults) {
  std::stable_sort(faults.begin(), faults.end(), [](const Fault& a, const Fault& b) {
    return a.at_s != b.at_s ? a.at_s < b.at_s : a.kind < b.kind;
  });
}

std::string fault_kinds_help() {
  std::ostringstream out;
  for (const KindInfo& k : kinds()) {
    out << "  " << k.name << "@T";
    if (k.default_for >= 0) out << " for=" << k.default_for;
    for (const NumberArg& a : k.numbers) out << " " << a.key << "=" << a.fallback;
    out << ": " << k.summary << "\n";
  }
  return out.str();
}

}  // namespace armap::replay
