// fix liquid/bridge: the liquid bookkeeping of cohesion liquid/bridge.
//
// Every bridge's volume lives in its contact's history (read by the cohesion
// model for the force); every grain's free liquid (film) lives here, per
// atom. Each step, after the forces, this fix ruptures bridges stretched past
// s_c and hands their liquid to the grains' other bridges, forms bridges at
// new contacts, and (mu > 0) lets liquid flow between bridges of a grain
// (model M2, migration), or sets all bridges to one Laplace pressure (model
// M1, suction). doc/physics.md sections 3 and 5; doc/fix_liquid_bridge.md.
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
#include "ghost_image_provider.h"
#include "liquid_bridge_contact.h"
#include "step_contacts.h"

namespace liquid {

/// The rupture events of one grain end in a step, a view of its row of the
/// per-grain buffer: a count, then per event the unit vector towards the
/// ruptured bridge and the half volume it left.
class GrainEvents {
 public:
  static const int kMax = 4;                  // ruptures per grain per step kept apart
  static const int kStride = 4 * kMax + 1;    // doubles per grain
  static int direction_offset(int k) { return 1 + 4 * k; }

  explicit GrainEvents(double* row) : row_(row) {}
  int count() const { return static_cast<int>(row_[0]); }
  bool any() const { return row_[0] > 0.0; }
  const double* direction(int k) const { return row_ + direction_offset(k); }
  double half_volume(int k) const { return row_[direction_offset(k) + 3]; }
  void clear() { row_[0] = 0.0; }
  /// A further event; beyond kMax (rare) merged into the last one, which
  /// still conserves the liquid.
  void record(const double direction[3], double half_volume) {
    const int k = count();
    if (k == kMax) {
      row_[direction_offset(k - 1) + 3] += half_volume;
      return;
    }
    for (int d = 0; d < 3; ++d) row_[direction_offset(k) + d] = direction[d];
    row_[direction_offset(k) + 3] = half_volume;
    row_[0] = k + 1;
  }

 private:
  double* row_;
};

}  // namespace liquid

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
  /// The neighbor contact_distance_factor that keeps every bridge up to
  /// max_bridge_volume in reach of the pair loop.
  double required_contact_distance_factor();

  /// Liquid per atom: film plus half of each bridge (compute liquid/atom).
  void liquid_per_atom(std::vector<double>& liquid);

  /// One row per bridge this processor owns (compute liquid/bridge/local).
  struct BridgeRow {
    int tag_i, tag_j;
    double point[3], volume, gap, pressure, force;
  };
  void bridge_rows(std::vector<BridgeRow>& rows);

  enum class Model { Migration, Suction };

  /// Drops what replaced or removed instances of this fix left for their
  /// successor in `lmp` (called when LIGGGHTS (re)creates its style tables,
  /// i.e. at start-up and after `clear`).
  static void forget_replaced_states(LAMMPS* lmp);

 private:
  // --- settings (see doc/fix_liquid_bridge.md) ---
  Model model_ = Model::Migration;
  double initial_volume_ = -1.0;   // volume of every initial bridge [m^3]
  double liquid_content_ = -1.0;   // or: liquid / solid volume of the group
  double formation_volume_ = -1.0; // volume of a newly formed bridge
  double max_bridge_volume_ = -1.0;
  double mu_ = 0.0;                // film-flow conductance [m^3/(Pa s)]
  int suction_every_ = 10;         // M1: solve for the pressure every N steps
  double insert_film_ = 0.0;       // film of a grain created after the start [m^3]
  double insert_content_ = 0.0;    // or: film / solid volume of such a grain
  std::string file_path_;          // `file PATH N`: the vector every N steps
  int file_every_ = 0;

  // --- connection to the pair style ---
  const liquid::LiquidBridgeContact* contact_ = nullptr;
  int volume_offset_ = -1;
  class PairGran* pair_ = nullptr;
  liquid::GhostImageProvider* images_ = nullptr;  // e.g. fix wedge/periodic
  double covered_gap_factor_ = 0.0;  // contact_distance_factor - 1
  double rmin_ = 0.0, rmax_ = 0.0;     // grain radii seen at the last init

  // --- state ---
  // Per atom, owned + ghost: the film; a grain created after the start
  // carries kPendingFilm until its film is set at the next rebuild.
  double* film_ = nullptr;
  // Per atom: the grain's ID as LIGGGHTS' contact history knows it (the ID
  // at the end of the last run), to follow delete_atoms' renumbering.
  int* history_tag_ = nullptr;
  bool initialized_ = false;
  double initial_total_ = 0.0;
  double ruptures_ = 0.0, formations_ = 0.0;
  double suction_pressure_ = 0.0;  // M1 Laplace pressure [Pa]
  long suction_evaluations_ = 0;   // M1: passes of the root find (LIQUID_FIX_STATS)
  // M1: the volumes of the root find's last pass (at trial_x_), set at the
  // root without another pass when that pass ran at it (trial_valid_).
  std::vector<double> trial_volumes_;
  std::vector<capillary::LaplaceTable::VolumeScan> trial_scans_;  // per contact, one solve
  double trial_x_ = 0.0;
  bool trial_valid_ = false;
  int table_nodes_at_init_ = 0;    // Young-Laplace nodes built by init (LIQUID_FIX_STATS)
  // The balance (doc, "Conservation"): liquid given to created grains,
  // liquid of grains that left or were deleted, bridges LIGGGHTS dropped.
  double added_ = 0.0, removed_ = 0.0, lost_bridges_ = 0.0;
  double setup_content_ = -1.0, setup_volume_ = -1.0;  // what initialised the liquid
  // Liquid and grains just before the last rebuild (or at the end of the
  // last run), to account for grains that are gone after it.
  bool before_valid_ = false;
  double before_total_ = 0.0, before_grains_ = 0.0;
  bool rebuild_pending_ = false;
  // A run is on: each bridge's volume lives in the neighbour list's contact
  // history; LIGGGHTS' per-grain copy of it is from the last rebuild.
  bool history_in_list_ = false;
  // Output file (rank 0).
  FILE* file_ = nullptr;
  std::string adopted_file_path_;  // file of the fix this one replaced
  bool file_append_ = false;       // continue the file (replaced fix, restart)
  bool file_opened_ = false;
  bigint last_written_step_ = -1;

  // Per-grain scratch for the parallel pattern (doc/physics.md section 5).
  using GrainEvents = liquid::GrainEvents;
  static const int kMaxEvents = GrainEvents::kMax;
  static const int kEventStride = GrainEvents::kStride;
  std::vector<double> events_;       // per grain: a GrainEvents row
  GrainEvents events(int g) { return GrainEvents(&events_[g * kEventStride]); }
  std::vector<double> weight_sums_;  // per grain and event: sum of weights
  std::vector<double> formation_;    // per grain: supply per new bridge, draw fraction
  std::vector<double> pressure_sums_;// per grain: sum of P, number of bridges
  std::vector<double> new_count_;    // per owned grain: new contacts this step
  std::vector<double> bridge_sum_;   // per owned grain: liquid in its bridges
  enum class CommStage { Film, Events, Weights, Formation, Pressure };
  CommStage comm_stage_ = CommStage::Film;

  void parse_arguments(int narg, char** arg);
  [[noreturn]] void fail_all(const char* message);
  void store_history_with_grains();
  [[noreturn]] void fail_one(const char* message);
  void adopt_state_of_replaced_fix();
  void warn_if_setup_changed();
  void measure_before_rebuild();
  std::vector<double> global_state() const;
  void set_global_state(const double* state, int n);
  void remap_history_partners();
  void reconcile_after_rebuild();
  double pending_film(int i) const;
  double balance_reference() const;
  void open_file(bool append);
  void write_file_row();
  void vector_values(double* values);
  void report_out_of_reach(double volume, double rupture_distance);
  void check_setup_prerequisites();
  int built_table_nodes() const;
  void initialise_bridges();
  void check_bridges_in_reach();
  void check_film_flow_stability();
  void migration_step();
  void suction_step(bool solve);
  void find_ruptures_and_contacts(double counts[2]);
  void redistribute_ruptured_liquid();
  void sum_bridges_per_grain();
  void formation_stage();
  void film_flow_stage();
  void resize_scratch();
  void forward(CommStage stage, int per_atom);
  double totals(double& in_bridges, double& in_films, double& nbridges,
                bool from_step_contacts = false);
  double grain_solid_volume_sum(double& ngrains);
  double solve_suction_pressure(double liquid_in_bridges);

  // One entry of the pair's neighbour list, with its geometry.
  using Contact = liquid::StepContact;
  // The bridged or touching contacts of this step (positions do not change
  // within post_force); the later stages walk only these. Filled by the
  // cohesion model during the pair loop (the list it owns), or by one pass
  // of this fix over the neighbour list where the pair loop's list does not
  // apply (setup, a step with a rebuild's reconciliation, no pair pass).
  liquid::StepContacts own_contacts_;              // until the model connects
  liquid::StepContacts* contacts_ = &own_contacts_;
  std::vector<Contact>& step_contacts() { return contacts_->list; }
  long pair_list_steps_ = 0, own_pass_steps_ = 0;  // where the lists came from (LIQUID_FIX_STATS)
  bool check_contacts_ = false;                    // LIQUID_FIX_CHECK_CONTACTS: compare both
  bool pair_list_usable_ = false;  // no volume changed since the pair loop (post_force)
  void check_pair_contacts();
  void collect_step_contacts();
  double bridge_pressure(Contact& c);
  double suction_volume(const Contact& c, double pressure, double* dvolume_dpressure,
                        capillary::LaplaceTable::VolumeScan* scan = nullptr);

  template <typename F>
  void for_each_contact(F&& visit, bool all_pairs = false);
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
