// Puts items (lidar datagrams, CAN frames) back in host-time order before they go into the bundle.
//
// The receive thread reads the lidars' sockets in turns (recvmmsg per socket), so a run of one
// lidar's datagrams can reach the ring after later ones of the other lidar; the time-server
// thread logs a frame it sends at the send and a frame received just before at its read, later.
// Readers and `armap-bundle check` want lidar.pcap and can.log in time order (capture-bundle.md:
// one clock for all streams). Items are held until they are `window_ns` older than the newest one
// seen, then released oldest first. Storage is allocated once; a full window releases its oldest
// early. Item: anything with a `HostNs host_ns`.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "armap/daemon/stage_items.hpp"

namespace armap::daemon {

template <class Item>
class ReceiveOrderWindow {
 public:
  // 50 ms: one poll turn of a reading thread is microseconds, a preempted one a few ms; 75
  // datagrams of both lidars (held datagrams cost 1.5 KB each), a dozen CAN frames.
  explicit ReceiveOrderWindow(HostNs window_ns = 50'000'000, std::size_t capacity = 1024)
      : window_ns_(window_ns), items_(capacity), order_(capacity) {
    order_.clear();
    for (std::size_t i = capacity; i-- > 0;) free_.push_back(i);
  }

  // Copies the item in; calls release(item) for every item now old enough (oldest first).
  template <class Release>
  void add(const Item& item, Release&& release) {
    if (free_.empty()) release_oldest(release);
    const std::size_t slot = free_.back();
    free_.pop_back();
    items_[slot] = item;
    // Nearly always in order already: insert from the back.
    auto it = order_.end();
    while (it != order_.begin() && items_[*(it - 1)].host_ns > item.host_ns) --it;
    order_.insert(it, slot);
    newest_ns_ = std::max(newest_ns_, item.host_ns);
    while (!order_.empty() && items_[order_.front()].host_ns + window_ns_ < newest_ns_) release_oldest(release);
  }
  // Everything held, oldest first (the session ends).
  template <class Release>
  void flush(Release&& release) {
    while (!order_.empty()) release_oldest(release);
  }
  std::size_t held() const { return order_.size(); }

 private:
  template <class Release>
  void release_oldest(Release& release) {
    const std::size_t slot = order_.front();
    order_.erase(order_.begin());
    release(items_[slot]);
    free_.push_back(slot);
  }

  HostNs window_ns_;
  std::vector<Item> items_;
  std::vector<std::size_t> order_;  // slots by host time
  std::vector<std::size_t> free_;
  HostNs newest_ns_ = 0;
};

}  // namespace armap::daemon
