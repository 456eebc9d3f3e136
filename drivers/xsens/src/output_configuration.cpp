#include "armap/xsens/output_configuration.hpp"

#include <algorithm>

#include "armap/io/byte_order.hpp"

namespace armap::xsens {

bool OutputConfiguration::operator==(const OutputConfiguration& o) const {
  return count == o.count &&
         std::equal(entries.begin(), entries.begin() + static_cast<std::ptrdiff_t>(count), o.entries.begin());
}

OutputConfigResult parse_output_configuration(std::span<const std::uint8_t> payload, OutputConfiguration& out) {
  OutputConfigResult r;
  r.size = payload.size();
  out.count = 0;
  if (payload.size() % 4 != 0) {
    r.status = OutputConfigStatus::kNotMultipleOf4;
    return r;
  }
  if (payload.size() / 4 > kMaxOutputEntries) {
    r.status = OutputConfigStatus::kTooManyEntries;
    return r;
  }
  for (std::size_t i = 0; i < payload.size(); i += 4) {
    out.entries[out.count++] = {io::load_be16(payload.data() + i), io::load_be16(payload.data() + i + 2)};
  }
  return r;
}

std::size_t encode_output_configuration(const OutputConfiguration& config, std::span<std::uint8_t> out) {
  const std::size_t n = std::min(config.count, out.size() / 4);
  for (std::size_t i = 0; i < n; ++i) {
    io::store_be16(out.data() + 4 * i, config.entries[i].data_id);
    io::store_be16(out.data() + 4 * i + 2, config.entries[i].rate_hz);
  }
  return 4 * n;
}

std::string describe(const OutputConfigResult& r) {
  switch (r.status) {
    case OutputConfigStatus::kOk:
      return "ok";
    case OutputConfigStatus::kNotMultipleOf4:
      return "output configuration of " + std::to_string(r.size) + " bytes is not a whole number of 4-byte entries";
    case OutputConfigStatus::kTooManyEntries:
      return "output configuration of " + std::to_string(r.size / 4) + " entries exceeds the device maximum of 32";
  }
  return "?";
}

}  // namespace armap::xsens
