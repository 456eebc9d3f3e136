// Simulated bundles for the tests that break them on purpose (link armap_sim_scan): the office
// scene through sim/scan, the library armap-sim runs, and copies to damage.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "armap/sim/scan/scan_simulation.hpp"

namespace armap::test {

// The options of `duration_s` of the office scene (no ground-truth map, no lens images: these
// bundles are for the streams) into `out_dir`.
inline sim::ScanSimulationOptions office_options(const std::string& out_dir, std::uint64_t seed, double duration_s) {
  sim::ScanSimulationOptions o;
  o.scene = "office";
  o.seed = seed;
  o.duration_s = duration_s;
  o.out_dir = out_dir;
  o.write_map = false;
  o.write_images = false;
  return o;
}

// Simulates office_options(...); returns out_dir.
inline std::string simulate_office(const std::string& out_dir, std::uint64_t seed, double duration_s) {
  sim::run_scan_simulation(office_options(out_dir, seed, duration_s));
  return out_dir;
}

// A fresh copy of the bundle `from` at `to` (replacing what was there).
inline std::filesystem::path copy_bundle(const std::string& from, const std::filesystem::path& to) {
  std::filesystem::remove_all(to);
  std::filesystem::copy(from, to, std::filesystem::copy_options::recursive);
  return to;
}

inline void append_bytes(const std::filesystem::path& file, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::app);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot append to " + file.string());
}

}  // namespace armap::test
