// The daemon's memory of requests: new, in progress, answered, and forgetting the oldest.
#include <gtest/gtest.h>

#include "armap/daemon/dds/command_ledger.hpp"

namespace armap::daemon::dds {
namespace {

CommandResultData answer(std::uint64_t id, std::uint32_t capture_id) {
  CommandResultData r;
  r.request_id = id;
  r.kind = CommandKind::kCapture;
  r.ok = true;
  r.capture.capture_id = capture_id;
  return r;
}

TEST(CommandLedger, ARequestIsNewOnceInProgressUntilAnsweredThenAnswered) {
  CommandLedger ledger;
  EXPECT_EQ(ledger.admit(7), CommandLedger::Seen::kNew);
  EXPECT_EQ(ledger.admit(7), CommandLedger::Seen::kInProgress);
  EXPECT_EQ(ledger.answer_of(7), nullptr);
  ledger.record(answer(7, 1));
  EXPECT_EQ(ledger.admit(7), CommandLedger::Seen::kAnswered);
  ASSERT_NE(ledger.answer_of(7), nullptr);
  EXPECT_EQ(ledger.answer_of(7)->capture.capture_id, 1U);
  EXPECT_EQ(ledger.admit(8), CommandLedger::Seen::kNew);  // another id is its own request
}

TEST(CommandLedger, TheOldestAnswersAreForgottenBeyondCapacity) {
  CommandLedger ledger(3);
  for (std::uint64_t id = 1; id <= 4; ++id) {
    ASSERT_EQ(ledger.admit(id), CommandLedger::Seen::kNew);
    ledger.record(answer(id, static_cast<std::uint32_t>(id)));
  }
  EXPECT_EQ(ledger.answered(), 3U);
  EXPECT_EQ(ledger.answer_of(1), nullptr);
  EXPECT_EQ(ledger.admit(1), CommandLedger::Seen::kNew);
  EXPECT_EQ(ledger.answer_of(4)->capture.capture_id, 4U);
  // Answering an id again replaces its answer without taking a second place in line.
  ledger.record(answer(4, 40));
  EXPECT_EQ(ledger.answered(), 3U);
  EXPECT_EQ(ledger.answer_of(4)->capture.capture_id, 40U);
  EXPECT_NE(ledger.answer_of(2), nullptr);
  EXPECT_THROW(CommandLedger(0), std::invalid_argument);
}

}  // namespace
}  // namespace armap::daemon::dds
