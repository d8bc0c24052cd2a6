#pragma once

#include <filesystem>
#include <string>

namespace sherd {

//! Why an engine's output file cannot be used ("" if it can): missing, empty,
//! or for .stl a binary size that does not match its count / ASCII without endsolid.
std::string output_problem(const std::filesystem::path& file);

//! Removes temp (NAME.tmp.stl) and anything the engine left beside it (NAME.tmp.stl.part).
void remove_temp_files(const std::filesystem::path& temp);

//! The line of an engine's output that best says why it failed (ERROR lines first).
std::string failure_line(const std::string& output);

}  // namespace sherd
