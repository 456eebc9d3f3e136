// What a reader of an appendable file dropped after its last complete record (the tail contract,
// core/io/README.md). A power loss can leave three things there: a record cut short, the zeros a
// journalling file system leaves when it committed the file's new size but never the blocks, or
// bytes that are no record at all (stale blocks, a writer's garbage). Readers stop at the last
// complete record, drop the rest and say so with describe().
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace armap::io {

class FileHandle;

struct DroppedTail {
  std::uint64_t offset = 0;      // file offset of the first dropped byte
  std::uint64_t bytes = 0;       // dropped, from offset to the end of the file
  std::uint64_t zero_bytes = 0;  // of those, the run of zero bytes that ends the file
  bool garbage = false;          // the bytes before that run are no start of a record

  bool empty() const { return bytes == 0; }
};

// "65,536 bytes after the last complete line dropped (zero-filled)"; `record` names the unit
// ("line", "record", "message"). Empty string for an empty tail.
std::string describe(const DroppedTail& tail, std::string_view record);
// The same, prefixed with the file: "can.log: 65,536 bytes after ...".
std::string describe(const DroppedTail& tail, std::string_view file, std::string_view record);

// 65536 -> "65,536": the figures people compare with `ls -l`.
std::string with_thousands(std::uint64_t n);

// Length of the run of zero bytes that ends the file, not looking before `from`; leaves the file
// position undefined (callers seek). Reads backwards in blocks, so a file that does not end in a
// zero costs one small read.
std::uint64_t trailing_zero_bytes(FileHandle& file, std::uint64_t from, std::uint64_t size);

// Fills tail.offset/bytes/zero_bytes for the bytes [offset, size) of `file` (position undefined
// afterwards); `garbage` is left to the caller, who knows the format.
DroppedTail make_dropped_tail(FileHandle& file, std::uint64_t offset, std::uint64_t size);

}  // namespace armap::io
