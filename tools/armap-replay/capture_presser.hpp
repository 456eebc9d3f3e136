// --press-captures: armap-replay plays the operator. At each of the bundle's recorded capture
// requests (replay_operator.hpp) it presses "capture" as the pad does, over DDS with the pad's own
// client (daemon/dds PadClient), to the daemon of the replay's rig. The presses run on a thread of
// their own, one at a time in order, so the replay's send loop never waits for DDS; each press's
// answer (the daemon's capture id and TST, its lenses) is kept for the report, beside the capture
// the bundle recorded at that instant.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "armap/config/rig_config.hpp"
#include "armap/daemon/dds/pad_client.hpp"
#include "armap/replay/replay_operator.hpp"
#include "armap/types/capture_event.hpp"

namespace armap::tools::replay_press {

struct Press {
  replay::RecordedTrigger trigger;
  std::optional<CaptureEvent> recorded;  // the bundle's capture of that trigger (by id, in order)
  bool answered = false, ok = false;
  std::string reason;                    // refusal, no daemon, no answer
  daemon::dds::CaptureResult result;     // the daemon's capture when ok
  double round_trip_ms = 0;              // press to answer
  std::size_t lenses_ok() const;         // of result.lenses
  // Taken: answered ok, with every lens the daemon fired ok.
  bool taken() const;
  // The daemon's TST minus the recorded one: what the press's DDS path and trigger cost.
  std::optional<double> tst_offset_ms() const;
};

class CapturePresser final : public replay::ReplayOperator {
 public:
  // recorded: the bundle's captures, in order; security: the pad's DDS Security folder (make-certs.sh's
  // pad/) for a rig with daemon.dds_security, empty for none. Throws what PadClient throws.
  CapturePresser(const config::RigConfig& daemon_rig, std::vector<CaptureEvent> recorded,
                 std::chrono::milliseconds press_timeout, const std::string& security = {});
  ~CapturePresser() override;
  CapturePresser(const CapturePresser&) = delete;
  CapturePresser& operator=(const CapturePresser&) = delete;

  void capture_due(const replay::RecordedTrigger& trigger) override;
  bool busy() const override;

  // Every press so far, in order (after the replay: all of them).
  std::vector<Press> presses() const;

 private:
  void run();
  std::optional<CaptureEvent> recorded_for(std::uint8_t low_id);

  daemon::dds::PadClient client_;
  std::vector<CaptureEvent> recorded_;
  std::size_t next_recorded_ = 0;
  std::chrono::milliseconds press_timeout_;

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<replay::RecordedTrigger> queue_;
  bool pressing_ = false, stop_ = false;
  std::vector<Press> done_;
  std::thread thread_;
};

// Every press taken().
bool all_ok(const std::vector<Press>& presses);
void print_text(const std::vector<Press>& presses);
nlohmann::json to_json(const std::vector<Press>& presses);

}  // namespace armap::tools::replay_press
