// A data reader of one armap.idl message type, taking samples into Sample<T>s the caller owns.
//
// No loans: Cyclone deserialises straight into zeroed Sample<T>s handed to dds_take, so the
// strings and sequences of a taken sample are the caller's (freed by Sample) and there is no
// loan to return and no second copy. A read condition (any sample present) is what wait sets
// attach: it stays triggered while samples remain, unlike data-available, which a take clears
// even when it left some behind.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "armap/daemon/dds/dds_error.hpp"
#include "armap/daemon/dds/entity.hpp"
#include "armap/daemon/dds/matching.hpp"
#include "armap/daemon/dds/qos.hpp"
#include "armap/daemon/dds/sample.hpp"
#include "armap/daemon/dds/topic.hpp"

namespace armap::daemon::dds {

template <Message T>
class Reader {
 public:
  Reader(const Topic<T>& topic, const Qos& qos)
      : topic_(topic),
        entity_(check(dds_create_reader(topic.participant(), topic.handle(), qos.get(), nullptr), "dds_create_reader",
                      topic.name())),
        any_sample_(check(dds_create_readcondition(entity_.handle(), DDS_ANY_STATE), "dds_create_readcondition",
                          topic.name())) {}

  // Takes up to `max` samples and appends the ones with data to `out` (a sample without data only
  // tells of an instance's end: taken, not returned). Returns how many were appended.
  std::size_t take(std::vector<Sample<T>>& out, std::size_t max = 16) {
    if (max == 0) return 0;
    std::vector<Sample<T>> slots(max);
    std::vector<void*> buffers(max);
    std::vector<dds_sample_info_t> infos(max);
    for (std::size_t i = 0; i < max; ++i) buffers[i] = &slots[i].get();
    const dds_return_t n = check(
        dds_take(entity_.handle(), buffers.data(), infos.data(), max, static_cast<std::uint32_t>(max)), "dds_take",
        topic_.name());
    std::size_t appended = 0;
    for (dds_return_t i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (!infos[k].valid_data) continue;
      out.push_back(std::move(slots[k]));
      ++appended;
    }
    return appended;
  }

  // Waits until a sample is there to take, at most `timeout`; true when one is.
  bool wait_for_data(std::chrono::nanoseconds timeout) {
    if (waitset_.handle() == 0) {
      waitset_ = Entity(check(dds_create_waitset(topic_.participant()), "dds_create_waitset", topic_.name()));
      check(dds_waitset_attach(waitset_.handle(), any_sample_.handle(), 0), "dds_waitset_attach", topic_.name());
    }
    return check(dds_waitset_wait(waitset_.handle(), nullptr, 0, timeout.count()), "dds_waitset_wait",
                 topic_.name()) > 0;
  }

  std::uint32_t matched_writers() const { return matched_count(entity_.handle(), false, topic_.name().c_str()); }
  bool wait_for_writers(std::uint32_t count, std::chrono::nanoseconds timeout) const {
    return wait_for_matched(entity_.handle(), false, count, timeout, topic_.name().c_str());
  }

  // The read condition, for WaitSet::attach.
  dds_entity_t condition() const { return any_sample_.handle(); }
  const Topic<T>& topic() const { return topic_; }

 private:
  Topic<T> topic_;  // first: outlives the reader
  Entity entity_;
  Entity any_sample_;
  Entity waitset_;  // made on the first wait_for_data
};

}  // namespace armap::daemon::dds
