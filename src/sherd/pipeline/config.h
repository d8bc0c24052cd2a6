#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sherd/base/vec3.h"

namespace sherd {

//! One documented configuration key: its dotted name, default and meaning.
struct ConfigKey {
  std::string key;
  nlohmann::json default_value;
  std::string doc;
};

//! Every key sherd understands, with its default: the single source of truth
//! for parsing, `sherd config`, and the README's table.
const std::vector<ConfigKey>& config_keys();

//! The resolved configuration of one puzzle (defaults, then the file, then flags).
struct Config {
  std::filesystem::path base_dir;  //!< folder of the config file; relative paths start here
  nlohmann::json values;           //!< resolved tree, as written to out/NAME/puzzle.json

  //! Value at a dotted key ("pattern.pieces"), which must exist.
  const nlohmann::json& at(const std::string& dotted) const;
  std::string name() const { return at("name").get<std::string>(); }
  //! Absolute input and output paths.
  std::filesystem::path input() const;
  std::filesystem::path output() const;
};

//! Reads a puzzle.json, checks every key and value, applies `overrides`
//! (dotted key -> JSON text or plain string) and fills in defaults.
Config load_config(const std::filesystem::path& file,
                   const std::vector<std::pair<std::string, std::string>>& overrides = {});

//! The same from an in-memory JSON document (for tests and for re-runs).
Config resolve_config(const nlohmann::json& user, const std::filesystem::path& base_dir,
                      const std::string& source_name,
                      const std::vector<std::pair<std::string, std::string>>& overrides = {});

//! The defaults as one JSON document.
nlohmann::json default_config_json();

//! Key nearest to `key` among the known keys (edit distance), for "did you mean".
std::string nearest_config_key(const std::string& key);

}  // namespace sherd
