// manifest.json: what a bundle holds and how its recording ended.
//
// Readers ignore fields they do not know (capture-bundle.md "Rules"), so `extra` keeps whatever
// else a producer wrote (the simulator's scene and seed, say) without this struct knowing it.
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "armap/types/time.hpp"

namespace armap::bundle {

class ManifestError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class ClosingState : std::uint8_t {
  kRecording,  // the writer has not closed the bundle (yet, or it was cut off)
  kClean,      // closed by its writer
  kRecovered,  // cut off, then repaired by `armap-bundle recover`
};

const char* to_string(ClosingState state);

struct FileStats {
  std::uint64_t bytes = 0;
  std::uint64_t records = 0;
};

struct Manifest {
  int format_version = 0;
  std::string software_version;  // "armap-sim 0.1.0", "armapd 0.1.0"
  std::string rig_yaml;          // the rig file used, copied in full
  std::string rig_source;        // where it was read from
  HostNs start_host_ns = 0;      // host realtime of the first and last record
  HostNs end_host_ns = 0;
  std::map<std::string, FileStats> files;  // keyed by bundle-relative path
  ClosingState closing_state = ClosingState::kRecording;
  nlohmann::json extra = nlohmann::json::object();  // producer-specific fields, kept verbatim
};

nlohmann::json to_json(const Manifest& manifest);
// Throws ManifestError naming the key and what was expected.
Manifest manifest_from_json(const nlohmann::json& json);
Manifest read_manifest(const std::string& path);
// Writes path atomically: a temporary file beside it, fsync, rename, fsync of the folder, so a
// power cut leaves either the old or the new manifest and never half of one.
void write_manifest(const std::string& path, const Manifest& manifest);

}  // namespace armap::bundle
