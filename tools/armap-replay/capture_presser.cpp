#include "capture_presser.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace armap::tools::replay_press {

namespace dds = daemon::dds;
using Clock = std::chrono::steady_clock;

std::size_t Press::lenses_ok() const {
  return static_cast<std::size_t>(
      std::count_if(result.lenses.begin(), result.lenses.end(), [](const dds::LensResult& l) { return l.ok; }));
}

bool Press::taken() const { return ok && !result.lenses.empty() && lenses_ok() == result.lenses.size(); }

std::optional<double> Press::tst_offset_ms() const {
  if (!ok || !recorded) return std::nullopt;
  return static_cast<double>(result.tst_us - static_cast<std::int64_t>(recorded->tst_us)) * 1e-3;
}

CapturePresser::CapturePresser(const config::RigConfig& daemon_rig, std::vector<CaptureEvent> recorded,
                               std::chrono::milliseconds press_timeout, const std::string& security)
    : client_(static_cast<std::uint32_t>(daemon_rig.daemon.dds_domain_id), daemon_rig.daemon.dds_interface,
              daemon_rig.rig_name, {dds::security_files_in(security), true}),
      recorded_(std::move(recorded)),
      press_timeout_(press_timeout),
      thread_([this] { run(); }) {}

CapturePresser::~CapturePresser() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void CapturePresser::capture_due(const replay::RecordedTrigger& trigger) {
  {
    const std::lock_guard lock(mutex_);
    queue_.push_back(trigger);
  }
  wake_.notify_one();
}

bool CapturePresser::busy() const {
  const std::lock_guard lock(mutex_);
  return pressing_ || !queue_.empty();
}

std::vector<Press> CapturePresser::presses() const {
  const std::lock_guard lock(mutex_);
  return done_;
}

// The bundle's captures in order: the first not yet matched whose id has the trigger's low byte
// (ids wrap on the wire; a capture the recorder lost is stepped over, not matched).
std::optional<CaptureEvent> CapturePresser::recorded_for(std::uint8_t low_id) {
  for (std::size_t i = next_recorded_; i < recorded_.size(); ++i) {
    if ((recorded_[i].capture_id & 0xFFU) == low_id) {
      next_recorded_ = i + 1;
      return recorded_[i];
    }
  }
  return std::nullopt;
}

void CapturePresser::run() {
  for (;;) {
    replay::RecordedTrigger trigger;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      trigger = queue_.front();
      queue_.pop_front();
      pressing_ = true;
    }
    Press press;
    press.trigger = trigger;
    press.recorded = recorded_for(trigger.capture_low_id);
    const auto start = Clock::now();
    try {
      const dds::CommandOutcome outcome = client_.request({0, dds::CommandKind::kCapture, {}}, press_timeout_);
      press.round_trip_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
      press.answered = outcome.status == dds::CommandOutcome::Status::kAnswered;
      if (press.answered) {
        press.ok = outcome.result->ok;
        press.reason = outcome.result->reason;
        press.result = outcome.result->capture;
      } else {
        press.reason = outcome.detail;
      }
    } catch (const std::exception& e) {
      press.reason = e.what();
    }
    const std::lock_guard lock(mutex_);
    done_.push_back(std::move(press));
    pressing_ = false;
  }
}

bool all_ok(const std::vector<Press>& presses) {
  return std::all_of(presses.begin(), presses.end(), [](const Press& p) { return p.taken(); });
}

void print_text(const std::vector<Press>& presses) {
  int ok = 0;
  double worst_offset = 0, worst_trip = 0;
  for (const Press& p : presses) {
    if (p.ok) ++ok;
    worst_trip = std::max(worst_trip, p.round_trip_ms);
    if (const auto off = p.tst_offset_ms()) worst_offset = std::max(worst_offset, std::abs(*off));
  }
  std::printf("presses    %zu capture presses at the recorded requests, %d ok; TST against the recorded capture "
              "within %.1f ms, answers within %.0f ms\n",
              presses.size(), ok, worst_offset, worst_trip);
  for (const Press& p : presses) {
    if (p.taken()) continue;
    std::printf("           capture press for recorded capture %s: %s\n",
                p.recorded ? std::to_string(p.recorded->capture_id).c_str() : "?",
                p.ok ? (std::to_string(p.lenses_ok()) + " of " + std::to_string(p.result.lenses.size()) + " lenses ok")
                           .c_str()
                     : (p.answered ? "refused: " + p.reason : p.reason).c_str());
  }
}

nlohmann::json to_json(const std::vector<Press>& presses) {
  nlohmann::json out = nlohmann::json::array();
  for (const Press& p : presses) {
    nlohmann::json j = {{"recorded_host_ns", p.trigger.host_ns}, {"answered", p.answered}, {"ok", p.ok},
                        {"round_trip_ms", p.round_trip_ms}};
    if (p.recorded) j["recorded"] = {{"capture_id", p.recorded->capture_id}, {"tst_us", p.recorded->tst_us}};
    if (!p.reason.empty()) j["reason"] = p.reason;
    if (p.ok) {
      j["capture_id"] = p.result.capture_id;
      j["tst_us"] = p.result.tst_us;
      j["lenses_ok"] = p.lenses_ok();
      j["lenses"] = p.result.lenses.size();
    }
    if (const auto off = p.tst_offset_ms()) j["tst_offset_ms"] = *off;
    out.push_back(std::move(j));
  }
  return out;
}

}  // namespace armap::tools::replay_press
