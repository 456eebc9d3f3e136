#include "armap/daemon/dds/dds_error.hpp"

#include <utility>

namespace armap::daemon::dds {

namespace {

std::string describe(const std::string& call, std::string_view subject, dds_return_t code) {
  std::string text = call;
  if (!subject.empty()) text += "(" + std::string(subject) + ")";
  return text + ": " + dds_strretcode(code) + " (DDS return code " + std::to_string(code) + ")";
}

}  // namespace

DdsError::DdsError(std::string call, std::string_view subject, dds_return_t code)
    : std::runtime_error(describe(call, subject, code)), call_(std::move(call)), code_(code) {}

dds_return_t check(dds_return_t rc, const char* call, std::string_view subject) {
  if (rc < 0) throw DdsError(call, subject, rc);
  return rc;
}

}  // namespace armap::daemon::dds
