// The one exception type of armap_io.
//
// Every message names the file and the place in it ("lidar.pcap: record 17 at byte 40212: caplen
// 70000 exceeds snaplen 65535", "can.log:12: bad hex digit 'G' in data"), because whoever reads it is
// usually looking at a bundle from the field and needs to find the bad spot with a hex editor.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace armap::io {

class IoError : public std::runtime_error {
 public:
  // what() = "<path>: <detail>".
  IoError(std::string_view path, std::string_view detail);
  // what() = "<path>:<line>: <detail>", the compiler-style form editors can jump to.
  static IoError at_line(std::string_view path, std::uint64_t line, std::string_view detail);

  const std::string& path() const { return path_; }

 private:
  struct Verbatim {};
  IoError(Verbatim, std::string_view path, const std::string& message);
  std::string path_;
};

}  // namespace armap::io
