#include "armap/io/candump_writer.hpp"

namespace armap::io {

CandumpWriter::CandumpWriter(const std::string& path) : file_(path, FileHandle::Mode::kCreate) {}

void CandumpWriter::write(const CanLogRecord& record) {
  line_.clear();
  append_candump_line(line_, record);
  line_.push_back('\n');
  file_.write(line_.data(), line_.size());
  ++records_;
  bytes_ += line_.size();
}

}  // namespace armap::io
