// SetOutputConfiguration (0xC0) payload: up to 32 entries of `DataID u16 BE | rate u16 BE (Hz)`,
// rate 0xFFFF = in every message (sensors.md §2.4, MTi manual §5.3.3). The device answers 0xC1
// with the configuration it applied; an empty 0xC0 payload asks for the current one.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace armap::xsens {

inline constexpr std::size_t kMaxOutputEntries = 32;
inline constexpr std::uint16_t kRateEveryMessage = 0xFFFF;

struct OutputEntry {
  std::uint16_t data_id = 0;
  std::uint16_t rate_hz = 0;  // kRateEveryMessage = every message
  bool operator==(const OutputEntry&) const = default;
};

// Fixed capacity so the session and the emulator keep it without allocating.
struct OutputConfiguration {
  std::array<OutputEntry, kMaxOutputEntries> entries{};
  std::size_t count = 0;
  std::span<const OutputEntry> view() const { return {entries.data(), count}; }
  bool operator==(const OutputConfiguration& o) const;
};

enum class OutputConfigStatus : std::uint8_t { kOk, kNotMultipleOf4, kTooManyEntries };

struct OutputConfigResult {
  OutputConfigStatus status = OutputConfigStatus::kOk;
  std::size_t size = 0;  // payload bytes seen
  bool ok() const { return status == OutputConfigStatus::kOk; }
};

OutputConfigResult parse_output_configuration(std::span<const std::uint8_t> payload, OutputConfiguration& out);
// Appends the payload bytes (4 per entry) to `out`; returns the bytes written.
std::size_t encode_output_configuration(const OutputConfiguration& config, std::span<std::uint8_t> out);
std::string describe(const OutputConfigResult& r);

}  // namespace armap::xsens
