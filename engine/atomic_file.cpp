// The atomic write helper: every output file of the project goes through here.
#include "engine/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace p2m::engine {
namespace {

std::string errno_text() { return std::strerror(errno); }

// Flushes a file the caller's writer has closed: open it again read-only and fsync. Where the
// file system cannot fsync (EINVAL: pipes, some FUSE mounts) the data is still complete.
Status sync_closed_file(const std::string& path, const std::string& tmp) {
  const int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    return Status::error(format_error(path, 0, "cannot reopen the temporary file to flush it", tmp, errno_text()));
  const bool synced = ::fsync(fd) == 0 || errno == EINVAL;
  const std::string why = synced ? std::string() : errno_text();
  ::close(fd);
  if (!synced) return Status::error(format_error(path, 0, "cannot flush the file to disk", "a complete file", why));
  return Status::ok();
}

Status rename_into_place(const std::string& path, const std::string& tmp) {
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = errno_text();
    std::remove(tmp.c_str());
    return Status::error(format_error(path, 0, "cannot rename the temporary file into place", "a writable path", why));
  }
  return Status::ok();
}

}  // namespace

std::string atomic_temp_path(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1));
}

Status write_file_atomically(const std::string& path, std::string_view bytes) {
  const std::string tmp = atomic_temp_path(path);
  // 0666 before the umask: an output is an ordinary document, as a plain fopen would make it.
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0)
    return Status::error(format_error(path, 0, "cannot create a temporary file", "a writable folder", errno_text()));
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const std::string why = w < 0 ? errno_text() : "no progress";
      ::close(fd);
      std::remove(tmp.c_str());
      return Status::error(format_error(path, 0, "cannot write file",
                                        std::to_string(bytes.size()) + " bytes written",
                                        std::to_string(done) + " (" + why + ")"));
    }
    done += static_cast<size_t>(w);
  }
  const bool synced = ::fsync(fd) == 0 || errno == EINVAL;
  const std::string sync_why = synced ? std::string() : errno_text();
  const bool closed = ::close(fd) == 0;
  if (!synced || !closed) {
    const std::string why = !synced ? sync_why : errno_text();
    std::remove(tmp.c_str());
    return Status::error(format_error(path, 0, "cannot write file", "a complete file", why));
  }
  return rename_into_place(path, tmp);
}

Status write_file_atomically(const std::string& path,
                             const std::function<Status(const std::string& temp_path)>& write) {
  const std::string tmp = atomic_temp_path(path);
  Status s = write(tmp);
  if (s) s = sync_closed_file(path, tmp);
  if (!s) {
    std::remove(tmp.c_str());
    return s;
  }
  return rename_into_place(path, tmp);
}

}  // namespace p2m::engine
