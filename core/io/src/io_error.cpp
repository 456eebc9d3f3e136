#include "armap/io/io_error.hpp"

namespace armap::io {

IoError::IoError(std::string_view path, std::string_view detail)
    : IoError(Verbatim{}, path, std::string(path).append(": ").append(detail)) {}

IoError::IoError(Verbatim, std::string_view path, const std::string& message)
    : std::runtime_error(message), path_(path) {}

IoError IoError::at_line(std::string_view path, std::uint64_t line, std::string_view detail) {
  return {Verbatim{}, path, std::string(path).append(":").append(std::to_string(line)).append(": ").append(detail)};
}

}  // namespace armap::io
