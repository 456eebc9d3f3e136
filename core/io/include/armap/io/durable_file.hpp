// Whole files that are either there complete or not at all, for the last files of a run
// (summary.json, the renamed trajectory): written beside, fsynced, renamed, folder fsynced, so a
// power cut or a full disk leaves the old state and never half a file. Every failure is an IoError
// naming the file (ENOSPC shows as "write failed: No space left on device").
#pragma once

#include <string>
#include <string_view>

namespace armap::io {

// Writes `text` to path + ".tmp", fsyncs it and renames it over `path`.
void write_file_durably(const std::string& path, std::string_view text);

// Renames `from` to `to` and fsyncs the folder of `to`, so the new name survives a power cut.
void rename_durably(const std::string& from, const std::string& to);

}  // namespace armap::io
