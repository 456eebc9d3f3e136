#include "armap/io/durable_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "armap/io/file_handle.hpp"
#include "armap/io/io_error.hpp"

namespace armap::io {

void write_file_durably(const std::string& path, std::string_view text) {
  const std::string tmp = path + ".tmp";
  {
    FileHandle f(tmp, FileHandle::Mode::kCreate);
    f.write(text.data(), text.size());
    f.sync();
    f.close();
  }
  rename_durably(tmp, path);
}

void rename_durably(const std::string& from, const std::string& to) {
  if (std::rename(from.c_str(), to.c_str()) != 0) {
    throw IoError(to, "cannot rename " + from + " to it: " + std::strerror(errno));
  }
  const std::string dir = std::filesystem::path(to).parent_path().string();
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw IoError(dir, std::string("cannot open the folder to fsync it: ") + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw IoError(dir, std::string("fsync of the folder failed: ") + std::strerror(err));
}

}  // namespace armap::io
