#include "armap/bundle_input/pulse_tst_table.hpp"

#include <algorithm>
#include <stdexcept>

namespace armap::bundle_input {

PulseTstTable::PulseTstTable(int pulse_hz, std::size_t keep)
    : period_us_(pulse_hz > 0 ? kUsPerSecond / pulse_hz : 0), keep_(std::max<std::size_t>(keep, 1)) {
  if (pulse_hz <= 0 || pulse_hz > 1'000'000) throw std::invalid_argument("PulseTstTable: pulse rate must be 1..1e6 Hz");
}

void PulseTstTable::add(std::uint64_t seq, TstUs tst_us) {
  // A sequence that goes back is a restart of the time server: the old entries no longer apply.
  if (!entries_.empty() && seq <= entries_.back().seq) entries_.clear();
  entries_.push_back({seq, tst_us});
  if (entries_.size() > keep_) entries_.pop_front();
}

std::optional<PulseTstTable::Lookup> PulseTstTable::tst_of(std::uint64_t seq) const {
  if (entries_.empty()) return std::nullopt;
  const auto it = std::lower_bound(entries_.begin(), entries_.end(), seq,
                                   [](const Entry& e, std::uint64_t s) { return e.seq < s; });
  if (it != entries_.end() && it->seq == seq) return Lookup{it->tst_us, true};
  // Nearest dated neighbour: the one before, else the one after.
  const Entry& ref = it == entries_.begin() ? *it : *(it - 1);
  const auto periods = static_cast<std::int64_t>(seq) - static_cast<std::int64_t>(ref.seq);
  return Lookup{ref.tst_us + periods * period_us_, false};
}

}  // namespace armap::bundle_input
