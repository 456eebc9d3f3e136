// Waiting on several readers at once, and a guard condition another thread triggers to wake the
// waiter (the daemon's DDS thread sleeps on its command reader and a stop request together).
#pragma once

#include <chrono>
#include <concepts>
#include <cstddef>

#include "armap/daemon/dds/entity.hpp"
#include "armap/daemon/dds/participant.hpp"

namespace armap::daemon::dds {

class GuardCondition {
 public:
  explicit GuardCondition(const Participant& participant);
  // Thread-safe; stays triggered until reset().
  void trigger();
  void reset();
  bool triggered() const;
  dds_entity_t condition() const { return entity_.handle(); }

 private:
  Entity entity_;
};

template <class C>
concept Condition = requires(const C& c) {
  { c.condition() } -> std::same_as<dds_entity_t>;
};

class WaitSet {
 public:
  explicit WaitSet(const Participant& participant);

  // Attaches a Reader (its read condition: any sample present) or a GuardCondition. The object
  // must stay alive while attached; a condition deleted first is detached by Cyclone.
  template <Condition C>
  void attach(const C& c) {
    attach_condition(c.condition());
  }

  // Waits until an attached condition is triggered or timeout passes; returns how many are.
  std::size_t wait(std::chrono::nanoseconds timeout);

 private:
  void attach_condition(dds_entity_t condition);
  Entity entity_;
};

}  // namespace armap::daemon::dds
