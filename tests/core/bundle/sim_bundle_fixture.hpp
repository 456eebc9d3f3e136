// Simulated bundles (sim/scan, the library behind armap-sim) for the tests that break them on
// purpose: one clean bundle per binary, copied for each hostile variant.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/bundle/manifest.hpp"
#include "armap/sim/scan_simulation.hpp"
#include "armap/test/file_bytes.hpp"
#include "armap/test/scratch_dir.hpp"

namespace armap::bundle::test {

namespace fs = std::filesystem;

inline const armap::test::ScratchDir& scratch() {
  static const armap::test::ScratchDir dir("armap_bundle_hostile");
  return dir;
}

// A 10 s office bundle (seed 7: two captures), simulated once per binary.
inline const std::string& clean_bundle() {
  static const std::string dir = [] {
    sim::ScanSimulationOptions o;
    o.scene = "office";
    o.seed = 7;
    o.duration_s = 10.0;
    o.out_dir = scratch().path("clean");
    o.write_map = false;
    sim::run_scan_simulation(o);
    return o.out_dir;
  }();
  return dir;
}

// A fresh copy of the clean bundle named `name`.
inline fs::path copy_of_clean(const std::string& name) {
  const fs::path to = scratch().root() / name;
  fs::remove_all(to);
  fs::copy(clean_bundle(), to, fs::copy_options::recursive);
  return to;
}

inline void append_bytes(const fs::path& file, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::app);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot append to " + file.string());
}

// The manifest a power loss leaves: the recorder's last sync, state "recording".
inline void mark_recording(const fs::path& dir) {
  Manifest m = read_manifest((dir / kManifest).string());
  m.closing_state = ClosingState::kRecording;
  write_manifest((dir / kManifest).string(), m);
}

// The manifest's byte counts made true again after a test edited a file on purpose (as if the
// writer had written it so).
inline void refresh_manifest_sizes(const fs::path& dir) {
  Manifest m = read_manifest((dir / kManifest).string());
  for (auto& [name, stats] : m.files) stats.bytes = fs::file_size(dir / name);
  write_manifest((dir / kManifest).string(), m);
}

// Seeded bytes that are no record of any of the bundle's formats (the generator is fixed, so the
// same bytes on every machine).
inline std::vector<std::uint8_t> garbage(std::size_t n, std::uint64_t seed) {
  std::vector<std::uint8_t> out(n);
  std::uint64_t x = seed * 0x9E3779B97F4A7C15ULL + 1;
  for (auto& b : out) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    b = static_cast<std::uint8_t>(x >> 24);
  }
  return out;
}

}  // namespace armap::bundle::test
