// Every failing Cyclone DDS call becomes a DdsError that names the call, what it was about and
// Cyclone's own text for the code (dds_strretcode), so no negative return code goes past the
// wrapper and a log line says which step failed: "dds_create_topic(armap/state): Bad Parameter".
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

#include <dds/dds.h>

namespace armap::daemon::dds {

class DdsError : public std::runtime_error {
 public:
  // call: the C function ("dds_create_reader"); subject: what it was about (a topic name), may be
  // empty; code: the negative return code.
  DdsError(std::string call, std::string_view subject, dds_return_t code);

  const std::string& call() const { return call_; }
  dds_return_t code() const { return code_; }

 private:
  std::string call_;
  dds_return_t code_;
};

// rc when it is not an error (>= 0), else throws DdsError. Entity handles are dds_return_t too.
dds_return_t check(dds_return_t rc, const char* call, std::string_view subject = {});

}  // namespace armap::daemon::dds
