// fix liquid/bridge: the liquid bookkeeping of cohesion liquid/bridge.
//
// Every bridge's volume lives in its contact's history (read by the cohesion
// model for the force); every grain's free liquid (film) lives here, per
// atom. Each step, after the forces, this fix ruptures bridges stretched past
// s_c and hands their liquid to the grains' other bridges, forms bridges at
// new contacts, and (mu > 0) lets liquid flow between bridges of a grain
// (model M2, migration), or sets all bridges to one Laplace pressure (model
// M1, suction). doc/physics.md sections 3 and 5; doc/fix_liquid_bridge.md.
//
// This class is the facade LIGGGHTS calls: its hooks and per-atom callbacks
// delegate to
//   fix_liquid_bridge_settings.h     the keywords, their parser and defaults
//   capillary/migration_stages.h     model M2 over the step's contacts
//   capillary/suction_stage.h        model M1
//   capillary/liquid_ledger.h        the liquid balance and the restart state
//   liquid_bookkeeping.h             the ledger's LIGGGHTS side (rebuilds, deletions)
//   liquid_contact_access.h          where LIGGGHTS keeps the bridges
//   liquid_exchange.h                ghosts, images and sums over the ranks
//   liquid_handover.h                the state a replaced fix leaves
#ifdef FIX_CLASS
// For LIGGGHTS' own style generation (source-tree build, Make.sh); the
// CMake build registers the style at start-up (package_styles.cpp).
FixStyle(liquid/bridge,FixLiquidBridge)
#else

#ifndef LMP_FIX_LIQUID_BRIDGE_H
#define LMP_FIX_LIQUID_BRIDGE_H

#include <cstdio>
#include <string>
#include <vector>

#include "fix.h"

#include "capillary/liquid_ledger.h"
#include "capillary/migration_stages.h"
#include "capillary/suction_stage.h"
#include "fix_liquid_bridge_settings.h"
#include "liquid_bookkeeping.h"
#include "liquid_bridge_contact.h"
#include "liquid_bridge_law.h"
#include "liquid_contact_access.h"
#include "liquid_exchange.h"
#include "liquid_neighbour_reach.h"
#include "liquid_output_file.h"
#include "step_contacts.h"

namespace LAMMPS_NS {

class FixLiquidBridge : public Fix {
 public:
  FixLiquidBridge(class LAMMPS*, int, char**);
  ~FixLiquidBridge();

  int setmask();
  void pre_delete(bool unfixflag);
  void init();
  void setup_pre_exchange();
  void setup(int);
  void pre_exchange();
  void post_force(int);
  void post_run();

  double compute_vector(int);
  double memory_usage();

  void grow_arrays(int);
  void copy_arrays(int, int, int);
  void set_arrays(int);
  int pack_exchange(int, double*);
  int unpack_exchange(int, double*);
  int pack_restart(int, double*);
  void unpack_restart(int, int);
  int size_restart(int);
  int maxsize_restart();
  void write_restart(FILE*);
  void restart(char*);

  int pack_comm(int, int*, double*, int, int*);
  void unpack_comm(int, int, double*);

  /// Called by the cohesion model at pair init (before this fix's init).
  void connect(const liquid::LiquidBridgeContact* contact, int volume_offset,
               liquid::StepContacts* pair_contacts);
  /// The cohesion model's contact list and force cache (nullptr before it
  /// connects), for the package's pair loop (granular_pair_liquid.h).
  liquid::StepContacts* pair_contacts() { return access_.pair_contacts(); }
  /// The neighbor contact_distance_factor that keeps every bridge up to
  /// max_bridge_volume in reach of the pair loop.
  double required_contact_distance_factor();
  /// The contact_distance_factor the rest of the deck set (neigh_modify,
  /// other models), seen before the cohesion model registers its own: the
  /// working reach never goes below it.
  void note_reach_floor(double contact_distance_factor);

  /// Liquid per atom: film plus half of each bridge (compute liquid/atom).
  void liquid_per_atom(std::vector<double>& liquid);

  /// One row per bridge this processor owns (compute liquid/bridge/local).
  struct BridgeRow {
    int tag_i, tag_j;
    double point[3], volume, gap, pressure, force;
  };
  void bridge_rows(std::vector<BridgeRow>& rows);

  using Model = liquid::LiquidBridgeSettings::Model;

  /// Drops what replaced or removed instances of this fix left for their
  /// successor in `lmp` (called when LIGGGHTS (re)creates its style tables,
  /// i.e. at start-up and after `clear`).
  static void forget_replaced_states(LAMMPS* lmp);

 private:
  using Contact = capillary::Contact;

  liquid::LiquidBridgeSettings settings_;  // doc/fix_liquid_bridge.md
  capillary::LiquidLedger ledger_;         // the balance, counters, restart state

  // --- connection to the pair style ---
  const liquid::LiquidBridgeContact* contact_ = nullptr;
  class PairGran* pair_ = nullptr;
  liquid::NeighbourReach reach_;  // the pair loop's reach (`reach`, "Neighbour list")

  // --- per atom (owned + ghost) ---
  // The film; a grain created after the start carries kPendingFilm until
  // its film is set at the next rebuild (liquid_bookkeeping.h).
  double* film_ = nullptr;
  // The grain's ID as LIGGGHTS' contact history knows it (the ID at the end
  // of the last run), to follow delete_atoms' renumbering.
  int* history_tag_ = nullptr;

  // --- the parts this facade delegates to ---
  liquid::ContactAccess access_;
  liquid::LiggghtsExchange exchange_;
  liquid::LiquidBridgeLaw law_;
  capillary::MigrationStages migration_;
  capillary::SuctionStage suction_;
  liquid::Bookkeeping bookkeeping_;

  bool rebuild_pending_ = false;   // pre_exchange saw a rebuild; reconcile at post_force
  bool pair_list_usable_ = false;  // no volume changed since the pair loop (post_force)
  bool check_contacts_ = false;    // LIQUID_FIX_CHECK_CONTACTS: compare both lists
  bool reach_follows_bridges_ = false;  // `reach`, resolved at every init
  int table_nodes_at_init_ = 0;    // Young-Laplace nodes built by init (LIQUID_FIX_STATS)
  // M2's formations on this rank since the ledger's count was last summed
  // (flush_formations): M2's step makes one sum over the ranks, not two.
  double formations_pending_ = 0.0;

  liquid::OutputFile output_;      // `file PATH N`
  std::string adopted_file_path_;  // file of the fix this one replaced

  void parse_arguments(int narg, char** arg);
  [[noreturn]] void fail_all(const char* message);
  [[noreturn]] void fail_one(const char* message);
  template <typename F>
  void run_stage(F&& stage);
  void adopt_state_of_replaced_fix();
  void check_adopted_state();
  void record_state_context();
  void check_history_layout();
  void warn_if_setup_changed();
  void refresh_history_tags();
  void write_output_if_due();
  void vector_values(double* values);
  void check_setup_prerequisites();
  int built_table_nodes() const;
  void initialise_bridges();
  void check_film_flow_stability();
  void migration_step();
  /// Adds every rank's pending formations to the ledger (collective: every
  /// caller runs on all ranks, as thermo, variables and restarts do).
  void flush_formations();
  void suction_step(bool solve);
  void collect_step_contacts();
  capillary::Grains grains();
  capillary::Reach reach() const;
  bool contact_distance_read_elsewhere() const;
  void set_working_reach(double volume);
  void widen_reach(double outgrown_volume);
  void report_lost_bridges(double lost_now);
};

}  // namespace LAMMPS_NS

namespace liquid {
/// Hands the contact physics and the history offset of the bridge volume to
/// fix liquid/bridge; stops with an ERROR if the deck has no such fix.
/// Called by cohesion liquid/bridge at pair init; defined in
/// fix_liquid_bridge.cpp.
void connect_fix_liquid_bridge(LAMMPS_NS::LAMMPS* lmp, const LiquidBridgeContact& contact,
                               int volume_history_offset, StepContacts* pair_contacts);
}  // namespace liquid

#endif
#endif
