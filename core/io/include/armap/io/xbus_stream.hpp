// Everything for raw Xbus streams in one include: messages and their encoding, the streaming
// framer, and the file reader with the bundle tail contract.
#pragma once

#include "armap/io/xbus_file_reader.hpp"
#include "armap/io/xbus_framer.hpp"
#include "armap/io/xbus_message.hpp"
