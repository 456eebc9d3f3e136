// Plain command values <-> the generated C messages. Strings that do not fit their IDL bound:
// a session name or a bundle path is refused (std::length_error: shortened it would name
// something else); a reason is cut at a character boundary (shortened it still says why).
#pragma once

#include <optional>
#include <string_view>

#include "armap/daemon/dds/command.hpp"
#include "armap/daemon/dds/sample.hpp"

namespace armap::daemon::dds {

// The wire value of a kind, and back from a field (nullopt for a value armap.idl does not
// define: a newer or broken peer; read without loading it as the enum, fields.hpp enum_value).
armap_msg_CommandKind to_message(CommandKind kind);
std::optional<CommandKind> from_message(const armap_msg_CommandKind& kind);

Sample<armap_msg_Command> to_message(const CommandRequest& request, std::string_view rig_name);
// nullopt when the kind is unknown.
std::optional<CommandRequest> from_message(const armap_msg_Command& message);

Sample<armap_msg_CommandResult> to_message(const CommandResultData& result, std::string_view rig_name);
// nullopt when the kind is unknown.
std::optional<CommandResultData> from_message(const armap_msg_CommandResult& message);

}  // namespace armap::daemon::dds
