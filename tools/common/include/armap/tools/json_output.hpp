// `--json`: a tool prints one JSON document on stdout instead of its text, for scripts. Every
// document starts with the same two members, "tool" and "version", so a reader can tell what
// wrote it; the rest is the tool's (README "Tool output as JSON").
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace armap::tools {

// {"tool": tool, "version": version_line(tool)}: the start of every document.
nlohmann::json json_document(const std::string& tool);

// Prints the document on stdout (indented, one trailing newline) and flushes; throws
// std::runtime_error if stdout cannot be written.
void print_json(const nlohmann::json& document);

}  // namespace armap::tools
