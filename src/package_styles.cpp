// Every LIGGGHTS style the liquid-bridge package adds, in one place:
//
//   pair_style gran / fix wall/gran ... cohesion liquid/bridge
//                                      cohesion_model_liquid_bridge.h
//   fix liquid/bridge                  fix_liquid_bridge.{h,cpp}
//   compute liquid/atom                compute_liquid_atom.{h,cpp}
//   compute liquid/bridge/local        compute_liquid_bridge_local.{h,cpp}
//   fix wedge/periodic                 fix_wedge_periodic.{h,cpp}
//
// LIGGGHTS 3.8 compiles one pair class per combination of contact models
// (template GranStyle<normal, tangential, cohesion, rolling, surface>), so
// a new cohesion model is usable with exactly the combinations registered:
// register_gran_styles() in granular_styles_liquid.h. Fixes and computes go into Modify's style tables.
//
// `clear` (Input::clear: lmp->destroy(); lmp->create(); lmp->post_create())
// builds new style tables from LIGGGHTS' compiled-in lists, which do not
// know this package. The options were: drive the input from main() and
// re-register after each `clear` (but `clear` may come from an `include`d
// file, a `jump` loop or a variable command, all inside Input); replace the
// `clear` command (impossible: Input handles it before looking up commands);
// or run code whenever LIGGGHTS calls LAMMPS::post_create(). The last is the
// least fragile: libliggghts calls post_create() through its procedure
// linkage table, so a definition in the executable takes precedence (ELF
// symbol interposition, the mechanism behind replacing malloc). Ours runs
// LIGGGHTS' own post_create (looked up with dlsym(RTLD_NEXT)) and then, for
// an instance whose styles were registered before (so: after a `clear`),
// registers them again. At construction it leaves registration to main()
// (`-h` lists the styles as what that registration adds).
// doc/fix_liquid_bridge.md, "Restrictions"; tests/liggghts/test_workflows.py.
#include <dlfcn.h>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>

#include "fix_insert_stream.h"  // pair_gran_base.h needs it first
#include "contact_models.h"
#include "fix_wall_gran_base.h"
#include "pair_gran_base.h"

#include "lammps.h"
#include "modify.h"

#include "granular_styles_liquid.h"
#include "package_styles.h"
#include "private_access.h"

#include "compute_liquid_atom.h"
#include "compute_liquid_bridge_local.h"
#include "fix_liquid_bridge.h"
#include "fix_wedge_periodic.h"

namespace liquid {
namespace {

using namespace LIGGGHTS::ContactModels;

const char* const kCohesionModel = "liquid/bridge";

// The pair_style gran / fix wall/gran combinations of cohesion liquid/bridge,
// with the package's pair loop: granular_styles_liquid.h, shared with the
// source-tree build (source_tree_registration.cpp).
void register_cohesion_model() {
  Factory::instance().addCohesionModel(kCohesionModel, COHESION_LIQUID_BRIDGE);
  register_gran_styles();
}

// LAMMPS instances whose construction ran our post_create().
std::set<const LAMMPS_NS::LAMMPS*>& post_created_instances() {
  static std::set<const LAMMPS_NS::LAMMPS*> instances;
  return instances;
}

// LAMMPS instances register_package_styles() has seen.
std::set<const LAMMPS_NS::LAMMPS*>& registered_instances() {
  static std::set<const LAMMPS_NS::LAMMPS*> instances;
  return instances;
}

template <typename T>
LAMMPS_NS::Fix* create_fix(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) {
  return new T(lmp, narg, arg);
}
template <typename T>
LAMMPS_NS::Compute* create_compute(LAMMPS_NS::LAMMPS* lmp, int iarg, int narg, char** arg) {
  return new T(lmp, iarg, narg, arg);
}

// The package's fix and compute styles: one line each.
struct FixStyle {
  const char* name;
  detail::FixCreator create;
};
struct ComputeStyle {
  const char* name;
  detail::ComputeCreator create;
};
const FixStyle kFixStyles[] = {
    {"liquid/bridge", &create_fix<LAMMPS_NS::FixLiquidBridge>},
    {"wedge/periodic", &create_fix<LAMMPS_NS::FixWedgePeriodic>},
};
const ComputeStyle kComputeStyles[] = {
    {"liquid/atom", &create_compute<LAMMPS_NS::ComputeLiquidAtom>},
    {"liquid/bridge/local", &create_compute<LAMMPS_NS::ComputeLiquidBridgeLocal>},
};

}  // namespace

void register_package_styles(LAMMPS_NS::LAMMPS* lmp) {
  static const bool models_registered = (register_cohesion_model(), true);
  (void)models_registered;
  // New style tables: a new Modify, so no fix of the old one is replaced.
  LAMMPS_NS::FixLiquidBridge::forget_replaced_states(lmp);
  registered_instances().insert(lmp);

  auto& fixes = detail::fix_map(lmp->modify);
  for (const auto& style : kFixStyles) fixes[style.name] = style.create;
  auto& computes = detail::compute_map(lmp->modify);
  for (const auto& style : kComputeStyles) computes[style.name] = style.create;
}

bool post_create_interposed(const LAMMPS_NS::LAMMPS* lmp) {
  return post_created_instances().count(lmp) > 0;
}

const PackageStyleNames& package_style_names() {
  static const PackageStyleNames names = [] {
    PackageStyleNames n;
    n.cohesion_models.push_back(kCohesionModel);
    for (const auto& style : kFixStyles) n.fixes.push_back(style.name);
    for (const auto& style : kComputeStyles) n.computes.push_back(style.name);
    return n;
  }();
  return names;
}

}  // namespace liquid

// See the top of this file: runs at construction and after every `clear`.
void LAMMPS_NS::LAMMPS::post_create() {
  using PostCreate = void (*)(LAMMPS_NS::LAMMPS*);
  static const PostCreate liggghts_post_create = reinterpret_cast<PostCreate>(
      dlsym(RTLD_NEXT, "_ZN9LAMMPS_NS6LAMMPS11post_createEv"));
  if (!liggghts_post_create) {
    fprintf(stderr, "ERROR: liggghts-liquid: LIGGGHTS' LAMMPS::post_create not found (%s)\n",
            dlerror());
    exit(1);
  }
  liggghts_post_create(this);
  liquid::post_created_instances().insert(this);
  if (liquid::registered_instances().count(this)) liquid::register_package_styles(this);
}
