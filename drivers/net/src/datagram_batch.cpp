#include <stdexcept>

#include "armap/net/datagram.hpp"

namespace armap::net {

DatagramBatch::DatagramBatch(std::size_t capacity, std::size_t slot_bytes)
    : slot_bytes_(slot_bytes), storage_(capacity * slot_bytes), slots_(capacity) {
  if (capacity == 0 || slot_bytes == 0)
    throw std::invalid_argument("DatagramBatch: capacity and slot_bytes must be > 0");
  if (slot_bytes > io::kMaxUdpPayload) {
    throw std::invalid_argument("DatagramBatch: slot_bytes above the largest UDP payload (65507)");
  }
  // A moved vector keeps its buffer, so these pointers survive moving the batch.
  for (std::size_t i = 0; i < capacity; ++i) slots_[i].data_ = storage_.data() + i * slot_bytes;
}

}  // namespace armap::net
