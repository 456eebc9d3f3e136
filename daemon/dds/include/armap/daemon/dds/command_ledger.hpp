// What makes a repeated command harmless: the daemon remembers the request ids it has seen and
// the answers it gave. A pad repeats a request (the same request_id) when its answer does not
// come, e.g. because the daemon's result writer had not discovered the pad's reader yet when it
// answered; the daemon must then answer again without starting or capturing a second time.
//
// Pure bookkeeping, no DDS: DdsBridge consults it for every command it takes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <unordered_map>
#include <unordered_set>

#include "armap/daemon/dds/command.hpp"

namespace armap::daemon::dds {

class CommandLedger {
 public:
  // Remembers the answers to the last `capacity` requests (older ids would be acted on again: a
  // pad gives up on a request after its timeout, long before 256 others have passed).
  explicit CommandLedger(std::size_t capacity = 256);

  enum class Seen {
    kNew,         // first time: act on it (now recorded as in progress)
    kInProgress,  // taken before, not answered yet: its answer is on its way, drop the repeat
    kAnswered,    // answered before: send answer_of(id) again
  };
  Seen admit(std::uint64_t request_id);

  // Records the answer (also for an id never admitted); forgets the oldest beyond capacity.
  void record(const CommandResultData& result);
  // The answer given to request_id, or nullptr.
  const CommandResultData* answer_of(std::uint64_t request_id) const;

  std::size_t answered() const { return answers_.size(); }

 private:
  std::size_t capacity_;
  std::unordered_set<std::uint64_t> in_progress_;
  std::unordered_map<std::uint64_t, CommandResultData> answers_;
  std::deque<std::uint64_t> order_;  // answered ids, oldest first
};

}  // namespace armap::daemon::dds
