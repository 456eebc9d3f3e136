#include "armap/bundle/manifest.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace armap::bundle {
namespace {

const nlohmann::json& require(const nlohmann::json& j, const char* key, const char* what) {
  if (!j.contains(key)) throw ManifestError(std::string("manifest: missing key '") + key + "' (" + what + ")");
  return j.at(key);
}

std::int64_t require_int(const nlohmann::json& j, const char* key) {
  const auto& v = require(j, key, "an integer");
  if (!v.is_number_integer()) throw ManifestError(std::string("manifest: ") + key + ": expected an integer");
  return v.get<std::int64_t>();
}

std::string require_string(const nlohmann::json& j, const char* key) {
  const auto& v = require(j, key, "a string");
  if (!v.is_string()) throw ManifestError(std::string("manifest: ") + key + ": expected a string");
  return v.get<std::string>();
}

void write_all_or_throw(int fd, const std::string& data, const std::string& path) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw ManifestError(path + ": write failed: " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace

const char* to_string(ClosingState state) {
  switch (state) {
    case ClosingState::kRecording:
      return "recording";
    case ClosingState::kClean:
      return "clean";
    case ClosingState::kRecovered:
      return "recovered";
  }
  return "unknown";
}

nlohmann::json to_json(const Manifest& m) {
  nlohmann::json j = m.extra.is_object() ? m.extra : nlohmann::json::object();
  j["format_version"] = m.format_version;
  j["software_version"] = m.software_version;
  j["rig_yaml"] = m.rig_yaml;
  j["rig_source"] = m.rig_source;
  j["start_host_ns"] = m.start_host_ns;
  j["end_host_ns"] = m.end_host_ns;
  nlohmann::json files = nlohmann::json::object();
  for (const auto& [name, st] : m.files) files[name] = {{"bytes", st.bytes}, {"records", st.records}};
  j["files"] = files;
  j["closing_state"] = to_string(m.closing_state);
  return j;
}

Manifest manifest_from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw ManifestError("manifest: expected a JSON object at the top level");
  Manifest m;
  m.format_version = static_cast<int>(require_int(j, "format_version"));
  m.software_version = require_string(j, "software_version");
  m.rig_yaml = require_string(j, "rig_yaml");
  if (j.contains("rig_source") && j["rig_source"].is_string()) m.rig_source = j["rig_source"];
  m.start_host_ns = require_int(j, "start_host_ns");
  m.end_host_ns = require_int(j, "end_host_ns");
  const auto& files = require(j, "files", "an object of {bytes, records} per file");
  if (!files.is_object()) throw ManifestError("manifest: files: expected an object");
  for (const auto& [name, st] : files.items()) {
    if (!st.is_object()) throw ManifestError("manifest: files." + name + ": expected an object");
    FileStats s;
    s.bytes = static_cast<std::uint64_t>(require_int(st, "bytes"));
    s.records = static_cast<std::uint64_t>(require_int(st, "records"));
    m.files[name] = s;
  }
  const std::string state = require_string(j, "closing_state");
  bool known = false;
  for (auto s : {ClosingState::kRecording, ClosingState::kClean, ClosingState::kRecovered}) {
    if (state == to_string(s)) {
      m.closing_state = s;
      known = true;
    }
  }
  if (!known)
    throw ManifestError("manifest: closing_state: expected clean, recovered or recording, got '" + state + "'");
  m.extra = j;
  for (const char* k : {"format_version", "software_version", "rig_yaml", "rig_source", "start_host_ns", "end_host_ns",
                        "files", "closing_state"}) {
    m.extra.erase(k);
  }
  return m;
}

Manifest read_manifest(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ManifestError(path + ": is a directory, not a manifest file");
  std::ifstream in(path);
  if (!in) throw ManifestError(path + ": cannot open: " + std::strerror(errno));
  std::stringstream ss;
  ss << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ss.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw ManifestError(path + ": not valid JSON: " + e.what());
  }
  try {
    return manifest_from_json(j);
  } catch (const ManifestError& e) {
    throw ManifestError(path + ": " + e.what());
  }
}

void write_manifest(const std::string& path, const Manifest& manifest) {
  const std::string text = to_json(manifest).dump(2) + "\n";
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw ManifestError(tmp + ": cannot create: " + std::strerror(errno));
  try {
    write_all_or_throw(fd, text, tmp);
    if (::fsync(fd) != 0) throw ManifestError(tmp + ": fsync failed: " + std::strerror(errno));
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    throw ManifestError(path + ": rename failed: " + std::strerror(errno));
  }
  const std::string dir = std::filesystem::path(path).parent_path().string();
  const int dfd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace armap::bundle
