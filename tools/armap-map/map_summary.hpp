// summary.json (docs/file-formats.md, "armap-map output") and the table armap-map prints: the
// figures of a mapping run a mapping engineer checks before opening the map.
#pragma once

#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "mapping_run.hpp"

namespace armap::tools {

nlohmann::json summary_json(const MappingReport& report, bool complete, const std::string& error = {});
// Written durably (beside, fsynced, renamed): a summary.json is always whole.
void write_summary_json(const std::string& path, const MappingReport& report, bool complete,
                        const std::string& error = {});
void print_summary_table(std::FILE* out, const MappingReport& report, const std::string& out_dir);

}  // namespace armap::tools
