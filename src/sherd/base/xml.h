#pragma once

#include <string>

namespace sherd {

//! Text made safe for XML and HTML content and attribute values (& < > " ').
std::string xml_escape(const std::string& text);

}  // namespace sherd
