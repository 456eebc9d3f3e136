// Waiting until the other side of a topic has been discovered, for writers and readers alike.
// A volatile sample written before the reader is known is not delivered to it, so a pad that
// sends a command must first see the daemon's command reader (and its result writer).
#pragma once

#include <chrono>
#include <cstdint>

#include <dds/dds.h>

namespace armap::daemon::dds {

// How many readers (of a writer) or writers (of a reader) are matched now.
std::uint32_t matched_count(dds_entity_t reader_or_writer, bool is_writer, const char* subject);

// Waits until at least `count` are matched or `timeout` passes; true when they are.
bool wait_for_matched(dds_entity_t reader_or_writer, bool is_writer, std::uint32_t count,
                      std::chrono::nanoseconds timeout, const char* subject);

}  // namespace armap::daemon::dds
