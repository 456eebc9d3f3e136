// A generated C message that owns its heap parts. idlc's structs hold sequences (and unbounded
// strings) as malloc'ed buffers, freed by nobody unless someone calls T_free(DDS_FREE_CONTENTS);
// Sample<T> is that someone. It starts zeroed (empty sequences, empty strings, enums at their
// first value) and frees what it holds when it goes; moving it moves the buffers.
#pragma once

#include "armap/daemon/dds/message_type.hpp"

namespace armap::daemon::dds {

template <Message T>
class Sample {
 public:
  Sample() : value_{} {}
  ~Sample() { release(); }

  Sample(Sample&& other) noexcept : value_(other.value_) { other.value_ = T{}; }
  Sample& operator=(Sample&& other) noexcept {
    if (this != &other) {
      release();
      value_ = other.value_;
      other.value_ = T{};
    }
    return *this;
  }
  // A copy would share the buffers and free them twice.
  Sample(const Sample&) = delete;
  Sample& operator=(const Sample&) = delete;

  T& get() { return value_; }
  const T& get() const { return value_; }
  T* operator->() { return &value_; }
  const T* operator->() const { return &value_; }
  T& operator*() { return value_; }
  const T& operator*() const { return value_; }

 private:
  void release() noexcept { dds_sample_free(&value_, MessageType<T>::descriptor(), DDS_FREE_CONTENTS); }

  T value_;
};

}  // namespace armap::daemon::dds
