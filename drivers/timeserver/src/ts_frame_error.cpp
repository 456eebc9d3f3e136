#include "armap/timeserver/ts_frame_error.hpp"

namespace armap::timeserver {

const char* to_string(TsFrameError error) {
  switch (error) {
    case TsFrameError::kNone:
      return "none";
    case TsFrameError::kErrorFrame:
      return "error-frame";
    case TsFrameError::kExtendedId:
      return "extended-id";
    case TsFrameError::kRemoteFrame:
      return "remote-frame";
    case TsFrameError::kUnknownId:
      return "unknown-id";
    case TsFrameError::kWrongDlc:
      return "wrong-dlc";
    case TsFrameError::kOffsetOutOfRange:
      return "offset-out-of-range";
    case TsFrameError::kReservedNotZero:
      return "reserved-not-zero";
    case TsFrameError::kTstOutOfRange:
      return "tst-out-of-range";
  }
  return "?";
}

std::uint64_t TsFrameErrorCounts::total() const {
  std::uint64_t sum = 0;
  for (std::size_t i = 1; i < counts_.size(); ++i) sum += counts_[i];
  return sum;
}

std::string TsFrameErrorCounts::summary() const {
  std::string out;
  for (std::size_t i = 1; i < counts_.size(); ++i) {
    if (counts_[i] == 0) continue;
    if (!out.empty()) out += ", ";
    out += to_string(static_cast<TsFrameError>(i));
    out += ' ';
    out += std::to_string(counts_[i]);
  }
  return out.empty() ? "none" : out;
}

}  // namespace armap::timeserver
