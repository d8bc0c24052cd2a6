#pragma once

#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace sherd {

//! Progress of a batch: plain lines ("[3/16] piece_03 rendered in 1.2 s"), or
//! on a terminal a bar with an ETA that the lines scroll above.
class Progress {
 public:
  //! total = jobs to run; on_line, if set, receives the lines instead of stderr.
  Progress(int total, std::function<void(const std::string&)> on_line);
  ~Progress();

  //! A job ended: prints "[done/total] text".
  void finished(const std::string& text);
  //! A line outside the count (start, warnings).
  void note(const std::string& text);
  //! Redraws the bar (no-op without a terminal) with the names now running.
  void tick(const std::vector<std::string>& running);

 private:
  void print(const std::string& line);
  void clear_bar();

  int total_;
  int done_ = 0;
  bool tty_ = false;
  bool bar_shown_ = false;
  std::vector<std::string> running_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  std::function<void(const std::string&)> on_line_;
};

}  // namespace sherd
