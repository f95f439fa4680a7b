// The keywords of fix liquid/bridge (src/fix_liquid_bridge_settings.h): the
// parser's defaults, values and errors, and the doc's keyword table
// (doc/fix_liquid_bridge.md) naming exactly the keywords the parser knows.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "fix_liquid_bridge_settings.h"

namespace {

using liquid::LiquidBridgeSettings;
using liquid::SettingsError;

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> w;
  for (std::string s; in >> s;) w.push_back(s);
  return w;
}

std::string error_of(const std::string& line) {
  LiquidBridgeSettings s;
  try {
    s.parse(words(line));
  } catch (const SettingsError& e) {
    return e.what();
  }
  return "";
}

TEST(FixSettings, Defaults) {
  LiquidBridgeSettings s;
  EXPECT_TRUE(s.parse(words("liquid_content 0.01")).empty());
  EXPECT_EQ(s.model, LiquidBridgeSettings::Model::Migration);
  EXPECT_EQ(s.liquid_content, 0.01);
  EXPECT_LT(s.initial_volume, 0.0);
  EXPECT_LT(s.formation_volume, 0.0);  // V0 / 20 once V0 is known
  EXPECT_LT(s.max_bridge_volume, 0.0);
  EXPECT_EQ(s.mu, 0.0);
  EXPECT_EQ(s.suction_every, 10);
  EXPECT_EQ(s.file_every, 0);
  EXPECT_TRUE(s.lost_bridges_fatal);
  EXPECT_EQ(s.reach_mode, LiquidBridgeSettings::ReachMode::Auto);
}

TEST(FixSettings, Values) {
  LiquidBridgeSettings s;
  s.parse(words("model suction initial_volume 2e-11 formation_volume 1e-12 max_bridge_volume 1e-10 "
                "every 1e3 insert_liquid_content 0.02 file out.txt 50 walls hydrophobic "
                "lost_bridges warn reach bridges"));
  EXPECT_EQ(s.model, LiquidBridgeSettings::Model::Suction);
  EXPECT_EQ(s.initial_volume, 2e-11);
  EXPECT_EQ(s.formation_volume, 1e-12);
  EXPECT_EQ(s.max_bridge_volume, 1e-10);
  EXPECT_EQ(s.suction_every, 1000);
  EXPECT_EQ(s.insert_content, 0.02);
  EXPECT_EQ(s.file_path, "out.txt");
  EXPECT_EQ(s.file_every, 50);
  EXPECT_FALSE(s.lost_bridges_fatal);
  EXPECT_EQ(s.reach_mode, LiquidBridgeSettings::ReachMode::Bridges);
  LiquidBridgeSettings m, a;
  m.parse(words("liquid_content 0.01 reach max_bridge_volume"));
  EXPECT_EQ(m.reach_mode, LiquidBridgeSettings::ReachMode::MaxBridgeVolume);
  a.parse(words("liquid_content 0.01 reach auto"));
  EXPECT_EQ(a.reach_mode, LiquidBridgeSettings::ReachMode::Auto);
}

TEST(FixSettings, EveryWarnsOnlyWhenGivenWithMigration) {
  LiquidBridgeSettings a, b, c;
  EXPECT_TRUE(a.parse(words("liquid_content 0.01")).empty());
  const auto w = b.parse(words("liquid_content 0.01 every 5"));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("every applies to model suction only"), std::string::npos);
  EXPECT_TRUE(c.parse(words("model suction liquid_content 0.01 every 5")).empty());
}

TEST(FixSettings, Errors) {
  EXPECT_NE(error_of("").find("exactly one of initial_volume or liquid_content"), std::string::npos);
  EXPECT_NE(error_of("liquid_content 0.01 initial_volume 1e-11").find("exactly one"), std::string::npos);
  EXPECT_NE(error_of("liquid_content 0.01 viscosity 3").find("unknown keyword 'viscosity'"),
            std::string::npos);
  EXPECT_NE(error_of("liquid_content").find("needs a value"), std::string::npos);
  EXPECT_NE(error_of("liquid_content 0.01 liquid_content 0.02").find("given twice"), std::string::npos);
  EXPECT_NE(error_of("liquid_content 1e-10x").find("finite number > 0"), std::string::npos);
  EXPECT_NE(error_of("liquid_content nan").find("finite number > 0"), std::string::npos);
  EXPECT_NE(error_of("liquid_content 1.5").find("must be < 1"), std::string::npos);
  EXPECT_NE(error_of("liquid_content 0.01 mu -1").find("mu needs"), std::string::npos);
  EXPECT_NE(error_of("liquid_content 0.01 model suction mu 1e-12").find("remove mu"), std::string::npos);
  EXPECT_NE(error_of("liquid_content 0.01 every 2.5").find("whole number"), std::string::npos);
  EXPECT_NE(error_of("liquid_content 0.01 file out.txt").find("file needs"), std::string::npos);
  EXPECT_NE(error_of("liquid_content 0.01 file out.txt 0").find("whole number of steps"), std::string::npos);
  EXPECT_NE(error_of("liquid_content 0.01 walls hydrophilic").find("hydrophobic"), std::string::npos);
  EXPECT_NE(error_of("liquid_content 0.01 lost_bridges ignore").find("'error' or 'warn'"),
            std::string::npos);
  EXPECT_NE(error_of("liquid_content 0.01 insert_film 1e-12 insert_liquid_content 0.01")
                .find("at most one"), std::string::npos);
  EXPECT_NE(error_of("liquid_content 0.01 model wet").find("model must be"), std::string::npos);
  EXPECT_NE(error_of("liquid_content 0.01 reach 2").find("'auto', 'bridges' or 'max_bridge_volume'"),
            std::string::npos);
}

// The doc's keyword table (the rows `| \`name\` | ...` under "## Syntax")
// and its "## Default" section.
TEST(FixSettings, TheDocTableNamesEveryKeyword) {
  std::ifstream in(std::string(LIQUID_DOC_DIR) + "/fix_liquid_bridge.md");
  ASSERT_TRUE(in) << "doc/fix_liquid_bridge.md not found";
  std::string line, section;
  std::set<std::string> documented;
  std::string defaults;
  const std::regex row("^\\| `([a-z_]+)` \\|");
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) section = line;
    std::smatch m;
    if (section == "## Syntax" && std::regex_search(line, m, row)) documented.insert(m[1]);
    if (section == "## Default") defaults += line + " ";
  }
  std::set<std::string> known;
  for (const auto& k : LiquidBridgeSettings::keywords()) known.insert(k.name);
  EXPECT_EQ(documented, known);
  // Every keyword with a default says it there.
  for (const char* k : {"model migration", "mu 0", "every 10", "walls hydrophobic",
                        "lost_bridges error", "formation_volume", "max_bridge_volume",
                        "reach auto"})
    EXPECT_NE(defaults.find(k), std::string::npos) << k;
  LiquidBridgeSettings s;
  s.parse(words("liquid_content 0.01"));
  EXPECT_EQ(s.suction_every, 10);
  EXPECT_EQ(s.mu, 0.0);
  EXPECT_TRUE(s.lost_bridges_fatal);
}

}  // namespace
