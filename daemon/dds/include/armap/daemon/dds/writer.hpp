// A data writer of one armap.idl message type.
#pragma once

#include <chrono>
#include <cstdint>

#include "armap/daemon/dds/dds_error.hpp"
#include "armap/daemon/dds/entity.hpp"
#include "armap/daemon/dds/matching.hpp"
#include "armap/daemon/dds/qos.hpp"
#include "armap/daemon/dds/topic.hpp"

namespace armap::daemon::dds {

template <Message T>
class Writer {
 public:
  Writer(const Topic<T>& topic, const Qos& qos)
      : topic_(topic),
        entity_(check(dds_create_writer(topic.participant(), topic.handle(), qos.get(), nullptr), "dds_create_writer",
                      topic.name())) {}

  // Serialises and sends one sample (Cyclone copies it: the caller keeps ownership). Throws
  // DdsError: a sample beyond the IDL's bounds is BAD_PARAMETER, a full keep-all queue that did
  // not drain within the reliability's max_blocking_time is TIMEOUT.
  void write(const T& sample) { check(dds_write(entity_.handle(), &sample), "dds_write", topic_.name()); }

  std::uint32_t matched_readers() const { return matched_count(entity_.handle(), true, topic_.name().c_str()); }
  bool wait_for_readers(std::uint32_t count, std::chrono::nanoseconds timeout) const {
    return wait_for_matched(entity_.handle(), true, count, timeout, topic_.name().c_str());
  }

  const Topic<T>& topic() const { return topic_; }

 private:
  Topic<T> topic_;  // first: outlives the writer
  Entity entity_;
};

}  // namespace armap::daemon::dds
