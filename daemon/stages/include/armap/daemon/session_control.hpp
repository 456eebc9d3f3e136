// Start and stop requests for the recorder, from the DDS thread (the pad) and the supervisor
// (--record, SIGTERM), and the recorder's answers. Not a hot path: a mutex, looked at by the
// recorder only when `pending()` says something waits.
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>

namespace armap::daemon {

struct SessionRequest {
  enum class Kind : std::uint8_t { kStart, kStop } kind = Kind::kStart;
  std::uint64_t request_id = 0;  // 0: from the supervisor, nobody to answer
  std::string name;              // kStart: a folder name under bundle_root ("" = the start time)
  std::string dir;               // kStart: an explicit bundle folder (--record), overrides name
};

struct SessionAnswer {
  std::uint64_t request_id = 0;
  SessionRequest::Kind kind = SessionRequest::Kind::kStart;
  bool ok = false;
  std::string reason;      // why not, or what happened ("closed clean: 12.3 s, 45 MB")
  std::string bundle_dir;  // the session's folder
};

class SessionControl {
 public:
  void request(SessionRequest r) {
    std::lock_guard<std::mutex> lock(mutex_);
    requests_.push_back(std::move(r));
    pending_.store(true, std::memory_order_release);
  }
  bool pending() const { return pending_.load(std::memory_order_acquire); }
  std::optional<SessionRequest> take_request() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (requests_.empty()) return std::nullopt;
    SessionRequest r = std::move(requests_.front());
    requests_.pop_front();
    pending_.store(!requests_.empty(), std::memory_order_release);
    return r;
  }
  void answer(SessionAnswer a) {
    std::lock_guard<std::mutex> lock(mutex_);
    answers_.push_back(std::move(a));
  }
  std::optional<SessionAnswer> take_answer() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (answers_.empty()) return std::nullopt;
    SessionAnswer a = std::move(answers_.front());
    answers_.pop_front();
    return a;
  }

 private:
  std::mutex mutex_;
  std::deque<SessionRequest> requests_;
  std::deque<SessionAnswer> answers_;
  std::atomic<bool> pending_{false};
};

}  // namespace armap::daemon
