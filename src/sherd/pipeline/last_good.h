#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>

namespace sherd {

//! The last good output of a build, kept until the build that replaces it has
//! passed verify. Every stage writes each file beside it and renames it into
//! place, so it never changes a file's bytes in place; a hard link of every
//! file of a good output (OUT/.sherd-last-good/, no copy, no space) therefore
//! keeps the old bytes while the new build replaces them. A build that fails,
//! is stopped, or dies (the next build finds the links) gets them back: the
//! folder is again as the last good build left it, but for this run's logs
//! (logs/*.log, which say what went wrong).
class LastGoodOutput {
 public:
  using Say = std::function<void(const std::string&)>;
  //! Puts back what a build that died left (a snapshot found), then keeps the
  //! folder's files when its manifest.json says the puzzle passed verify.
  LastGoodOutput(const std::filesystem::path& out, Say say);
  //! Not committed: the files are put back.
  ~LastGoodOutput();
  LastGoodOutput(const LastGoodOutput&) = delete;
  LastGoodOutput& operator=(const LastGoodOutput&) = delete;

  //! What a build that died left kept (OUT/.sherd-last-good/, and no run
  //! holds the folder's lock: call with it held) is put back; true when there
  //! was any. Every command that takes the lock does this first.
  static bool put_back_after_dead_build(const std::filesystem::path& out, const Say& say);

  //! The new output passed: the kept files are let go.
  void commit();
  //! Puts the kept files back now; true when there were any.
  bool restore();

 private:
  LastGoodOutput(const std::filesystem::path& out, Say say, std::nullptr_t);  // keeps nothing
  bool restore_held();  // with cancel::file_mutex() held
  std::filesystem::path out_, kept_;
  Say say_;
  bool active_ = false;
  int backstop_ = -1;
};

//! Removes the half-written files (*.tmp*) a stopped run left in an output folder.
void remove_temporaries(const std::filesystem::path& out);

//! Files of an output folder that a build's rollback leaves as they are: the
//! run lock, the kept files themselves, and the logs of the run.
bool outside_rollback(const std::filesystem::path& relative);

}  // namespace sherd
