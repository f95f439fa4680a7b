// The pair_style gran / fix wall/gran model combinations of `cohesion
// liquid/bridge`, and their registration with LIGGGHTS' pair and wall
// factories: one list and one registration for both builds.
//
//   route 1 (CMake, liggghts-liquid): package_styles.cpp calls
//     register_gran_styles() at start-up, from register_package_styles();
//   route 2 (LIGGGHTS source tree, make auto): source_tree_registration.cpp
//     calls it from a static initialiser (before main), and the
//     combinations are deliberately left out of LIGGGHTS' own list
//     (style_contact_model.h), so that LIGGGHTS' RegisterGranularStyles,
//     which runs in every LAMMPS constructor, does not register them again
//     over ours. doc/source_tree_build.md, "How the pair loop is registered".
//
// The pair entry creates the package's loop (granular_pair_liquid.h), or
// LIGGGHTS' own loop with LIQUID_PAIR_LOOP=liggghts in the environment (read
// at each pair_style, so the tests can compare the two in one executable).
// The wall entry is LIGGGHTS' wall loop over the same contact model.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "fix_insert_stream.h"  // pair_gran_base.h needs it first
#include "contact_models.h"
#include "fix_wall_gran_base.h"
#include "granular_pair_style.h"
#include "granular_wall.h"
#include "pair_gran_base.h"

#include "cohesion_model_liquid_bridge.h"
#include "granular_pair_liquid.h"

namespace liquid {

// LIQUID_PAIR_LOOP=liggghts: LIGGGHTS' own pair loop for these combinations.
inline bool use_liggghts_pair_loop() {
  const char* loop = getenv("LIQUID_PAIR_LOOP");
  return loop && strcmp(loop, "liggghts") == 0;
}

template <int Normal, int Tangential, int Rolling>
struct GranVariant {
  typedef LIGGGHTS::ContactModels::GranStyle<Normal, Tangential,
                                             LIGGGHTS::ContactModels::COHESION_LIQUID_BRIDGE,
                                             Rolling, LIGGGHTS::ContactModels::SURFACE_DEFAULT>
      Style;
  typedef LIGGGHTS::ContactModels::ContactModel<Style> Model;

  static LIGGGHTS::PairStyles::IGranularPairStyle* create_pair(LAMMPS_NS::LAMMPS* lmp,
                                                                LAMMPS_NS::PairGran* parent,
                                                                int64_t hash) {
    if (use_liggghts_pair_loop())
      return new LIGGGHTS::PairStyles::Granular<Model>(lmp, parent, hash);
    return new LiquidGranularPair<Style>(lmp, parent, hash);
  }
  static LIGGGHTS::Walls::IGranularWall* create_wall(LAMMPS_NS::LAMMPS* lmp,
                                                     LAMMPS_NS::FixWallGran* parent,
                                                     int64_t hash) {
    return new LIGGGHTS::Walls::Granular<Model>(lmp, parent, hash);
  }
  static void add() {
    LIGGGHTS::PairStyles::Factory::instance().addStyle("gran", Style::HASHCODE, &create_pair);
    LIGGGHTS::Walls::Factory::instance().addStyle("gran", Style::HASHCODE, &create_wall);
  }
};

template <int Normal, int Tangential>
void register_rolling_variants() {
  using namespace LIGGGHTS::ContactModels;
  GranVariant<Normal, Tangential, ROLLING_OFF>::add();
  GranVariant<Normal, Tangential, ROLLING_EPSD2>::add();
  GranVariant<Normal, Tangential, ROLLING_CDT>::add();
}

// THE list of combinations `cohesion liquid/bridge` can be used with (12):
// model hooke | hertz, tangential history | no_history,
// rolling_friction off | epsd2 | cdt, surface default.
// A combination added here is registered by both builds (and needs no
// whitelist line in a LIGGGHTS source tree: it must not have one).
inline void register_gran_styles() {
  using namespace LIGGGHTS::ContactModels;
  register_rolling_variants<HOOKE, TANGENTIAL_HISTORY>();
  register_rolling_variants<HOOKE, TANGENTIAL_NO_HISTORY>();
  register_rolling_variants<HERTZ, TANGENTIAL_HISTORY>();
  register_rolling_variants<HERTZ, TANGENTIAL_NO_HISTORY>();
}

}  // namespace liquid
