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
#include "armap/test/file_bytes.hpp"
#include "armap/test/scratch_dir.hpp"
#include "armap/test/sim_bundle.hpp"

namespace armap::bundle::test {

namespace fs = std::filesystem;

inline const armap::test::ScratchDir& scratch() {
  static const armap::test::ScratchDir dir("armap_bundle_hostile");
  return dir;
}

// A 10 s office bundle (seed 7: two captures), simulated once per binary.
inline const std::string& clean_bundle() {
  static const std::string dir = armap::test::simulate_office(scratch().path("clean"), 7, 10.0);
  return dir;
}

// A fresh copy of the clean bundle named `name`.
inline fs::path copy_of_clean(const std::string& name) {
  return armap::test::copy_bundle(clean_bundle(), scratch().root() / name);
}

using armap::test::append_bytes;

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
