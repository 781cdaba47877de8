// Temp file + fsync + rename: the one way the engine writes an output file.
#include "engine/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace p2m::engine {

Status write_file_atomically(const std::string& path, std::string_view bytes) {
  std::string tmp = path + ".tmp-XXXXXX";
  const int fd = mkstemp(tmp.data());
  if (fd < 0)
    return Status::error(
        format_error(path, 0, "cannot create a temporary file", "a writable folder", std::strerror(errno)));
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      std::remove(tmp.c_str());
      return Status::error(
          format_error(path, 0, "cannot write file", std::to_string(bytes.size()) + " bytes written", why));
    }
    done += static_cast<size_t>(w);
  }
  // mkstemp creates 0600; an exported clip is an ordinary document. (umask is process-wide state
  // that another thread may be using, so it is not consulted.)
  ::fchmod(fd, 0644);
  const bool synced = ::fsync(fd) == 0;
  const bool closed = ::close(fd) == 0;
  if (!synced || !closed) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    return Status::error(format_error(path, 0, "cannot write file", "a complete file", why));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    return Status::error(format_error(path, 0, "cannot rename the temporary file into place", "a writable path", why));
  }
  return Status::ok();
}

}  // namespace p2m::engine
