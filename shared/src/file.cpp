#include "skytrack/shared/file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace skytrack {
namespace {

std::string kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "is a directory, not a file";
  if (S_ISFIFO(mode)) return "is a FIFO, not a regular file";
  if (S_ISSOCK(mode)) return "is a socket, not a regular file";
  return "is a device, not a regular file";
}

}  // namespace

namespace {

// Both readers: `whole` refuses a file over max_bytes, otherwise the first max_bytes are returned.
expected<std::string, FileError> read_bytes(const std::filesystem::path& path, std::size_t max_bytes, bool whole) {
  const std::string name = path.string();
  struct stat st {};
  if (::stat(name.c_str(), &st) != 0) {
    return unexpected(FileError{name, errno == ENOENT ? "no such file" : std::strerror(errno)});
  }
  if (!S_ISREG(st.st_mode)) return unexpected(FileError{name, kind_of(st.st_mode)});
  if (whole && static_cast<std::size_t>(st.st_size) > max_bytes) {
    return unexpected(FileError{name, "is " + std::to_string(st.st_size) + " bytes, more than the limit of " +
                                          std::to_string(max_bytes)});
  }
  // O_NONBLOCK: if the path was swapped for a FIFO since stat(), open() must not wait for a writer.
  const int fd = ::open(name.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return unexpected(FileError{name, std::strerror(errno)});
  std::string text;
  char buf[16384];
  while (text.size() < max_bytes || whole) {
    const ssize_t n = ::read(fd, buf, std::min(sizeof buf, max_bytes + 1 - text.size()));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      return unexpected(FileError{name, std::strerror(err)});
    }
    if (n == 0) break;
    if (whole && text.size() + static_cast<std::size_t>(n) > max_bytes) {
      ::close(fd);
      return unexpected(FileError{name, "grew past the limit of " + std::to_string(max_bytes) + " bytes"});
    }
    text.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  if (text.size() > max_bytes) text.resize(max_bytes);
  return text;
}

}  // namespace

expected<std::string, FileError> read_file(const std::filesystem::path& path, std::size_t max_bytes) {
  return read_bytes(path, max_bytes, true);
}

expected<std::string, FileError> read_file_head(const std::filesystem::path& path, std::size_t max_bytes) {
  return read_bytes(path, max_bytes, false);
}

std::string why_not_writable(const std::filesystem::path& path) {
  const std::string name = path.string();
  struct stat st {};
  if (::stat(name.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode)) return kind_of(st.st_mode);
    if (::access(name.c_str(), W_OK) != 0) return std::strerror(errno);
  }
  // Written by replacing (a temporary beside it, then rename): the folder must take new files.
  const std::filesystem::path parent = path.has_parent_path() ? path.parent_path() : std::filesystem::path{"."};
  if (::stat(parent.c_str(), &st) != 0) return "its folder " + parent.string() + ": " + std::strerror(errno);
  if (!S_ISDIR(st.st_mode)) return "its folder " + parent.string() + " is not a directory";
  if (::access(parent.c_str(), W_OK | X_OK) != 0) return "its folder " + parent.string() + ": " + std::strerror(errno);
  return {};
}

}  // namespace skytrack
