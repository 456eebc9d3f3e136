// MTData2 payload writer for the emulator: the values of an Mtdata2Values in the data ids (and so
// the number formats and frames) of an output configuration. The reverse of the parser; tests
// check the parser against real captures, not against this.
#pragma once

#include <cstdint>
#include <vector>

#include "armap/xsens/mtdata2_values.hpp"
#include "armap/xsens/output_configuration.hpp"

namespace armap::xsens::emulator {

// True when the data type is one the MTi-3 (an AHRS without GNSS) can output.
bool mti3_supports(std::uint16_t data_id);

// Replaces `payload` with one packet per configured entry. Entries the writer cannot encode
// (GNSS types) are left out; returns how many were.
std::size_t write_mtdata2(const OutputConfiguration& outputs, const Mtdata2Values& values,
                          std::vector<std::uint8_t>& payload);

}  // namespace armap::xsens::emulator
