#include "sherd/render/job_files.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <vector>

namespace sherd {
namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string trim(const std::string& s) {
  auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

}  // namespace

std::string output_problem(const fs::path& file) {
  std::error_code ec;
  auto size = fs::file_size(file, ec);
  if (ec) return "the engine wrote no output";
  if (size == 0) return "the engine wrote an empty output";
  if (lower(file.extension().string()) != ".stl") return "";
  std::ifstream in(file, std::ios::binary);
  std::vector<char> head(std::min<std::uintmax_t>(size, 84));
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  if (size >= 84) {
    std::uint32_t n = 0;
    for (int i = 3; i >= 0; --i)
      n = (n << 8) | static_cast<unsigned char>(head[80 + static_cast<size_t>(i)]);
    if (84 + 50 * static_cast<std::uintmax_t>(n) == size) return "";
  }
  if (std::string(head.begin(), head.end()).rfind("solid", 0) == 0) {
    std::uintmax_t tail_size = std::min<std::uintmax_t>(size, 512);
    std::string tail(tail_size, '\0');
    in.clear();
    in.seekg(static_cast<std::streamoff>(size - tail_size));
    in.read(tail.data(), static_cast<std::streamsize>(tail_size));
    if (tail.find("endsolid") != std::string::npos) return "";
  }
  return fmt::format("the engine wrote a truncated or malformed STL ({} bytes)", size);
}

void remove_temp_files(const fs::path& temp) {
  std::error_code ec;
  fs::remove(temp, ec);
  const std::string prefix = temp.filename().string();
  for (const auto& entry :
       fs::directory_iterator(temp.parent_path().empty() ? "." : temp.parent_path(), ec)) {
    if (entry.path().filename().string().rfind(prefix, 0) == 0) fs::remove(entry.path(), ec);
  }
}

std::string failure_line(const std::string& output) {
  std::vector<std::string> lines;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) {
    line = trim(line);
    if (!line.empty()) lines.push_back(line);
  }
  auto pick = [&]() -> std::string {
    for (auto it = lines.rbegin(); it != lines.rend(); ++it)
      if (it->find("ERROR") != std::string::npos) return *it;
    for (auto it = lines.rbegin(); it != lines.rend(); ++it)
      if (lower(*it).find("error") != std::string::npos) return *it;
    return lines.empty() ? "" : lines.back();
  };
  std::string line = pick();
  if (line.size() > 200) line = line.substr(0, 197) + "...";
  return line;
}

}  // namespace sherd
