// The operator's part of a recorded session. A bundle's can.log holds the HOST_CAM_TRIGGER frames
// the recording daemon sent when its operator pressed "capture"; a replay does not send them (the
// daemon under test sends its own triggers), it tells a ReplayOperator when each one comes due on
// the replay's schedule, so that whoever drives the replay can press capture at the same instants
// (armap-replay --press-captures does it with the pad's own DDS client). The daemon then triggers,
// the replay answers as the time server and stages the bundle's images: the recording gets the
// bundle's captures at (nearly) their recorded instants.
//
// drivers/ knows no DDS: the interface is here, the pad's side in tools/armap-replay.
#pragma once

#include <cstdint>

#include "armap/types/time.hpp"

namespace armap::replay {

struct RecordedTrigger {
  HostNs host_ns = 0;               // when the recording daemon sent it (its host clock)
  std::uint8_t capture_low_id = 0;  // the recorded capture id's low byte, as on the wire
  std::uint8_t lens_mask = 0;
};

class ReplayOperator {
 public:
  virtual ~ReplayOperator() = default;
  // Called from the replay's send loop when the trigger is due: must return at once (queue the
  // press, do it on another thread), or the lidars' schedule slips.
  virtual void capture_due(const RecordedTrigger& trigger) = 0;
  // True while a press is queued or waiting for its answer: the replay keeps answering triggers
  // after its last record until this is false (or its settle time is up).
  virtual bool busy() const = 0;
};

}  // namespace armap::replay
