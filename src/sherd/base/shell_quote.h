#pragma once

#include <string>

namespace sherd {

//! `word` as one POSIX shell word: unchanged when it is plain, else in single quotes.
std::string shell_quote(const std::string& word);

}  // namespace sherd
