#include "armap/daemon/dds/wait_set.hpp"

#include "armap/daemon/dds/dds_error.hpp"

namespace armap::daemon::dds {

GuardCondition::GuardCondition(const Participant& participant)
    : entity_(check(dds_create_guardcondition(participant.handle()), "dds_create_guardcondition")) {}

void GuardCondition::trigger() { check(dds_set_guardcondition(entity_.handle(), true), "dds_set_guardcondition"); }

void GuardCondition::reset() { check(dds_set_guardcondition(entity_.handle(), false), "dds_set_guardcondition"); }

bool GuardCondition::triggered() const {
  bool value = false;
  check(dds_read_guardcondition(entity_.handle(), &value), "dds_read_guardcondition");
  return value;
}

WaitSet::WaitSet(const Participant& participant)
    : entity_(check(dds_create_waitset(participant.handle()), "dds_create_waitset")) {}

void WaitSet::attach_condition(dds_entity_t condition) {
  check(dds_waitset_attach(entity_.handle(), condition, 0), "dds_waitset_attach");
}

std::size_t WaitSet::wait(std::chrono::nanoseconds timeout) {
  return static_cast<std::size_t>(
      check(dds_waitset_wait(entity_.handle(), nullptr, 0, timeout.count()), "dds_waitset_wait"));
}

}  // namespace armap::daemon::dds
