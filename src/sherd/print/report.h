#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace sherd {

//! print.html from print.json: a top view of every plate, its time, filament
//! and supports, the totals, the bill of materials and the cost. One file,
//! no scripts, nothing fetched.
std::string print_html(const nlohmann::json& print_json);

}  // namespace sherd
