#include "armap/daemon/dds/matching.hpp"

#include "armap/daemon/dds/dds_error.hpp"
#include "armap/daemon/dds/entity.hpp"

namespace armap::daemon::dds {

std::uint32_t matched_count(dds_entity_t reader_or_writer, bool is_writer, const char* subject) {
  if (is_writer) {
    dds_publication_matched_status_t status{};
    check(dds_get_publication_matched_status(reader_or_writer, &status), "dds_get_publication_matched_status",
          subject);
    return status.current_count;
  }
  dds_subscription_matched_status_t status{};
  check(dds_get_subscription_matched_status(reader_or_writer, &status), "dds_get_subscription_matched_status",
        subject);
  return status.current_count;
}

bool wait_for_matched(dds_entity_t reader_or_writer, bool is_writer, std::uint32_t count,
                      std::chrono::nanoseconds timeout, const char* subject) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const std::uint32_t mask = is_writer ? DDS_PUBLICATION_MATCHED_STATUS : DDS_SUBSCRIPTION_MATCHED_STATUS;
  // The entity's status condition wakes the wait set when the matched status changes; the count
  // is read again after every wake-up because the change may have been an unmatch. Only that
  // status is enabled meanwhile: a reader's data-available would wake the wait over and over.
  const dds_entity_t participant = check(dds_get_participant(reader_or_writer), "dds_get_participant", subject);
  const Entity waitset(check(dds_create_waitset(participant), "dds_create_waitset", subject));
  std::uint32_t old_mask = 0;
  check(dds_get_status_mask(reader_or_writer, &old_mask), "dds_get_status_mask", subject);
  check(dds_set_status_mask(reader_or_writer, mask), "dds_set_status_mask", subject);
  check(dds_waitset_attach(waitset.handle(), reader_or_writer, 0), "dds_waitset_attach", subject);
  bool matched = false;
  for (;;) {
    // Reading the status resets its "changed" flag, so the next wait sleeps until the next change.
    matched = matched_count(reader_or_writer, is_writer, subject) >= count;
    const auto now = std::chrono::steady_clock::now();
    if (matched || now >= deadline) break;
    check(dds_waitset_wait(waitset.handle(), nullptr, 0,
                           std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - now).count()),
          "dds_waitset_wait", subject);
  }
  check(dds_waitset_detach(waitset.handle(), reader_or_writer), "dds_waitset_detach", subject);
  check(dds_set_status_mask(reader_or_writer, old_mask), "dds_set_status_mask", subject);
  return matched;
}

}  // namespace armap::daemon::dds
