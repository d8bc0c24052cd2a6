#include "sherd/render/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

namespace sherd {
namespace {

std::string clock_text(double seconds) {
  auto s = static_cast<long>(seconds + 0.5);
  return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
                   : fmt::format("{}:{:02}", s / 60, s % 60);
}

}  // namespace

Progress::Progress(int total, std::function<void(const std::string&)> on_line)
    : total_(total), start_(std::chrono::steady_clock::now()), on_line_(std::move(on_line)) {
  tty_ = !on_line_ && ::isatty(STDERR_FILENO) != 0;
}

Progress::~Progress() { clear_bar(); }

void Progress::clear_bar() {
  if (bar_shown_) std::fputs("\r\033[K", stderr);
  bar_shown_ = false;
}

void Progress::print(const std::string& line) {
  if (on_line_) return on_line_(line);
  clear_bar();
  std::fprintf(stderr, "%s\n", line.c_str());
  if (tty_) tick(running_);
}

void Progress::finished(const std::string& text) {
  ++done_;
  print(fmt::format("[{}/{}] {}", done_, total_, text));
}

void Progress::note(const std::string& text) { print(text); }

void Progress::tick(const std::vector<std::string>& running) {
  auto now = std::chrono::steady_clock::now();
  bool changed = running != running_;
  running_ = running;
  if (!tty_ || total_ == 0) return;
  if (bar_shown_ && !changed && now - last_draw_ < std::chrono::milliseconds(250)) return;
  last_draw_ = now;
  double elapsed = std::chrono::duration<double>(now - start_).count();
  constexpr int width = 24;
  int filled = done_ * width / total_;
  std::string eta =
      done_ > 0 ? "ETA " + clock_text(elapsed / done_ * (total_ - done_)) : "ETA --:--";
  std::string names;
  for (const auto& n : running_) names += (names.empty() ? "" : " ") + n;
  if (names.size() > 40) names = names.substr(0, 37) + "...";
  std::fprintf(stderr, "\r\033[K[%s%s] %d/%d  %s  %s  %s",
               std::string(static_cast<size_t>(filled), '#').c_str(),
               std::string(static_cast<size_t>(width - filled), '.').c_str(), done_, total_,
               clock_text(elapsed).c_str(), eta.c_str(), names.c_str());
  std::fflush(stderr);
  bar_shown_ = true;
}

}  // namespace sherd
