#include "armap/daemon/dds/command_ledger.hpp"

#include <stdexcept>

namespace armap::daemon::dds {

CommandLedger::CommandLedger(std::size_t capacity) : capacity_(capacity) {
  if (capacity == 0) throw std::invalid_argument("CommandLedger: capacity 0 would act on every repeat");
}

CommandLedger::Seen CommandLedger::admit(std::uint64_t request_id) {
  if (answers_.contains(request_id)) return Seen::kAnswered;
  if (!in_progress_.insert(request_id).second) return Seen::kInProgress;
  return Seen::kNew;
}

void CommandLedger::record(const CommandResultData& result) {
  in_progress_.erase(result.request_id);
  const auto [it, inserted] = answers_.insert_or_assign(result.request_id, result);
  static_cast<void>(it);
  if (!inserted) return;  // a second answer to the same id replaces the first, same place in line
  order_.push_back(result.request_id);
  while (order_.size() > capacity_) {
    answers_.erase(order_.front());
    order_.pop_front();
  }
}

const CommandResultData* CommandLedger::answer_of(std::uint64_t request_id) const {
  const auto it = answers_.find(request_id);
  return it == answers_.end() ? nullptr : &it->second;
}

}  // namespace armap::daemon::dds
