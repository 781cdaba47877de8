// One way to write an output file: into a temporary file beside it, then renamed over it, so
// a reader sees the old file or the whole new one and a failure leaves nothing behind.
#pragma once

#include <functional>
#include <string>
#include <string_view>

#include "engine/status.h"

namespace p2m::engine {

// The temporary name used for `path`: `<path>.tmp-<pid>-<n>`, in the same folder (a rename
// across file systems is not atomic) and unique per process and call (two threads may write
// the same path). Exposed for tests that look for leftovers.
std::string atomic_temp_path(const std::string& path);

// Writes `bytes` to `path` atomically: temporary file, write, fsync, rename. On any failure
// the temporary file is removed, `path` is untouched, and the status says which step failed
// (`path: cannot ...; expected ..., found <errno text>`).
[[nodiscard]] Status write_file_atomically(const std::string& path, std::string_view bytes);

// The same for writers that need a file name (an encoder library, a child process):
// `write(temp_path)` creates and fills the temporary file and returns its own status; the
// helper then fsyncs and renames it, or removes whatever `write` left when anything failed.
[[nodiscard]] Status write_file_atomically(const std::string& path,
                                           const std::function<Status(const std::string& temp_path)>& write);

}  // namespace p2m::engine
