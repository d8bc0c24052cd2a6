#include "sherd/pipeline/last_good.h"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <vector>

#include "sherd/base/cancel.h"

namespace sherd {
namespace {

namespace fs = std::filesystem;

constexpr const char* kKept = ".sherd-last-good";

bool passed(const fs::path& manifest) {
  std::ifstream in(manifest);
  if (!in) return false;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  return j.is_object() && j.value("ok", false);
}

// Every file under root (relative paths), but those the rollback leaves alone.
std::vector<fs::path> files_under(const fs::path& root) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(root, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    const fs::path rel = it->path().lexically_relative(root);
    if (it->is_directory() && *rel.begin() == kKept) {
      it.disable_recursion_pending();
      continue;
    }
    if (!it->is_directory() && !outside_rollback(rel)) files.push_back(rel);
  }
  return files;
}

}  // namespace

void remove_temporaries(const fs::path& out) {
  std::error_code ec;
  std::vector<fs::path> temporaries;
  for (auto it = fs::recursive_directory_iterator(out, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    if (it->is_directory() && it->path().filename() == kKept) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file() && it->path().filename().string().find(".tmp") != std::string::npos)
      temporaries.push_back(it->path());
  }
  for (const fs::path& p : temporaries) fs::remove(p, ec);
}

bool outside_rollback(const fs::path& rel) {
  const std::string first = rel.begin()->string();
  if (first == kKept || first == std::string(kKept) + ".new" || rel == ".sherd.lock") return true;
  return first == "logs" && rel.extension() == ".log";
}

bool LastGoodOutput::put_back_after_dead_build(const fs::path& out, const Say& say) {
  std::error_code ec;
  fs::remove_all(out / (std::string(kKept) + ".new"), ec);
  if (!fs::is_directory(out / kKept)) return false;
  LastGoodOutput left(out, say, nullptr);
  left.active_ = true;
  if (!left.restore()) return false;
  say(
      fmt::format("sherd: an earlier build into {} stopped before it finished: its last good "
                  "output is put back first",
                  out.string()));
  return true;
}

LastGoodOutput::LastGoodOutput(const fs::path& out, Say say, std::nullptr_t)
    : out_(out), kept_(out / kKept), say_(std::move(say)) {}

LastGoodOutput::LastGoodOutput(const fs::path& out, Say say)
    : out_(out), kept_(out / kKept), say_(std::move(say)) {
  std::error_code ec;
  put_back_after_dead_build(out_, say_);
  if (!passed(out_ / "manifest.json")) return;
  // Links made under a temporary name and renamed: a build that dies while
  // they are made leaves no half set that would be put back.
  const fs::path making = out_ / (std::string(kKept) + ".new");
  for (const fs::path& rel : files_under(out_)) {
    fs::create_directories((making / rel).parent_path(), ec);
    fs::create_hard_link(out_ / rel, making / rel, ec);
    if (ec) {  // a file system without hard links: a copy, with its time (render's up-to-date test)
      fs::copy_file(out_ / rel, making / rel, fs::copy_options::overwrite_existing, ec);
      if (!ec) fs::last_write_time(making / rel, fs::last_write_time(out_ / rel), ec);
      if (ec) {
        say_(
            fmt::format("build: note: the last good output cannot be kept ({}: {}); a failed "
                        "build may leave it changed",
                        rel.string(), ec.message()));
        fs::remove_all(making, ec);
        return;
      }
    }
  }
  fs::rename(making, kept_, ec);
  active_ = !ec;
  // A stop that no stage saw in time puts the good output back from the backstop.
  if (active_) backstop_ = cancel::on_backstop(cancel::Step::PutBack, [this] { restore_held(); });
}

LastGoodOutput::~LastGoodOutput() {
  if (backstop_ >= 0) cancel::remove_backstop(backstop_);
  try {
    if (active_ && restore())
      say_(
          "build: the output folder is back to its last good build (this run's logs are in "
          "logs/)");
  } catch (...) {
  }
}

void LastGoodOutput::commit() {
  std::lock_guard held(cancel::file_mutex());
  std::error_code ec;
  fs::remove_all(kept_, ec);
  active_ = false;
}

bool LastGoodOutput::restore() {
  std::lock_guard held(cancel::file_mutex());
  return restore_held();
}

bool LastGoodOutput::restore_held() {
  if (!active_) return false;
  active_ = false;
  std::error_code ec;
  const std::vector<fs::path> kept = files_under(kept_);
  const std::set<fs::path> keep(kept.begin(), kept.end());
  // What this run made and the good output did not have goes; then the good files come back.
  std::set<fs::path> dirs;
  for (const fs::path& rel : files_under(out_)) {
    if (!keep.count(rel)) fs::remove(out_ / rel, ec);
    for (fs::path d = rel.parent_path(); !d.empty(); d = d.parent_path()) dirs.insert(d);
  }
  for (const fs::path& rel : kept) {
    fs::create_directories((out_ / rel).parent_path(), ec);
    fs::rename(kept_ / rel, out_ / rel, ec);
  }
  for (auto d = dirs.rbegin(); d != dirs.rend(); ++d)
    if (!fs::exists(kept_ / *d) && fs::is_empty(out_ / *d, ec)) fs::remove(out_ / *d, ec);
  fs::remove_all(kept_, ec);
  return true;
}

}  // namespace sherd
