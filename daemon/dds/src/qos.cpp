#include "armap/daemon/dds/qos.hpp"

#include <new>

namespace armap::daemon::dds {

Qos::Qos() : qos_(dds_create_qos()) {
  if (qos_ == nullptr) throw std::bad_alloc();
}

Qos::~Qos() {
  if (qos_ != nullptr) dds_delete_qos(qos_);
}

Qos::Qos(Qos&& other) noexcept : qos_(other.qos_) { other.qos_ = nullptr; }

Qos& Qos::operator=(Qos&& other) noexcept {
  if (this != &other) {
    if (qos_ != nullptr) dds_delete_qos(qos_);
    qos_ = other.qos_;
    other.qos_ = nullptr;
  }
  return *this;
}

namespace {

void pin_xcdr1(dds_qos_t* qos) {
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos, 1, &xcdr1);
}

}  // namespace

Qos state_qos() {
  Qos qos;
  dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(qos.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, 1);
  // What a late joiner gets from the writer's history: the latest sample of each rig.
  dds_qset_durability_service(qos.get(), 0, DDS_HISTORY_KEEP_LAST, 1, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                              DDS_LENGTH_UNLIMITED);
  pin_xcdr1(qos.get());
  return qos;
}

Qos stream_qos(std::int32_t depth) {
  Qos qos;
  dds_qset_reliability(qos.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, depth);
  pin_xcdr1(qos.get());
  return qos;
}

Qos command_qos() {
  Qos qos;
  // How long a pad's dds_write may wait for room in a full reader queue before it fails.
  dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, DDS_MSECS(500));
  dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  dds_qset_resource_limits(qos.get(), kCommandQueueLimit, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  pin_xcdr1(qos.get());
  return qos;
}

}  // namespace armap::daemon::dds
