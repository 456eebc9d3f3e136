// A topic of one armap.idl message type in one participant. Copies share the entity, and every
// Writer and Reader keeps a copy: Cyclone refuses to delete a topic that still has readers or
// writers, so the topic must outlive them whatever order their owners go in.
#pragma once

#include <memory>
#include <string>
#include <utility>

#include "armap/daemon/dds/dds_error.hpp"
#include "armap/daemon/dds/entity.hpp"
#include "armap/daemon/dds/message_type.hpp"
#include "armap/daemon/dds/participant.hpp"

namespace armap::daemon::dds {

template <Message T>
class Topic {
 public:
  Topic(const Participant& participant, std::string name)
      : name_(std::move(name)),
        participant_(participant.handle()),
        entity_(std::make_shared<Entity>(check(
            dds_create_topic(participant.handle(), MessageType<T>::descriptor(), name_.c_str(), nullptr, nullptr),
            "dds_create_topic", name_))) {}

  const std::string& name() const { return name_; }
  dds_entity_t handle() const { return entity_->handle(); }
  dds_entity_t participant() const { return participant_; }

 private:
  std::string name_;
  dds_entity_t participant_;
  std::shared_ptr<const Entity> entity_;
};

}  // namespace armap::daemon::dds
