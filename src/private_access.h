// The one access shim of the package, for private members of LIGGGHTS 3.8
// that a package built outside LIGGGHTS cannot reach otherwise:
// - Modify::fix_map and Modify::compute_map, the tables the `fix` and
//   `compute` commands look styles up in. LIGGGHTS fills them from
//   style_fix.h / style_compute.h at compile time and offers no public way to
//   add to them.
// - FixContactHistory::partner_, the partner IDs of each grain's contact
//   history, which fix liquid/bridge renumbers after `delete_atoms` has
//   compressed the atom IDs (there is only a read accessor).
// - Settings::registerSetting<T>, the generic form behind registerOnOff /
//   registerDoubleSetting, needed for keywords with named choices
//   (`capillary_force willett`) of `cohesion liquid/bridge` (choice_setting.h).
//
// It is standards-conforming: access checking does not apply to the names
// used in an explicit template instantiation ([temp.spec]/6 in C++17), so
// instantiating PrivateMember with &Modify::fix_map is legal, and the friend
// function it defines hands the member pointer out. No layout assumption,
// no `#define private public`.
#pragma once

#include <map>
#include <string>

#include "fix_contact_history.h"
#include "modify.h"

namespace liquid {
namespace detail {

template <typename Tag, typename Tag::type Member>
struct PrivateMember {
  friend typename Tag::type member_pointer(Tag) { return Member; }
};

// Same types as Modify's private typedefs FixCreator / ComputeCreator.
using FixCreator = LAMMPS_NS::Fix* (*)(LAMMPS_NS::LAMMPS*, int, char**);
using ComputeCreator = LAMMPS_NS::Compute* (*)(LAMMPS_NS::LAMMPS*, int, int, char**);

struct ModifyFixMap {
  using type = std::map<std::string, FixCreator>* LAMMPS_NS::Modify::*;
  friend type member_pointer(ModifyFixMap);
};
struct ModifyComputeMap {
  using type = std::map<std::string, ComputeCreator>* LAMMPS_NS::Modify::*;
  friend type member_pointer(ModifyComputeMap);
};

struct ContactHistoryPartners {
  using type = int** LAMMPS_NS::FixContactHistory::*;
  friend type member_pointer(ContactHistoryPartners);
};

template struct PrivateMember<ModifyFixMap, &LAMMPS_NS::Modify::fix_map>;
template struct PrivateMember<ModifyComputeMap, &LAMMPS_NS::Modify::compute_map>;
template struct PrivateMember<ContactHistoryPartners, &LAMMPS_NS::FixContactHistory::partner_>;

inline std::map<std::string, FixCreator>& fix_map(LAMMPS_NS::Modify* modify) {
  return *(modify->*member_pointer(ModifyFixMap{}));
}
inline std::map<std::string, ComputeCreator>& compute_map(LAMMPS_NS::Modify* modify) {
  return *(modify->*member_pointer(ModifyComputeMap{}));
}

/// partners(history)[i][k]: the atom ID of grain i's k-th history partner.
inline int** history_partners(LAMMPS_NS::FixContactHistory* history) {
  return history->*member_pointer(ContactHistoryPartners{});
}

}  // namespace detail
}  // namespace liquid
