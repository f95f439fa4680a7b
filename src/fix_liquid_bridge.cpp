// fix liquid/bridge: see fix_liquid_bridge.h and doc/fix_liquid_bridge.md.
//
// The facade: LIGGGHTS' hooks and per-atom callbacks, each delegating to the
// rules (capillary/), the ledger, the contact access and the exchange. The
// parallel pattern of every stage is doc/physics.md section 5.
#include "fix_liquid_bridge.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <utility>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_particledistribution_discrete.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "pair_gran.h"
#include "update.h"

#include "capillary/liquid_balance.h"
#include "capillary/migration.h"
#include "ghost_image_provider.h"
#include "liquid_handover.h"

using namespace LAMMPS_NS;
using namespace FixConst;
using liquid::film_value;
using liquid::kPendingFilm;

namespace {

enum VectorEntry {
  TOTAL_LIQUID = 0, BRIDGE_LIQUID, FILM_LIQUID, BRIDGE_COUNT, RUPTURES, FORMATIONS,
  BALANCE, SUCTION_PRESSURE, ADDED, REMOVED, LOST_BRIDGES, VECTOR_SIZE
};
// Column names of `file` (doc/fix_liquid_bridge.md, "Output"), in vector order.
const char* const kColumnNames[VECTOR_SIZE] = {
  "total_liquid", "bridge_liquid", "film_liquid", "bridges", "ruptures", "formations",
  "balance", "suction_pressure", "added", "removed", "lost_bridges"};

void print_note(LAMMPS* lmp, const char* msg) {
  if (lmp->comm->me != 0) return;
  if (lmp->screen) fputs(msg, lmp->screen);
  if (lmp->logfile) fputs(msg, lmp->logfile);
}

}  // namespace

/* ---------------------------------------------------------------------- */

FixLiquidBridge::FixLiquidBridge(LAMMPS* lmp, int narg, char** arg)
    : Fix(lmp, narg, arg),
      exchange_(this, lmp->comm, lmp->world),
      migration_(law_, exchange_),
      suction_(law_, exchange_),
      bookkeeping_(lmp, ledger_, access_, exchange_, settings_) {
  if (!atom->radius_flag || !atom->tag_enable)
    error->fix_error(FLERR, this, "requires atom_style granular (radii and atom IDs)");
  parse_arguments(narg, arg);
  bookkeeping_.set_group(groupbit);

  vector_flag = 1;
  size_vector = VECTOR_SIZE;
  global_freq = 1;
  extvector = 0;
  restart_global = 1;
  restart_peratom = 1;
  comm_forward = liquid::LiggghtsExchange::comm_forward();
  create_attribute = 1;  // set_arrays() for grains created later
  // ... but not for every grain at this fix's first setup (Modify::setup
  // does that for a new fix): the films are set up by initialise_bridges()
  // or taken from the fix this one replaces.
  just_created = 0;

  grow_arrays(atom->nmax);
  atom->add_callback(0);
  atom->add_callback(1);
  for (int i = 0; i < atom->nlocal; ++i) film_[i] = 0.0;
  refresh_history_tags();
  adopt_state_of_replaced_fix();
  // The file opens at its first row: by then restart() may have said that
  // this run continues an earlier one (append to its file, not truncate it).
  output_.configure(settings_.file_path, settings_.file_every);
  if (!settings_.file_path.empty() && settings_.file_path == adopted_file_path_)
    output_.append_to_earlier_run();
}

FixLiquidBridge::~FixLiquidBridge() {
  atom->delete_callback(id, 0);
  atom->delete_callback(id, 1);
  memory->destroy(film_);
  memory->destroy(history_tag_);
}

void FixLiquidBridge::fail_all(const char* message) {
  error->fix_error(FLERR, this, message);
  exit(1);  // not reached
}

// For a condition only some processors see (LIGGGHTS' error->one), worded
// as error->fix_error words it.
void FixLiquidBridge::fail_one(const char* message) {
  char msg[640];
  snprintf(msg, sizeof msg, "Fix %s (id %s): %s", style, id, message);
  error->one(FLERR, msg);
  exit(1);  // not reached
}

// Runs a part that reports what it cannot go on from as a StageError.
template <typename F>
void FixLiquidBridge::run_stage(F&& stage) {
  try {
    stage();
  } catch (const capillary::StageError& e) {
    if (e.collective) fail_all(e.what());
    fail_one(e.what());
  }
}

void FixLiquidBridge::parse_arguments(int narg, char** arg) {
  // One fix holds all the liquid of the bridges (the cohesion model connects
  // to the first one); redefining it under the same ID replaces it.
  for (int f = 0; f < modify->nfix; ++f)
    if (modify->fix[f] && strcmp(modify->fix[f]->style, style) == 0 &&
        strcmp(modify->fix[f]->id, id) != 0) {
      char msg[512];
      snprintf(msg, sizeof msg,
               "a fix liquid/bridge (id %s) exists already; only one may hold the liquid "
               "(redefine it with the same ID to change settings)", modify->fix[f]->id);
      error->fix_error(FLERR, this, msg);
    }
  // The bridge bookkeeping needs each pair once per owner (doc/physics.md
  // section 5): LIGGGHTS' granular pair styles need newton off anyway.
  if (force->newton_pair)
    error->fix_error(FLERR, this, "requires newton off (the granular default); remove 'newton on'");
  std::vector<std::string> warnings;
  try {
    warnings = settings_.parse(std::vector<std::string>(arg + 3, arg + narg));
  } catch (const liquid::SettingsError& e) {
    error->fix_error(FLERR, this, e.what());
  }
  for (const std::string& w : warnings)
    if (comm->me == 0) {
      char msg[512];
      snprintf(msg, sizeof msg, "Fix liquid/bridge (id %s): %s", id, w.c_str());
      error->warning(FLERR, msg);
    }
}

int FixLiquidBridge::setmask() { return POST_FORCE | PRE_EXCHANGE; }

/* ------------------- a fix replacing this one -------------------------- */

void FixLiquidBridge::pre_delete(bool unfixflag) {
  if (!unfixflag) return;  // LIGGGHTS is shutting down or clearing
  liquid::ReplacedState st;
  st.lmp = lmp;
  flush_formations();
  record_state_context();
  st.global = ledger_.state(settings_.formation_volume);
  st.before = ledger_.snapshot();
  st.last_written_step = output_.last_step();
  st.removed_at_step = update->ntimestep;
  st.file_path = settings_.file_path;
  const int nlocal = atom->nlocal;
  st.tags.assign(atom->tag, atom->tag + nlocal);
  st.history_tags.assign(history_tag_, history_tag_ + nlocal);
  st.films.assign(film_, film_ + nlocal);
  liquid::leave_replaced_state(std::move(st));
}

void FixLiquidBridge::forget_replaced_states(LAMMPS* lmp) { liquid::forget_replaced_state(lmp); }

void FixLiquidBridge::adopt_state_of_replaced_fix() {
  liquid::ReplacedState* st = nullptr;
  bigint removed = -1;
  switch (liquid::check_replaced_state(lmp, update->ntimestep, atom->tag, atom->nlocal, world, &st,
                                       &removed)) {
    case liquid::Handover::None: return;
    case liquid::Handover::Stale:
      if (comm->me == 0) {
        char msg[384];
        snprintf(msg, sizeof msg,
                 "Fix liquid/bridge (id %s): ignores the liquid of a fix liquid/bridge removed "
                 "at step " BIGINT_FORMAT " (the step is now " BIGINT_FORMAT ", e.g. after "
                 "clear): this fix starts afresh", id, removed, update->ntimestep);
        error->warning(FLERR, msg);
      }
      return;
    case liquid::Handover::AtomsChanged:
      fail_all("the atoms changed between `unfix` of the previous fix liquid/bridge and this "
               "one, so its liquid cannot be handed over; define the new fix right after "
               "unfix, or replace the fix in one step with a fix command of the same ID");
    case liquid::Handover::Ready: break;
  }
  const int nlocal = atom->nlocal;
  ledger_.set_state(st->global.data(), static_cast<int>(st->global.size()),
                    settings_.formation_volume);
  ledger_.restore(st->before);
  output_.set_last_step(st->last_written_step);
  adopted_file_path_ = st->file_path;
  for (int i = 0; i < nlocal; ++i) {
    film_[i] = st->films[i];
    history_tag_[i] = st->history_tags[i];
  }
  liquid::forget_replaced_state(lmp);
  check_adopted_state();
  char msg[256];
  snprintf(msg, sizeof msg,
           "fix liquid/bridge (id %s): keeps the liquid of the fix it replaces "
           "(bridges, films and counters); new settings apply from the next run\n", id);
  print_note(lmp, msg);
  warn_if_setup_changed();
}

// The liquid a state holds belongs to the group it was set up on: with
// another group the bridges of grains outside it would no longer be seen
// (their liquid lost from the balance), or grains without liquid would join.
void FixLiquidBridge::check_adopted_state() {
  if (!ledger_.initialized || ledger_.group < 0.0 || ledger_.group == igroup) return;
  const int was = static_cast<int>(ledger_.group);
  char msg[512];
  snprintf(msg, sizeof msg,
           "the liquid it continues was set up on group '%s', this fix is defined on group "
           "'%s': bridges outside the new group would be lost; define the fix on group '%s'",
           was >= 0 && was < group->ngroup && group->names[was] ? group->names[was] : "?",
           group->names[igroup],
           was >= 0 && was < group->ngroup && group->names[was] ? group->names[was] : "?");
  fail_all(msg);
}

// liquid_content / initial_volume only set up the liquid at the first run.
void FixLiquidBridge::warn_if_setup_changed() {
  if (!ledger_.initialized || comm->me != 0) return;
  const double content = settings_.liquid_content, volume = settings_.initial_volume;
  const double setup_content = ledger_.setup_content, setup_volume = ledger_.setup_volume;
  const bool content_changed = content > 0.0 && setup_content > 0.0 && content != setup_content;
  const bool volume_changed = volume > 0.0 && setup_volume > 0.0 && volume != setup_volume;
  const bool kind_changed = (content > 0.0 && setup_volume > 0.0) ||
                            (volume > 0.0 && setup_content > 0.0);
  if (!(content_changed || volume_changed || kind_changed)) return;
  char msg[512];
  snprintf(msg, sizeof msg,
           "Fix liquid/bridge (id %s): the liquid was set up with %s %g; it is kept as it is "
           "(liquid_content and initial_volume only set up the first run; inserted grains "
           "bring liquid with insert_film or insert_liquid_content)",
           id, setup_content > 0.0 ? "liquid_content" : "initial_volume",
           setup_content > 0.0 ? setup_content : setup_volume);
  error->warning(FLERR, msg);
}

// What the state's liquid was kept with: the model, and the contact
// history's layout (checked when a run continues from it: init).
void FixLiquidBridge::record_state_context() {
  ledger_.model = settings_.model == Model::Suction ? 1.0 : 0.0;
  if (!pair_) return;
  ledger_.history_values = access_.history_values();
  ledger_.volume_offset = access_.volume_offset();
}

// The bridges of a restart file (or of a replaced fix) sit in the contact
// history at the place its pair style gave them: a pair style with another
// history (e.g. tangential no_history instead of history) would read other
// values as bridge volumes.
void FixLiquidBridge::check_history_layout() {
  if (!ledger_.initialized || ledger_.history_values < 0.0) return;
  if (ledger_.history_values == access_.history_values() &&
      ledger_.volume_offset == access_.volume_offset())
    return;
  char msg[512];
  snprintf(msg, sizeof msg,
           "the liquid this run continues was stored with %.0f contact-history values per "
           "contact (bridge volume at %.0f), the pair style now has %d (at %d): use the "
           "pair_style line (model, tangential, rolling_friction) it was written with",
           ledger_.history_values, ledger_.volume_offset, access_.history_values(),
           access_.volume_offset());
  fail_all(msg);
}

void FixLiquidBridge::refresh_history_tags() {
  for (int i = 0; i < atom->nlocal; ++i) history_tag_[i] = atom->tag[i];
}

/* ------------------------- output file --------------------------------- */

// `file PATH N` (liquid_output_file.h): the row of this step, if due.
void FixLiquidBridge::write_output_if_due() {
  if (!output_.due(update->ntimestep)) return;
  int ok = output_.open_on_rank0(comm->me == 0, kColumnNames, VECTOR_SIZE);
  MPI_Bcast(&ok, 1, MPI_INT, 0, world);
  if (!ok) {
    char msg[512];
    snprintf(msg, sizeof msg, "cannot open file '%s' for writing", output_.path().c_str());
    fail_all(msg);
  }
  double values[VECTOR_SIZE];
  vector_values(values);
  output_.write(comm->me == 0, update->ntimestep, update->get_cur_time(), values, VECTOR_SIZE);
}

/* ----------------------- connection and checks ------------------------- */

void FixLiquidBridge::connect(const liquid::LiquidBridgeContact* contact, int volume_offset,
                              liquid::StepContacts* pair_contacts) {
  contact_ = contact;
  reach_.set_contact(contact);
  access_.connect(volume_offset, pair_contacts, groupbit);
}

void liquid::connect_fix_liquid_bridge(LAMMPS* lmp, const LiquidBridgeContact& contact,
                                       int volume_history_offset, StepContacts* pair_contacts) {
  Fix* fix = lmp->modify->find_fix_style_strict("liquid/bridge", 0);
  if (!fix)
    lmp->error->all(FLERR, "cohesion liquid/bridge requires a fix liquid/bridge "
                           "(it holds the liquid the bridges are made of)");
  auto* bridges = static_cast<FixLiquidBridge*>(fix);
  bridges->connect(&contact, volume_history_offset, pair_contacts);
  bridges->note_reach_floor(lmp->neighbor->contactDistanceFactor);
  lmp->neighbor->register_contact_dist_factor(bridges->required_contact_distance_factor());
}


// The pair loop sees a separated pair only while its gap is below
// (contact_distance_factor - 1) * (R_i + R_j); bridges up to
// max_bridge_volume must rupture within that reach.
double FixLiquidBridge::required_contact_distance_factor() {
  double ngrains = 0.0;
  const double solid = bookkeeping_.solid_volume(ngrains);
  double r[2] = {-1e300, -1e300};  // minus the smallest radius, the largest
  for (int i = 0; i < atom->nlocal; ++i)
    if (atom->mask[i] & groupbit) {
      r[0] = std::max(r[0], -atom->radius[i]);
      r[1] = std::max(r[1], atom->radius[i]);
    }
  exchange_.max(r, 2);
  double rmin = -r[0], rmax = r[1];
  // Grains inserted later (fix insert/*) come from particle distributions.
  for (int k = 0; k < modify->nfix; ++k)
    if (modify->fix[k] && strcmp(modify->fix[k]->style, "particledistribution/discrete") == 0) {
      auto* pd = static_cast<FixParticledistributionDiscrete*>(modify->fix[k]);
      rmin = std::min(rmin, pd->min_rad());
      rmax = std::max(rmax, pd->max_rad());
    }
  if (!(rmax > 0.0) || !(rmin > 0.0)) return 1.0;  // no grain yet, none announced
  double& vmax = settings_.max_bridge_volume;
  if (vmax <= 0.0)
    vmax = capillary::default_max_bridge_volume(settings_.initial_volume, settings_.liquid_content,
                                                solid, ngrains, settings_.insert_film,
                                                settings_.insert_content, rmax);
  if (vmax <= 0.0) return 1.0;
  double theta_max = 0.0;
  for (int t = 1; t <= atom->ntypes; ++t)
    for (int u = 1; u <= atom->ntypes; ++u)
      theta_max = std::max(theta_max, contact_->contact_angle(t, u));
  return reach_.size_for(vmax, rmin, rmax, theta_max, neighbor->skin);
}

void FixLiquidBridge::note_reach_floor(double contact_distance_factor) {
  reach_.note_floor(contact_distance_factor);
}

// `reach auto`: does a fix or compute of the deck read LIGGGHTS' factor too?
bool FixLiquidBridge::contact_distance_read_elsewhere() const {
  for (int f = 0; f < modify->nfix; ++f)
    if (modify->fix[f] && liquid::reads_contact_distance_factor(modify->fix[f]->style)) return true;
  for (int c = 0; c < modify->ncompute; ++c)
    if (liquid::reads_contact_distance_factor(modify->compute[c]->style)) return true;
  return false;
}

// `reach bridges`: the neighbour lists built from now on reach bridges up to
// `volume` (never below the deck's own factor, never beyond the one the
// ghost cutoff was sized for at init). LIGGGHTS builds its lists with
// neighbor->contactDistanceFactor at every rebuild, and the pair loops read
// it at every pass; leaving out pairs farther apart keeps the others in
// their order, so the forces are summed in the same order.
void FixLiquidBridge::set_working_reach(double volume) {
  neighbor->contactDistanceFactor = reach_.working_factor(volume, settings_.max_bridge_volume);
}

// A bridge outgrew the working reach (the stages found it, all ranks agree
// on the volume): the reach widens for the margin times that bridge. The
// bridge's gap is still inside the old reach (it was checked at the last
// step), and the next rebuild builds with the new one.
void FixLiquidBridge::widen_reach(double outgrown_volume) {
  if (outgrown_volume <= 0.0) return;
  neighbor->contactDistanceFactor = reach_.widened_factor(
      outgrown_volume, settings_.formation_volume, settings_.max_bridge_volume);
}

// Checks at every init (run, minimize), before the tables are built.
void FixLiquidBridge::check_setup_prerequisites() {
  if (update->whichflag == 2)
    error->fix_error(FLERR, this, "minimize is not supported: bridges would neither rupture nor "
                                  "form while the grains move (use run, e.g. with fix viscous)");
  int nfixes = 0;
  for (int f = 0; f < modify->nfix; ++f)
    if (strcmp(modify->fix[f]->style, style) == 0) ++nfixes;
  if (nfixes > 1)
    error->fix_error(FLERR, this, "only one fix liquid/bridge may hold the liquid; unfix the "
                                  "others");
  // A grain of radius <= 0 has no surface to hold liquid (and no s_c).
  double bad = 0.0;
  for (int i = 0; i < atom->nlocal; ++i)
    if ((atom->mask[i] & groupbit) && !(atom->radius[i] > 0.0 && std::isfinite(atom->radius[i]))) {
      bad = atom->tag[i];
      break;
    }
  exchange_.max(&bad, 1);
  if (bad > 0.0) {
    char msg[384];
    snprintf(msg, sizeof msg,
             "grain with atom ID %.0f (and maybe others) has radius <= 0; every grain of the "
             "fix group needs a radius > 0 (set ... diameter)", bad);
    error->fix_error(FLERR, this, msg);
  }
  if (!contact_)
    error->fix_error(FLERR, this, "requires pair_style gran with cohesion liquid/bridge");
  if (force->newton_pair)
    error->fix_error(FLERR, this, "requires newton off (the granular default)");
}

void FixLiquidBridge::init() {
  check_setup_prerequisites();
  pair_ = static_cast<PairGran*>(force->pair_match("gran", 0));
  if (!pair_) error->fix_error(FLERR, this, "requires pair_style gran");
  access_.attach(lmp, pair_);
  check_history_layout();
  exchange_.set_images(liquid::find_ghost_image_provider(modify));
  if (neighbor->contactDistanceFactor < 1.0 + reach_.covered_gap_factor() * (1.0 - 1e-12))
    error->fix_error(FLERR, this, "neighbor contact_distance_factor too small for "
                                  "max_bridge_volume (internal: cohesion model did not "
                                  "register it)");
  // the ghost cutoff (Neighbor::init, after this) is sized for this factor:
  // the working reach may grow up to it during the run
  reach_.start_run(neighbor->contactDistanceFactor);
  reach_follows_bridges_ =
      liquid::reach_follows_bridges(settings_.reach_mode, contact_distance_read_elsewhere());
  contact_->prepare_tables(reach_.rmin(), reach_.rmax());
  table_nodes_at_init_ = built_table_nodes();
  check_contacts_ = getenv("LIQUID_FIX_CHECK_CONTACTS") != nullptr;
  if (settings_.model == Model::Suction && contact_->force_law() == capillary::ForceLaw::Off &&
      comm->me == 0)
    error->warning(FLERR, "Fix liquid/bridge: model suction with capillary_force off");
}

// Radius-ratio nodes built so far in the tables of all atom-type pairs.
int FixLiquidBridge::built_table_nodes() const {
  int nodes = 0;
  for (int t = 1; t <= atom->ntypes; ++t)
    for (int u = t; u <= atom->ntypes; ++u) nodes += contact_->table(t, u).built_nodes();
  return nodes;
}

/* ------------------------- run start and end --------------------------- */

// Before the setup's neighbour build: delete_atoms may have renumbered the
// grains (liquid_bookkeeping.h).
void FixLiquidBridge::setup_pre_exchange() {
  if (!ledger_.initialized || !pair_) return;
  bookkeeping_.rename_partners_after_deletion(film_, history_tag_);
}

void FixLiquidBridge::setup(int) {
  pair_list_usable_ = false;  // setup reconciles and may initialise volumes
  if (!ledger_.initialized) initialise_bridges();
  else report_lost_bridges(bookkeeping_.reconcile_after_rebuild(film_));
  rebuild_pending_ = false;
  refresh_history_tags();
  run_stage([&] {
    grains();  // (sets the law's per-atom arrays)
    const double largest = bookkeeping_.check_bridges_in_reach(law_, reach());
    if (reach_follows_bridges_)  // from the first rebuild on
      set_working_reach(capillary::working_reach_volume(largest, settings_.formation_volume,
                                                        settings_.max_bridge_volume));
  });
  access_.history_in_list();
  if (settings_.model == Model::Suction) suction_step(true);
  else if (settings_.mu > 0.0) check_film_flow_stability();
  write_output_if_due();
}

void FixLiquidBridge::post_run() {
  if (getenv("LIQUID_FIX_STATS") && comm->me == 0 && screen) {
    fprintf(screen, "fix liquid/bridge: %ld root-find passes of model suction\n",
            suction_.evaluations());
    // init prepares every radius ratio of the grains' range: none should be
    // built inside the run (each costs 0.2-0.9 s of Young-Laplace solves)
    fprintf(screen, "fix liquid/bridge: %d Young-Laplace table nodes built during the run\n",
            contact_ ? built_table_nodes() - table_nodes_at_init_ : 0);
    fprintf(screen, "fix liquid/bridge: contact lists: %ld steps from the pair loop, %ld by "
            "a pass of the fix%s\n", access_.pair_list_steps, access_.own_pass_steps,
            check_contacts_ ? " (every pair loop's list checked against a pass)" : "");
    fprintf(screen, "fix liquid/bridge: reach: contact_distance_factor %.6g (for bridges up to "
            "%g m^3; at most %.6g, for max_bridge_volume %g m^3), widened %ld times\n",
            neighbor->contactDistanceFactor, reach_.volume() > 0.0 ? reach_.volume() :
            settings_.max_bridge_volume, reach_.limit(), settings_.max_bridge_volume,
            reach_.widenings());
    fprintf(screen, "fix liquid/bridge: reach %s: %s\n", settings_.reach_name(),
            reach_follows_bridges_ ? "follows the bridges" : "max_bridge_volume's throughout");
    // (waits for the other ranks included: where the ranks' work differs,
    // the first exchange after the pair loop takes the difference)
    const liquid::LiggghtsExchange::Timing& t = exchange_.timing();
    fprintf(screen, "fix liquid/bridge: exchanges on rank 0 so far: %ld forwards %.3g s, "
            "%ld sums and maxima %.3g s\n", t.forwards, t.forward_seconds, t.reductions,
            t.reduction_seconds);
  }
  if (!ledger_.initialized || !pair_) {
    access_.history_left_list();
    return;
  }
  bookkeeping_.measure_before_rebuild(film_);  // grains may be deleted before the next run
  refresh_history_tags();
  // Store the contact history with the grains now, while the neighbour list
  // is valid. Else LIGGGHTS copies it from the list at the next run's setup,
  // after commands between runs (displace_atoms, create_atoms) may have
  // moved grains between processors or reordered them, so that the list's
  // indices point at other grains.
  access_.store_history_with_grains();
}

// Every rebuild step, before LIGGGHTS' exchange (which drops the grains that
// left the box) and its new neighbour list: the liquid and the grains now.
void FixLiquidBridge::pre_exchange() {
  if (!ledger_.initialized || !pair_) return;
  bookkeeping_.measure_before_rebuild(film_);
  rebuild_pending_ = true;
}

// Bridges whose history LIGGGHTS dropped at a rebuild kept their liquid as
// film, but their contacts lost it: an ERROR unless `lost_bridges warn`.
void FixLiquidBridge::report_lost_bridges(double lost_now) {
  if (lost_now <= 0.0) return;
  char msg[512];
  snprintf(msg, sizeof msg,
           "LIGGGHTS dropped the history of %g bridges at a neighbour-list rebuild at step "
           BIGINT_FORMAT " (their liquid went to the grains' films; total %g): a bridge "
           "stretched beyond the neighbour list's reach; raise max_bridge_volume or the "
           "skin, or allow it with lost_bridges warn", lost_now, update->ntimestep,
           ledger_.lost_bridges);
  if (settings_.lost_bridges_fatal) fail_all(msg);
  if (comm->me == 0) error->warning(FLERR, msg);
}


// Explicit film flow is stable while mu dt (n_i + n_j) |dP/dV| < 1 for every
// bridge (n: bridges per grain): checked at the start of each run.
void FixLiquidBridge::check_film_flow_stability() {
  collect_step_contacts();
  const double worst = migration_.film_flow_stability(access_.contacts(), grains(),
                                                      settings_.mu * update->dt);
  if (worst >= 1.0) {
    char msg[384];
    snprintf(msg, sizeof msg,
             "film flow with mu = %g and timestep %g is unstable "
             "(mu*dt*n*|dP/dV| = %g >= 1); lower mu or the timestep",
             settings_.mu, update->dt, worst);
    error->fix_error(FLERR, this, msg);
  }
}


// The liquid at the first run (liquid_bookkeeping.h), and the default
// volume of new bridges from it.
void FixLiquidBridge::initialise_bridges() {
  liquid::InitialLiquid init;
  run_stage([&] { init = bookkeeping_.initialise_bridges(film_); });
  ledger_.group = igroup;
  if (settings_.formation_volume <= 0.0)
    settings_.formation_volume = capillary::default_formation_volume(
        init.bridge_volume, init.total, init.grains, settings_.insert_film);
  char msg[256];
  snprintf(msg, sizeof msg,
           "fix liquid/bridge: %.0f initial bridges of %g m^3, total liquid %g m^3, "
           "new bridges %g m^3\n", init.bridges, init.bridge_volume, init.total,
           settings_.formation_volume);
  print_note(lmp, msg);
}

/* ------------------------- every step ---------------------------------- */

void FixLiquidBridge::post_force(int) {
  access_.history_in_list();  // (again after a restart file written in the run)
  pair_list_usable_ = !rebuild_pending_;  // a reconciliation may change volumes
  if (rebuild_pending_) {
    report_lost_bridges(bookkeeping_.reconcile_after_rebuild(film_));
    rebuild_pending_ = false;
  }
  if (settings_.model == Model::Migration) migration_step();
  else suction_step(update->ntimestep % settings_.suction_every == 0);
  write_output_if_due();
}

capillary::Grains FixLiquidBridge::grains() {
  law_.set(contact_, atom->type, atom->radius);
  capillary::Grains g;
  g.n_owned = atom->nlocal;
  g.n_all = atom->nlocal + atom->nghost;
  g.radius = atom->radius;
  g.mask = atom->mask;
  g.groupbit = groupbit;
  g.film = film_;
  return g;
}

capillary::Reach FixLiquidBridge::reach() const {
  return reach_.reach(neighbor->contactDistanceFactor, neighbor->skin,
                      settings_.max_bridge_volume);
}

void FixLiquidBridge::collect_step_contacts() {
  if (!access_.collect(update->ntimestep, pair_list_usable_, check_contacts_)) {
    char msg[256];
    snprintf(msg, sizeof msg,
             "internal: the pair loop's contact list differs from the neighbour list at step "
             BIGINT_FORMAT, update->ntimestep);
    error->fix_error(FLERR, this, msg);
  }
}

// One step of M2 (capillary/migration_stages.h) on the step's contacts.
void FixLiquidBridge::migration_step() {
  collect_step_contacts();
  capillary::MigrationParams params;
  params.formation_volume = settings_.formation_volume;
  params.film_flow_rate = settings_.mu * update->dt;
  params.reach = reach();
  run_stage([&] {
    const capillary::MigrationCounts done = migration_.step(access_.contacts(), grains(), params);
    ledger_.ruptures += done.ruptures;
    formations_pending_ += done.formations;  // (this rank's share; summed when read)
    widen_reach(done.outgrown_volume);
  });
}

void FixLiquidBridge::flush_formations() {
  double formed = formations_pending_;
  exchange_.sum(&formed, 1);
  ledger_.formations += formed;
  formations_pending_ = 0.0;
}

// M1 (capillary/suction_stage.h): a solve every `every` steps, with the
// balance checked before it; ruptures only in between.
void FixLiquidBridge::suction_step(bool solve) {
  collect_step_contacts();
  run_stage([&] {
    if (!solve) {
      ledger_.ruptures += suction_.rupture_step(access_.contacts(), grains(), reach());
      widen_reach(suction_.outgrown_volume());
      return;
    }
    double in_bridges, in_films, nbridges;
    const double total = bookkeeping_.totals(film_, in_bridges, in_films, nbridges, true);
    ledger_.check_total(total);  // M1 holds all liquid in one balance
    const capillary::SuctionResult r = suction_.solve_step(access_.contacts(), grains(), reach(),
                                                           total, ledger_.suction_pressure);
    widen_reach(suction_.outgrown_volume());
    if (r.pressure == 0.0) return;  // no bridge can hold liquid now: kept as film
    ledger_.suction_pressure = r.pressure;
    ledger_.formations += r.formations;
    ledger_.ruptures += r.ruptures;
  });
}

/* ------------------------- outputs ------------------------------------- */


void FixLiquidBridge::vector_values(double* values) {
  flush_formations();
  double in_bridges = 0.0, in_films = 0.0, nbridges = 0.0, total = 0.0;
  if (pair_) total = bookkeeping_.totals(film_, in_bridges, in_films, nbridges);
  values[TOTAL_LIQUID] = total;
  values[BRIDGE_LIQUID] = in_bridges;
  values[FILM_LIQUID] = in_films;
  values[BRIDGE_COUNT] = nbridges;
  values[RUPTURES] = ledger_.ruptures;
  values[FORMATIONS] = ledger_.formations;
  values[BALANCE] = ledger_.balance(total);
  values[SUCTION_PRESSURE] = ledger_.suction_pressure;
  values[ADDED] = ledger_.added;
  values[REMOVED] = ledger_.removed;
  values[LOST_BRIDGES] = ledger_.lost_bridges;
}

double FixLiquidBridge::compute_vector(int n) {
  switch (n) {  // the counters need no pass over the bridges
    case RUPTURES: return ledger_.ruptures;
    case FORMATIONS: flush_formations(); return ledger_.formations;
    case SUCTION_PRESSURE: return ledger_.suction_pressure;
    case ADDED: return ledger_.added;
    case REMOVED: return ledger_.removed;
    case LOST_BRIDGES: return ledger_.lost_bridges;
  }
  double values[VECTOR_SIZE];
  vector_values(values);
  return n >= 0 && n < VECTOR_SIZE ? values[n] : 0.0;
}


void FixLiquidBridge::liquid_per_atom(std::vector<double>& liquid) {
  bookkeeping_.liquid_per_atom(film_, liquid);
}

void FixLiquidBridge::bridge_rows(std::vector<BridgeRow>& rows) {
  rows.clear();
  double** x = atom->x;
  double* radius = atom->radius;
  int* type = atom->type;
  int* tag = atom->tag;
  access_.for_each_contact([&](Contact& c) {
    // One row per bridge world-wide: a copy shared with a ghost is listed by
    // the processor owning the grain with the smaller ID.
    if (*c.volume <= 0.0 || (!c.j_owned && tag[c.i] > tag[c.j])) return;
    BridgeRow row;
    row.tag_i = tag[c.i];
    row.tag_j = tag[c.j];
    double n[3];
    c.normal(n);
    for (int k = 0; k < 3; ++k) row.point[k] = x[c.i][k] - n[k] * (radius[c.i] + 0.5 * c.gap);
    row.volume = *c.volume;
    row.gap = c.gap;
    row.pressure = contact_->laplace_pressure(type[c.i], type[c.j], radius[c.i], radius[c.j],
                                              row.volume, c.gap);
    row.force = contact_->force(type[c.i], type[c.j], radius[c.i], radius[c.j], row.volume, c.gap);
    rows.push_back(row);
  });
}

/* ------------------------- per-atom film ------------------------------- */

double FixLiquidBridge::memory_usage() {
  return atom->nmax * (sizeof(double) + sizeof(int)) + migration_.memory_usage() +
         suction_.memory_usage() + access_.memory_usage();
}

void FixLiquidBridge::grow_arrays(int nmax) {
  memory->grow(film_, nmax, "liquid/bridge:film");
  memory->grow(history_tag_, nmax, "liquid/bridge:history_tag");
}

void FixLiquidBridge::copy_arrays(int i, int j, int) {
  film_[j] = film_[i];
  history_tag_[j] = history_tag_[i];
}

// A grain created after the start (fix insert/*, create_atoms): its film is
// set at the next rebuild, when its radius and group are final.
void FixLiquidBridge::set_arrays(int i) {
  film_[i] = ledger_.initialized ? kPendingFilm : 0.0;
  history_tag_[i] = 0;  // in no contact history yet
}

int FixLiquidBridge::pack_exchange(int i, double* buf) {
  buf[0] = film_[i];
  buf[1] = history_tag_[i];
  return 2;
}

int FixLiquidBridge::unpack_exchange(int nlocal, double* buf) {
  film_[nlocal] = buf[0];
  history_tag_[nlocal] = static_cast<int>(buf[1]);
  return 2;
}

int FixLiquidBridge::pack_comm(int n, int* list, double* buf, int, int*) {
  return exchange_.pack(n, list, buf);
}

void FixLiquidBridge::unpack_comm(int n, int first, double* buf) { exchange_.unpack(n, first, buf); }

int FixLiquidBridge::pack_restart(int i, double* buf) {
  buf[0] = 2;  // LAMMPS convention: count including this entry
  buf[1] = film_[i];
  return 2;
}

void FixLiquidBridge::unpack_restart(int nlocal, int nth) {
  double** extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; ++k) m += static_cast<int>(extra[nlocal][m]);
  film_[nlocal] = extra[nlocal][m + 1];
}

int FixLiquidBridge::size_restart(int) { return 2; }

int FixLiquidBridge::maxsize_restart() { return 2; }

void FixLiquidBridge::write_restart(FILE* fp) {
  // (every processor, before LIGGGHTS packs the grains' per-atom data)
  access_.store_history_with_grains();
  flush_formations();
  record_state_context();
  const std::vector<double> state = ledger_.state(settings_.formation_volume);
  if (comm->me == 0) {
    const int size = static_cast<int>(state.size() * sizeof(double));
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(state.data(), sizeof(double), state.size(), fp);
  }
}

// LIGGGHTS hands over the bytes only: the state's first value tells its
// version (capillary::LiquidLedger::state_size).
void FixLiquidBridge::restart(char* buf) {
  const double* state = reinterpret_cast<double*>(buf);
  ledger_.set_state(state, capillary::LiquidLedger::state_size(state), settings_.formation_volume);
  ledger_.forget_before_rebuild();
  output_.append_to_earlier_run();  // a continued run: after the earlier run's rows
  check_adopted_state();
  warn_if_setup_changed();
}
