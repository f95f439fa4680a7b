// The settings of fix liquid/bridge: see fix_liquid_bridge_settings.h.
#include "fix_liquid_bridge_settings.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace liquid {

namespace {

// A keyword's number: all of `value` must be a finite number (no "1e-10x",
// "nan" or "inf"); false otherwise.
bool parse_finite(const std::string& value, double& v) {
  char* end = nullptr;
  v = strtod(value.c_str(), &end);
  return end != value.c_str() && *end == '\0' && std::isfinite(v);
}

double parse_positive(const std::string& keyword, const std::string& value) {
  double v = 0.0;
  if (!parse_finite(value, v) || !(v > 0.0))
    throw SettingsError(keyword + " needs a finite number > 0, got '" + value + "'");
  return v;
}

std::string known_keywords() {
  std::string names;
  for (const auto& k : LiquidBridgeSettings::keywords()) {
    if (!names.empty()) names += ", ";
    names += k.name;
  }
  return names;
}

}  // namespace

const std::vector<LiquidBridgeSettings::Keyword>& LiquidBridgeSettings::keywords() {
  static const std::vector<Keyword> table = {
      {"model", 1},          {"initial_volume", 1}, {"liquid_content", 1},
      {"formation_volume", 1}, {"max_bridge_volume", 1}, {"mu", 1},
      {"every", 1},          {"walls", 1},          {"insert_film", 1},
      {"insert_liquid_content", 1}, {"file", 2},    {"lost_bridges", 1},
      {"reach", 1}};
  return table;
}

std::vector<std::string> LiquidBridgeSettings::parse(const std::vector<std::string>& words) {
  std::vector<std::string> warnings, seen;
  bool every_given = false;
  for (size_t k = 0; k < words.size(); ++k) {
    const std::string& key = words[k];
    if (k + 1 >= words.size()) throw SettingsError("keyword '" + key + "' needs a value");
    if (std::find(seen.begin(), seen.end(), key) != seen.end())
      throw SettingsError("keyword '" + key + "' is given twice");
    const auto entry = std::find_if(keywords().begin(), keywords().end(),
                                    [&](const Keyword& kw) { return key == kw.name; });
    if (entry == keywords().end())
      throw SettingsError("unknown keyword '" + key + "' (known: " + known_keywords() + ")");
    seen.push_back(key);
    const std::string& value = words[++k];
    if (key == "model") {
      if (value == "migration") model = Model::Migration;
      else if (value == "suction") model = Model::Suction;
      else throw SettingsError("model must be 'migration' or 'suction', got '" + value + "'");
    } else if (key == "initial_volume") {
      initial_volume = parse_positive(key, value);
    } else if (key == "liquid_content") {
      liquid_content = parse_positive(key, value);
    } else if (key == "formation_volume") {
      formation_volume = parse_positive(key, value);
    } else if (key == "max_bridge_volume") {
      max_bridge_volume = parse_positive(key, value);
    } else if (key == "mu") {
      if (!parse_finite(value, mu) || mu < 0.0)
        throw SettingsError("mu needs a finite number >= 0, got '" + value + "'");
    } else if (key == "every") {
      // A whole number written any way strtod reads it: 10, 1e3 (= 1000), 20.0.
      double n = 0.0;
      if (!parse_finite(value, n) || n < 1.0 || n > 2147483647.0 || n != std::floor(n))
        throw SettingsError("every needs a whole number from 1 to 2147483647, got '" + value + "'");
      suction_every = static_cast<int>(n);
      every_given = true;
    } else if (key == "insert_film") {
      insert_film = parse_positive(key, value);
    } else if (key == "insert_liquid_content") {
      insert_content = parse_positive(key, value);
      if (insert_content >= 1.0)
        throw SettingsError("insert_liquid_content is a fraction of the grain's volume and must be < 1");
    } else if (key == "file") {
      if (k + 1 >= words.size()) throw SettingsError("file needs a path and a number of steps: file PATH N");
      file_path = value;
      const std::string& steps = words[++k];
      char* end = nullptr;
      const long every = strtol(steps.c_str(), &end, 10);
      if (end == steps.c_str() || *end != '\0' || every < 1 || every > 1000000000L)
        throw SettingsError("file needs a whole number of steps >= 1, got '" + steps + "'");
      file_every = static_cast<int>(every);
    } else if (key == "walls") {
      if (value != "hydrophobic")
        throw SettingsError("walls can only be 'hydrophobic' (no wall contact holds liquid, as in "
                            "the paper), got '" + value + "'");
    } else if (key == "lost_bridges") {
      if (value == "error") lost_bridges_fatal = true;
      else if (value == "warn") lost_bridges_fatal = false;
      else throw SettingsError("lost_bridges must be 'error' or 'warn', got '" + value + "'");
    } else if (key == "reach") {
      if (value == "auto") reach_mode = ReachMode::Auto;
      else if (value == "bridges") reach_mode = ReachMode::Bridges;
      else if (value == "max_bridge_volume") reach_mode = ReachMode::MaxBridgeVolume;
      else throw SettingsError("reach must be 'auto', 'bridges' or 'max_bridge_volume', got '" +
                               value + "'");
    }
  }
  if ((initial_volume > 0.0) == (liquid_content > 0.0))
    throw SettingsError("give exactly one of initial_volume or liquid_content");
  if (insert_film > 0.0 && insert_content > 0.0)
    throw SettingsError("give at most one of insert_film or insert_liquid_content");
  if (liquid_content >= 1.0)
    throw SettingsError("liquid_content is a fraction of the solid volume and must be < 1 "
                        "(pendular regime: about 0.001 to 0.05)");
  if (model == Model::Suction && mu > 0.0)
    throw SettingsError("mu (film flow between bridges) belongs to model migration; model "
                        "suction sets one pressure for all bridges and has no film flow: remove mu");
  if (model == Model::Migration && every_given)
    warnings.push_back("every applies to model suction only; ignored");
  return warnings;
}

}  // namespace liquid
