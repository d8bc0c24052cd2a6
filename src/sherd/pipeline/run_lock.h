#pragma once

#include <filesystem>

namespace sherd {

//! The output folder's lock, held for a whole command: a second sherd run into
//! the same folder refuses at once instead of mixing its files with the first
//! one's. An advisory lock on OUT/.sherd.lock (flock), so it is released when
//! the process ends, however it ends: no stale lock to delete by hand.
class RunLock {
 public:
  //! Creates the folder if needed and takes the lock. Throws OutputError when
  //! the folder cannot be created and InputError when another run holds it
  //! ("OUT is in use by PID n").
  explicit RunLock(const std::filesystem::path& out);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace sherd
