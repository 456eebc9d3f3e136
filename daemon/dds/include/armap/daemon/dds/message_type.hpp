// Which generated topic descriptor goes with which generated C struct of proto/armap.idl, so the
// templates (Sample, Topic, Writer, Reader) take the type alone and can never pair a struct with
// another type's descriptor.
#pragma once

#include <dds/dds.h>

#include "armap.h"  // generated from proto/armap.idl by idlc (armap_proto)

namespace armap::daemon::dds {

template <class T>
struct MessageType;  // undefined for anything that is not a top-level message of armap.idl

#define ARMAP_DDS_MESSAGE_TYPE(T)                                        \
  template <>                                                           \
  struct MessageType<T> {                                               \
    static const dds_topic_descriptor_t* descriptor() { return &T##_desc; } \
  }

ARMAP_DDS_MESSAGE_TYPE(armap_msg_DaemonState);
ARMAP_DDS_MESSAGE_TYPE(armap_msg_PoseSample);
ARMAP_DDS_MESSAGE_TYPE(armap_msg_MapPreview);
ARMAP_DDS_MESSAGE_TYPE(armap_msg_Command);
ARMAP_DDS_MESSAGE_TYPE(armap_msg_CommandResult);

#undef ARMAP_DDS_MESSAGE_TYPE

template <class T>
concept Message = requires { MessageType<T>::descriptor(); };

}  // namespace armap::daemon::dds
