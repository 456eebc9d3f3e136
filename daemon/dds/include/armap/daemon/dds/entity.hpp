// One Cyclone entity handle, deleted with its owner (move-only). Deleting an entity deletes its
// children, so a participant going first leaves its readers' handles dangling but harmless:
// their own dds_delete then fails with "already deleted", which the destructor ignores, and any
// other use of them throws DdsError.
#pragma once

#include <dds/dds.h>

namespace armap::daemon::dds {

class Entity {
 public:
  Entity() = default;
  // Takes ownership of a valid handle (> 0); check() the creating call first.
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  ~Entity() { reset(); }

  Entity(Entity&& other) noexcept : handle_(other.handle_) { other.handle_ = 0; }
  Entity& operator=(Entity&& other) noexcept {
    if (this != &other) {
      reset();
      handle_ = other.handle_;
      other.handle_ = 0;
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;

  dds_entity_t handle() const { return handle_; }

 private:
  void reset() noexcept {
    if (handle_ > 0) static_cast<void>(dds_delete(handle_));
    handle_ = 0;
  }

  dds_entity_t handle_ = 0;
};

}  // namespace armap::daemon::dds
