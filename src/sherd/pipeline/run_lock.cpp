#include "sherd/pipeline/run_lock.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "sherd/base/errors.h"

namespace sherd {

RunLock::RunLock(const std::filesystem::path& out) {
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec)
    throw OutputError(
        fmt::format("cannot create the output folder {}: {}; choose another with -o or \"output\"",
                    out.string(), ec.message()));
  const std::filesystem::path file = out / ".sherd.lock";
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw OutputError(fmt::format(
        "cannot write in the output folder {}: {}; choose another with -o or \"output\"",
        out.string(), std::strerror(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char buf[32] = {};
    const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    const std::string pid = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "?";
    ::close(fd_);
    fd_ = -1;
    throw InputError(fmt::format(
        "{} is in use by PID {} (another sherd run): wait for it to finish, or give this "
        "run another output folder with -o",
        out.string(), pid.substr(0, pid.find('\n'))));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
    // The lock holds without the PID; the message of a second run then says "?".
  }
}

RunLock::~RunLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

}  // namespace sherd
