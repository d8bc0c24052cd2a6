#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sherd/base/vec3.h"

namespace sherd {

//! The values a key takes. Checked for every key when a configuration is
//! read; the message names the key and what to use.
struct KeyRule {
  enum class Kind {
    text,    //!< a string (a name, a path)
    flag,    //!< true or false
    number,  //!< a number in [lo, hi] (lo excluded when lo_open)
    whole,   //!< a whole number in [lo, hi]
    choice,  //!< one of `words`
    custom   //!< `accepts` decides; `expected` says what to use
  };
  Kind kind = Kind::text;
  double lo = -1e308, hi = 1e308;
  bool lo_open = false;
  std::string unit;  //!< " mm", " s", ... after the bounds in messages
  std::vector<std::string>
      words;  //!< choice: the words; number or whole: words taken instead ("auto")
  std::function<bool(const nlohmann::json&)> accepts;  //!< custom
  std::string expected;                                //!< custom: "must be ..."
};

//! One documented configuration key: its dotted name, default, meaning and rule.
struct ConfigKey {
  std::string key;
  nlohmann::json default_value;
  std::string doc;
  KeyRule rule;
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
