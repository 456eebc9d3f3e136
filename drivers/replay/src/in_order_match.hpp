// Items sent, looked for in a recording in the same order. Each item sent is searched among the
// recorded items not matched yet, reading ahead at most kWindow of them: found, the recorded items
// before it are extra (recorded, never sent); not found, it is missing and the read-ahead stays
// for the next one. So one lost item costs one "missing", not every item after it.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <optional>

namespace armap::replay::detail {

template <typename Item>
class InOrderMatch {
 public:
  static constexpr std::size_t kWindow = 4096;  // a recorder reorders far less than this
  using Next = std::function<bool(Item&)>;      // the next recorded item; false at the end

  explicit InOrderMatch(Next next) : next_(std::move(next)) {}

  // Whether `sent` is in the recording after the previous match.
  bool find(const Item& sent) {
    for (std::size_t i = 0;; ++i) {
      if (i == ahead_.size()) {
        if (ahead_.size() == kWindow || !read_one()) return false;
      }
      if (ahead_[i] == sent) {
        extra_ += i;
        ahead_.erase(ahead_.begin(), ahead_.begin() + static_cast<std::ptrdiff_t>(i) + 1);
        return true;
      }
    }
  }
  // After the last find(): every recorded item left is extra.
  std::uint64_t finish() {
    while (read_one()) {
    }
    extra_ += ahead_.size();
    ahead_.clear();
    return extra_;
  }

 private:
  bool read_one() {
    Item item;
    if (ended_ || !next_(item)) {
      ended_ = true;
      return false;
    }
    ahead_.push_back(std::move(item));
    return true;
  }

  Next next_;
  std::deque<Item> ahead_;
  std::uint64_t extra_ = 0;
  bool ended_ = false;
};

}  // namespace armap::replay::detail
