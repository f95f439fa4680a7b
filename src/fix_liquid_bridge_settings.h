// The settings of fix liquid/bridge: one struct, its keyword table and its
// parser (doc/fix_liquid_bridge.md, "Syntax" and "Default"). No LIGGGHTS:
// parse() throws SettingsError with the message the fix stops with;
// tests/capillary/test_fix_settings.cpp checks the parser and that the doc's
// keyword table names exactly these keywords.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace liquid {

class SettingsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LiquidBridgeSettings {
  enum class Model { Migration, Suction };

  Model model = Model::Migration;
  double initial_volume = -1.0;     // volume of every initial bridge [m^3]
  double liquid_content = -1.0;     // or: liquid / solid volume of the group
  double formation_volume = -1.0;   // volume of a newly formed bridge (-1: V0 / 20)
  double max_bridge_volume = -1.0;  // (-1: the default of required_contact_distance_factor)
  double mu = 0.0;                  // film-flow conductance [m^3/(Pa s)]
  int suction_every = 10;           // M1: solve for the pressure every N steps
  double insert_film = 0.0;         // film of a grain created after the start [m^3]
  double insert_content = 0.0;      // or: film / solid volume of such a grain
  std::string file_path;            // `file PATH N`: the vector every N steps
  int file_every = 0;
  bool lost_bridges_fatal = true;   // `lost_bridges error | warn`
  /// `reach auto | bridges | max_bridge_volume`: the neighbour lists reach the
  /// bridges present (Bridges) or every bridge up to max_bridge_volume
  /// (MaxBridgeVolume); Auto (the default) is Bridges unless a LIGGGHTS style
  /// that reads the same contact distance factor is defined
  /// (doc/fix_liquid_bridge.md, "Neighbour list").
  enum class ReachMode { Auto, Bridges, MaxBridgeVolume };
  ReachMode reach_mode = ReachMode::Auto;
  /// The `reach` value as the deck writes it.
  const char* reach_name() const {
    return reach_mode == ReachMode::Auto      ? "auto"
           : reach_mode == ReachMode::Bridges ? "bridges"
                                              : "max_bridge_volume";
  }

  /// One keyword of the table: its name and how many words follow it.
  struct Keyword {
    const char* name;
    int values;
  };
  static const std::vector<Keyword>& keywords();

  /// Parses `words` (the fix's arguments after `fix ID group liquid/bridge`).
  /// Returns the warnings to print; throws SettingsError on bad input.
  std::vector<std::string> parse(const std::vector<std::string>& words);
};

}  // namespace liquid
