// Validates a capture bundle against ../shared/spec/capture-bundle.md and rig.md: every stream
// in its format, every datagram and frame from the devices and addresses the rig names, host
// times in order, counts matching the manifest, ground truth (if any) readable and consistent,
// camera images that are JPEG/PNG files inside the bundle. Tails a reader drops are warnings in a
// recovered or open bundle and errors in one closed cleanly; counters that repeat or step back are
// named as such (a CAN pulse or IMU counter: error; an MSOP counter over UDP: warning).
// `armap-bundle check` prints the report and exits non-zero on any error.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace armap::bundle {

class CheckReport {
 public:
  // Repeated findings of one kind are counted; only the first few are spelled out.
  void error(const std::string& kind, const std::string& message);
  void warning(const std::string& kind, const std::string& message);
  void figure(const std::string& name, const std::string& value);

  bool ok() const { return error_count_ == 0; }
  std::uint64_t error_count() const { return error_count_; }
  std::uint64_t warning_count() const { return warning_count_; }
  const std::vector<std::string>& errors() const { return errors_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  const std::vector<std::pair<std::string, std::string>>& figures() const { return figures_; }
  // Errors that were counted beyond those spelled out, by kind.
  std::map<std::string, std::uint64_t> suppressed() const;

 private:
  static constexpr int kSpelledOutPerKind = 5;
  std::vector<std::string> errors_, warnings_;
  std::vector<std::pair<std::string, std::string>> figures_;
  std::map<std::string, std::uint64_t> per_kind_;
  std::uint64_t error_count_ = 0, warning_count_ = 0;
};

struct CheckOptions {
  std::string rig_path;     // instead of the manifest's rig; a missing or foreign manifest is then a warning
  bool allow_open = false;  // accept a bundle whose manifest still says "recording"
};

CheckReport check_bundle(const std::string& dir, const CheckOptions& options = {});

}  // namespace armap::bundle
