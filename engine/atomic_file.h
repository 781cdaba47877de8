// Writing a whole file so that readers see either the old file or the complete new one: the bytes go
// to a temporary file in the same folder, which is synced and renamed into place.
#pragma once

#include <string_view>
#include <string>

#include "engine/status.h"

namespace p2m::engine {

// On failure no temporary file is left behind and `path` is untouched; the message names `path`.
Status write_file_atomically(const std::string& path, std::string_view bytes);

}  // namespace p2m::engine
