#include "armap/daemon/dds/security_monitor.hpp"

#include <dds/dds.h>
#include <dds/ddsrt/log.h>

#include <cctype>

namespace armap::daemon::dds {

namespace {

// The GUID prefix (first three words) of the first GUID after `from`, or "".
std::string guid_prefix_after(std::string_view message, std::size_t from) {
  std::size_t i = from;
  while (i < message.size() && !std::isxdigit(static_cast<unsigned char>(message[i]))) ++i;
  std::size_t j = i;
  int colons = 0;
  while (j < message.size() && (std::isxdigit(static_cast<unsigned char>(message[j])) || message[j] == ':')) {
    if (message[j] == ':' && ++colons == 3) break;
    ++j;
  }
  return colons >= 2 ? std::string(message.substr(i, j - i)) : std::string();
}

std::string trimmed(std::string_view text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.remove_suffix(1);
  return std::string(text);
}

void log_sink(void*, const dds_log_data_t* d) {
  SecurityMonitor::instance().on_message(std::string_view(d->message, d->size), true);
}
void trace_sink(void*, const dds_log_data_t* d) {
  SecurityMonitor::instance().on_message(std::string_view(d->message, d->size), false);
}

}  // namespace

std::optional<SecurityRefusal> classify_security_message(std::string_view m) {
  for (const char* kind : {"Non secure remote writer", "Non secure remote reader"}) {
    const std::size_t at = m.find(kind);
    if (at != std::string_view::npos && m.find("is not allowed", at) != std::string_view::npos) {
      return SecurityRefusal{guid_prefix_after(m, at + std::string_view(kind).size()),
                             "a participant without DDS Security tried to match our endpoints"};
    }
  }
  if (m.find("andshake") != std::string_view::npos && m.find("failed") != std::string_view::npos) {
    return SecurityRefusal{"", "handshake refused: " + trimmed(m)};
  }
  return std::nullopt;
}

SecurityMonitor& SecurityMonitor::instance() {
  static SecurityMonitor monitor;
  return monitor;
}

void SecurityMonitor::install() {
  const std::lock_guard lock(mutex_);
  if (installed_) return;
  installed_ = true;
  dds_set_log_sink(log_sink, nullptr);
  dds_set_trace_sink(trace_sink, nullptr);
}

void SecurityMonitor::on_message(std::string_view message, bool is_log) {
  const std::optional<SecurityRefusal> r = classify_security_message(message);
  const std::lock_guard lock(mutex_);
  if (r) {
    const bool fresh = r->peer.empty() ? (++refused_unknown_, true) : refused_.insert(r->peer).second;
    if (fresh) {
      lines_.push_back("DDS Security refused " + (r->peer.empty() ? std::string("a participant") : "participant " + r->peer) +
                       ": " + r->reason);
    }
    return;
  }
  // Cyclone's own warnings and errors (the log sink), kept for the daemon's log; the trace sink's
  // discovery chatter is only looked through.
  if (is_log && lines_.size() < 1000) lines_.push_back("cyclone: " + trimmed(message));
}

std::size_t SecurityMonitor::take_lines(std::vector<std::string>& out) {
  const std::lock_guard lock(mutex_);
  const std::size_t n = lines_.size();
  for (std::string& l : lines_) out.push_back(std::move(l));
  lines_.clear();
  return n;
}

std::uint64_t SecurityMonitor::refused_participants() const {
  const std::lock_guard lock(mutex_);
  return refused_.size() + refused_unknown_;
}

}  // namespace armap::daemon::dds
