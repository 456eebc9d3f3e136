// What DDS Security refused, as far as Cyclone tells: Cyclone's log and trace sinks are taken over
// (they are process-wide: one monitor per process) and each message is classified.
//   - "Non secure remote writer|reader G is not allowed": a participant without security (an
//     unauthenticated one) tried to match an endpoint of ours;
//   - "... handshake ... failed ...": a handshake this process refused (a certificate it could
//     not validate: another CA's, an expired one, with Cyclone's reason).
// ("SPDP ... not allowed" is not one: Cyclone says it when an authenticated participant leaves.)
// A refused participant is counted once, by its GUID prefix. Cyclone's other log messages (its
// warnings and errors) are kept as they are, for the daemon to log: installing a sink stops
// Cyclone's own writing to stderr. Not seen: Cyclone orders a handshake by GUID, and when the
// other side is the one that validates first and refuses *us* (it trusts another CA), the
// handshake just never completes here, silently; the participant gets nothing all the same.
// Messages come from Cyclone's threads: the monitor only appends under a mutex; the daemon's DDS
// thread takes them and logs (take_lines).
#pragma once

#include <cstdint>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace armap::daemon::dds {

struct SecurityRefusal {
  std::string peer;    // the remote participant's GUID prefix ("110a0b6:63aeb2cb:ff60cbf2"), or "" unknown
  std::string reason;  // a sentence: "a participant without DDS Security tried to match armap's endpoints"
};

// Pure: what a Cyclone message says was refused, if anything.
std::optional<SecurityRefusal> classify_security_message(std::string_view message);

class SecurityMonitor {
 public:
  // The process's monitor; install() points Cyclone's log and trace sinks at it (idempotent).
  static SecurityMonitor& instance();
  void install();

  // Called by the sinks (and the tests): one Cyclone message.
  void on_message(std::string_view message, bool is_log);

  // Lines for the log since the last call: each newly refused participant once ("DDS Security
  // refused participant P: reason"), and Cyclone's own warnings and errors.
  std::size_t take_lines(std::vector<std::string>& out);
  std::uint64_t refused_participants() const;

 private:
  SecurityMonitor() = default;
  mutable std::mutex mutex_;
  std::set<std::string> refused_;
  std::uint64_t refused_unknown_ = 0;  // refusals that named no participant
  std::vector<std::string> lines_;
  bool installed_ = false;
};

}  // namespace armap::daemon::dds
