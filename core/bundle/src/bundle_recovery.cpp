#include "armap/bundle/bundle_recovery.hpp"

#include <filesystem>
#include <stdexcept>

#include "armap/bundle/bundle_layout.hpp"

namespace armap::bundle {

namespace fs = std::filesystem;

RecoveryResult recover_bundle(const std::string& dir, const BundleOpenOptions& options) {
  const fs::path root(dir);
  if (!fs::exists(root / kManifest)) {
    throw std::runtime_error(dir + ": no manifest.json; a bundle without one cannot say what it was recorded with");
  }
  Manifest manifest = read_manifest((root / kManifest).string());
  if (manifest.closing_state == ClosingState::kClean) {
    throw std::runtime_error(dir + ": closed cleanly, nothing to recover");
  }
  BundleReader reader(dir, options);
  BundleRecord record;
  bool any = false;
  HostNs first = 0, last = 0;
  while (reader.next(record)) {
    // IMU records carry their pulse's time, so only the timestamped streams bound the span.
    if (record.kind == StreamKind::kImu) continue;
    if (!any || record.host_ns < first) first = record.host_ns;
    if (!any || record.host_ns > last) last = record.host_ns;
    any = true;
  }
  RecoveryResult result;
  result.tails = reader.tails();
  for (const StreamTail& tail : result.tails) {
    std::error_code ec;
    const auto size = fs::file_size(root / tail.file, ec);
    if (ec) continue;  // a stream that never got created (camera folder absent) stays unlisted
    manifest.files[tail.file] = {static_cast<std::uint64_t>(size), tail.records};
  }
  if (any) {
    manifest.start_host_ns = first;
    manifest.end_host_ns = last;
  }
  manifest.closing_state = ClosingState::kRecovered;
  write_manifest((root / kManifest).string(), manifest);
  result.manifest = manifest;
  return result;
}

}  // namespace armap::bundle
