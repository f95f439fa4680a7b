// fix liquid/bridge: see fix_liquid_bridge.h and doc/fix_liquid_bridge.md.
//
// Parallel pattern (doc/physics.md section 5), used by every stage below:
// the pair's half neighbour list (newton off) holds each bridge once per
// processor that owns one of its grains; a bridge whose grains live on two
// processors has one copy on each. Per-grain sums are accumulated at the
// grain ends this processor owns only (so every end is counted exactly once
// world-wide), forward-communicated to ghosts, and then every copy applies
// the same deterministic update. Global totals count each bridge half from
// each grain's owner.
#include "fix_liquid_bridge.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <string>
#include <utility>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_contact_history.h"
#include "fix_particledistribution_discrete.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair_gran.h"
#include "update.h"

#include "capillary/liquid_balance.h"
#include "capillary/migration.h"
#include "private_access.h"

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {

enum VectorEntry {
  TOTAL_LIQUID = 0, BRIDGE_LIQUID, FILM_LIQUID, BRIDGE_COUNT, RUPTURES, FORMATIONS,
  BALANCE, SUCTION_PRESSURE, ADDED, REMOVED, LOST_BRIDGES, VECTOR_SIZE
};
// Column names of `file` (doc/fix_liquid_bridge.md, "Output"), in vector order.
const char* const kColumnNames[VECTOR_SIZE] = {
  "total_liquid", "bridge_liquid", "film_liquid", "bridges", "ruptures", "formations",
  "balance", "suction_pressure", "added", "removed", "lost_bridges"};

// Film of a grain created after the start, until set at the next rebuild
// (its radius and group are final only then, e.g. after create_atoms; set).
constexpr double kPendingFilm = -1.0;
double film_value(double film) { return film > 0.0 ? film : 0.0; }

// Global state written to restart files and handed to a replacing fix.
// Version 2 starts with a negative marker; version 1 files (6 values, no
// marker) start with the 0/1 `initialized` flag.
constexpr double kStateVersion2 = -2.0;
constexpr int kStateSize = 12;

// What a replaced or removed fix liquid/bridge leaves for its successor:
// LIGGGHTS deletes the old instance before it constructs the new one
// (Modify::add_fix), so the state waits here in between.
struct ReplacedState {
  LAMMPS* lmp;
  std::vector<double> global;
  bool before_valid;
  double before_total, before_grains;
  bigint last_written_step;
  bigint removed_at_step;  // to tell a state left from before `clear`
  std::string file_path;
  std::vector<int> tags, history_tags;
  std::vector<double> films;
};
std::vector<ReplacedState>& replaced_states() {
  static std::vector<ReplacedState> states;
  return states;
}

// M1: the root find stops when the bracket in ln(suction) is narrower than
// this. Newton ends on a point within it of the root, so it is tighter than
// the 1e-10 of the false-position method it replaced (whose last point was
// nearly the root): the same pressures to about 1e-13.
constexpr double kSuctionTolerance = 1e-13;

// A keyword's number: all of `value` must be a finite number (no "1e-10x",
// "nan" or "inf"); false otherwise.
bool parse_finite(const char* value, double& v) {
  char* end = nullptr;
  v = strtod(value, &end);
  return end != value && *end == '\0' && std::isfinite(v);
}

double parse_positive(Error* error, Fix* fix, const char* keyword, const char* value) {
  double v = 0.0;
  if (!parse_finite(value, v) || !(v > 0.0)) {
    char msg[256];
    snprintf(msg, sizeof msg, "%s needs a finite number > 0, got '%s'", keyword, value);
    error->fix_error(FLERR, fix, msg);
  }
  return v;
}

}  // namespace

/* ---------------------------------------------------------------------- */

FixLiquidBridge::FixLiquidBridge(LAMMPS* lmp, int narg, char** arg) : Fix(lmp, narg, arg) {
  if (!atom->radius_flag || !atom->tag_enable)
    error->fix_error(FLERR, this, "requires atom_style granular (radii and atom IDs)");
  parse_arguments(narg, arg);

  vector_flag = 1;
  size_vector = VECTOR_SIZE;
  global_freq = 1;
  extvector = 0;
  restart_global = 1;
  restart_peratom = 1;
  comm_forward = kEventStride;
  create_attribute = 1;  // set_arrays() for grains created later
  // ... but not for every grain at this fix's first setup (Modify::setup
  // does that for a new fix): the films are set up by initialise_bridges()
  // or taken from the fix this one replaces.
  just_created = 0;

  grow_arrays(atom->nmax);
  atom->add_callback(0);
  atom->add_callback(1);
  for (int i = 0; i < atom->nlocal; ++i) {
    film_[i] = 0.0;
    history_tag_[i] = atom->tag[i];
  }
  adopt_state_of_replaced_fix();
  // The file opens at the first setup: by then restart() may have said that
  // this run continues an earlier one (append to its file, not truncate it).
  file_append_ = !file_path_.empty() && file_path_ == adopted_file_path_;
}

FixLiquidBridge::~FixLiquidBridge() {
  atom->delete_callback(id, 0);
  atom->delete_callback(id, 1);
  memory->destroy(film_);
  memory->destroy(history_tag_);
  if (file_) fclose(file_);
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

/* ------------------- a fix replacing this one -------------------------- */

// Redefining the fix with the same ID (to change mu between runs, say):
// LIGGGHTS calls pre_delete(true) on the old instance, deletes it and then
// constructs the new one. The liquid state is the simulation's, not the
// instance's: hand it over. The same after `unfix` followed by a new fix
// liquid/bridge with no change to the atoms in between.
void FixLiquidBridge::pre_delete(bool unfixflag) {
  if (!unfixflag) return;  // LIGGGHTS is shutting down or clearing
  auto& states = replaced_states();
  states.erase(std::remove_if(states.begin(), states.end(),
                              [&](const ReplacedState& st) { return st.lmp == lmp; }),
               states.end());
  ReplacedState st;
  st.lmp = lmp;
  st.global = global_state();
  st.before_valid = before_valid_;
  st.before_total = before_total_;
  st.before_grains = before_grains_;
  st.last_written_step = last_written_step_;
  st.removed_at_step = update->ntimestep;
  st.file_path = file_path_;
  const int nlocal = atom->nlocal;
  st.tags.assign(atom->tag, atom->tag + nlocal);
  st.history_tags.assign(history_tag_, history_tag_ + nlocal);
  st.films.assign(film_, film_ + nlocal);
  states.push_back(std::move(st));
}

void FixLiquidBridge::forget_replaced_states(LAMMPS* lmp) {
  auto& states = replaced_states();
  states.erase(std::remove_if(states.begin(), states.end(),
                              [&](const ReplacedState& st) { return st.lmp == lmp; }),
               states.end());
}

void FixLiquidBridge::adopt_state_of_replaced_fix() {
  auto& states = replaced_states();
  auto it = std::find_if(states.begin(), states.end(),
                         [&](const ReplacedState& st) { return st.lmp == lmp; });
  int found_local = it != states.end(), found = 0;
  MPI_Allreduce(&found_local, &found, 1, MPI_INT, MPI_MAX, world);
  if (!found) return;
  // `clear` sets the step back to 0 and starts a new simulation; a state
  // left by a fix removed before it belongs to the old one. liggghts-liquid
  // forgets such states at `clear` itself (forget_replaced_states); a
  // LIGGGHTS built from source with this package has no such hook.
  bigint removed_local = found_local ? it->removed_at_step : -1, removed = -1;
  MPI_Allreduce(&removed_local, &removed, 1, MPI_LMP_BIGINT, MPI_MAX, world);
  if (update->ntimestep < removed) {
    if (found_local) states.erase(it);
    if (comm->me == 0) {
      char msg[384];
      snprintf(msg, sizeof msg,
               "Fix liquid/bridge (id %s): ignores the liquid of a fix liquid/bridge removed "
               "at step " BIGINT_FORMAT " (the step is now " BIGINT_FORMAT ", e.g. after "
               "clear): this fix starts afresh", id, removed, update->ntimestep);
      error->warning(FLERR, msg);
    }
    return;
  }
  const int nlocal = atom->nlocal;
  int same_local = found_local && static_cast<int>(it->tags.size()) == nlocal &&
                   std::equal(it->tags.begin(), it->tags.end(), atom->tag);
  int same = 0;
  MPI_Allreduce(&same_local, &same, 1, MPI_INT, MPI_MIN, world);
  if (!same) {
    if (found_local) states.erase(it);
    fail_all("the atoms changed between `unfix` of the previous fix liquid/bridge and this "
             "one, so its liquid cannot be handed over; define the new fix right after unfix, "
             "or replace the fix in one step with a fix command of the same ID");
  }
  set_global_state(it->global.data(), static_cast<int>(it->global.size()));
  before_valid_ = it->before_valid;
  before_total_ = it->before_total;
  before_grains_ = it->before_grains;
  last_written_step_ = it->last_written_step;
  adopted_file_path_ = it->file_path;
  for (int i = 0; i < nlocal; ++i) {
    film_[i] = it->films[i];
    history_tag_[i] = it->history_tags[i];
  }
  states.erase(it);
  if (comm->me == 0) {
    char msg[256];
    snprintf(msg, sizeof msg,
             "fix liquid/bridge (id %s): keeps the liquid of the fix it replaces "
             "(bridges, films and counters); new settings apply from the next run\n", id);
    if (screen) fputs(msg, screen);
    if (logfile) fputs(msg, logfile);
  }
  warn_if_setup_changed();
}

// liquid_content / initial_volume only set up the liquid at the first run.
void FixLiquidBridge::warn_if_setup_changed() {
  if (!initialized_ || comm->me != 0) return;
  const bool content_changed = liquid_content_ > 0.0 && setup_content_ > 0.0 &&
                               liquid_content_ != setup_content_;
  const bool volume_changed = initial_volume_ > 0.0 && setup_volume_ > 0.0 &&
                              initial_volume_ != setup_volume_;
  const bool kind_changed = (liquid_content_ > 0.0 && setup_volume_ > 0.0) ||
                            (initial_volume_ > 0.0 && setup_content_ > 0.0);
  if (!(content_changed || volume_changed || kind_changed)) return;
  char msg[512];
  snprintf(msg, sizeof msg,
           "Fix liquid/bridge (id %s): the liquid was set up with %s %g; it is kept as it is "
           "(liquid_content and initial_volume only set up the first run; inserted grains "
           "bring liquid with insert_film or insert_liquid_content)",
           id, setup_content_ > 0.0 ? "liquid_content" : "initial_volume",
           setup_content_ > 0.0 ? setup_content_ : setup_volume_);
  error->warning(FLERR, msg);
}

std::vector<double> FixLiquidBridge::global_state() const {
  return {kStateVersion2, initialized_ ? 1.0 : 0.0, initial_total_, ruptures_, formations_,
          suction_pressure_, formation_volume_, added_, removed_, lost_bridges_,
          setup_content_, setup_volume_};
}

void FixLiquidBridge::set_global_state(const double* state, int n) {
  if (n >= kStateSize && state[0] == kStateVersion2) {
    initialized_ = state[1] > 0.5;
    initial_total_ = state[2];
    ruptures_ = state[3];
    formations_ = state[4];
    suction_pressure_ = state[5];
    if (formation_volume_ <= 0.0) formation_volume_ = state[6];
    added_ = state[7];
    removed_ = state[8];
    lost_bridges_ = state[9];
    setup_content_ = state[10];
    setup_volume_ = state[11];
  } else {  // version 1: initialized, initial total, ruptures, formations, P, Vf
    initialized_ = state[0] > 0.5;
    initial_total_ = state[1];
    ruptures_ = state[2];
    formations_ = state[3];
    suction_pressure_ = state[4];
    if (formation_volume_ <= 0.0) formation_volume_ = state[5];
  }
}

/* ------------------------- output file --------------------------------- */

// `file PATH N`: rank 0 writes the vector every N steps, one row per step,
// after a header line naming the columns (doc/fix_liquid_bridge.md).
void FixLiquidBridge::open_file(bool append) {
  int ok = 1;
  if (comm->me == 0) {
    file_ = fopen(file_path_.c_str(), append ? "a" : "w");
    ok = file_ != nullptr;
    // A header in a new (or empty) file; an appended file has its own.
    if (file_ && append) fseek(file_, 0, SEEK_END);
    if (file_ && (!append || ftell(file_) == 0)) {
      fputs("# step time", file_);
      for (int k = 0; k < VECTOR_SIZE; ++k) fprintf(file_, " %s", kColumnNames[k]);
      fputc('\n', file_);
      fflush(file_);
    }
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, world);
  if (!ok) {
    char msg[512];
    snprintf(msg, sizeof msg, "cannot open file '%s' for writing", file_path_.c_str());
    fail_all(msg);
  }
}

void FixLiquidBridge::write_file_row() {
  if (update->ntimestep == last_written_step_) return;
  last_written_step_ = update->ntimestep;
  double values[VECTOR_SIZE];
  vector_values(values);
  if (comm->me != 0 || !file_) return;
  fprintf(file_, BIGINT_FORMAT " %.10g", update->ntimestep, update->get_cur_time());
  for (int k = 0; k < VECTOR_SIZE; ++k) fprintf(file_, " %.15e", values[k]);
  fputc('\n', file_);
  fflush(file_);
}

void FixLiquidBridge::parse_arguments(int narg, char** arg) {
  char msg[512];
  auto fail = [&](const char* text) { error->fix_error(FLERR, this, text); };
  // One fix holds all the liquid of the bridges (the cohesion model connects
  // to the first one); redefining it under the same ID replaces it.
  for (int f = 0; f < modify->nfix; ++f)
    if (modify->fix[f] && strcmp(modify->fix[f]->style, style) == 0 &&
        strcmp(modify->fix[f]->id, id) != 0) {
      snprintf(msg, sizeof msg,
               "a fix liquid/bridge (id %s) exists already; only one may hold the liquid "
               "(redefine it with the same ID to change settings)", modify->fix[f]->id);
      fail(msg);
    }
  // The bridge bookkeeping needs each pair once per owner (doc/physics.md
  // section 5): LIGGGHTS' granular pair styles need newton off anyway.
  if (force->newton_pair) fail("requires newton off (the granular default); remove 'newton on'");
  std::vector<std::string> seen;
  for (int iarg = 3; iarg < narg; iarg += 2) {
    const char* key = arg[iarg];
    if (iarg + 1 >= narg) {
      snprintf(msg, sizeof msg, "keyword '%s' needs a value", key);
      fail(msg);
    }
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
      snprintf(msg, sizeof msg, "keyword '%s' is given twice", key);
      fail(msg);
    }
    seen.emplace_back(key);
    const char* value = arg[iarg + 1];
    if (strcmp(key, "model") == 0) {
      if (strcmp(value, "migration") == 0) model_ = Model::Migration;
      else if (strcmp(value, "suction") == 0) model_ = Model::Suction;
      else {
        snprintf(msg, sizeof msg, "model must be 'migration' or 'suction', got '%s'", value);
        fail(msg);
      }
    } else if (strcmp(key, "initial_volume") == 0) {
      initial_volume_ = parse_positive(error, this, key, value);
    } else if (strcmp(key, "liquid_content") == 0) {
      liquid_content_ = parse_positive(error, this, key, value);
    } else if (strcmp(key, "formation_volume") == 0) {
      formation_volume_ = parse_positive(error, this, key, value);
    } else if (strcmp(key, "max_bridge_volume") == 0) {
      max_bridge_volume_ = parse_positive(error, this, key, value);
    } else if (strcmp(key, "mu") == 0) {
      if (!parse_finite(value, mu_) || mu_ < 0.0) {
        snprintf(msg, sizeof msg, "mu needs a finite number >= 0, got '%s'", value);
        fail(msg);
      }
    } else if (strcmp(key, "every") == 0) {
      // A whole number written any way strtod reads it: 10, 1e3 (= 1000), 20.0.
      double n = 0.0;
      if (!parse_finite(value, n) || n < 1.0 || n > 2147483647.0 || n != std::floor(n)) {
        snprintf(msg, sizeof msg, "every needs a whole number from 1 to 2147483647, got '%s'",
                 value);
        fail(msg);
      }
      suction_every_ = static_cast<int>(n);
    } else if (strcmp(key, "insert_film") == 0) {
      insert_film_ = parse_positive(error, this, key, value);
    } else if (strcmp(key, "insert_liquid_content") == 0) {
      insert_content_ = parse_positive(error, this, key, value);
      if (insert_content_ >= 1.0)
        fail("insert_liquid_content is a fraction of the grain's volume and must be < 1");
    } else if (strcmp(key, "file") == 0) {
      if (iarg + 2 >= narg) fail("file needs a path and a number of steps: file PATH N");
      file_path_ = value;
      char* end = nullptr;
      const long every = strtol(arg[iarg + 2], &end, 10);
      if (end == arg[iarg + 2] || *end != '\0' || every < 1 || every > 1000000000L) {
        snprintf(msg, sizeof msg, "file needs a whole number of steps >= 1, got '%s'",
                 arg[iarg + 2]);
        fail(msg);
      }
      file_every_ = static_cast<int>(every);
      ++iarg;  // three words
    } else if (strcmp(key, "walls") == 0) {
      if (strcmp(value, "hydrophobic") != 0) {
        snprintf(msg, sizeof msg,
                 "walls can only be 'hydrophobic' (no wall contact holds liquid, as in the "
                 "paper), got '%s'", value);
        fail(msg);
      }
    } else {
      snprintf(msg, sizeof msg,
               "unknown keyword '%s' (known: model, initial_volume, liquid_content, "
               "formation_volume, max_bridge_volume, mu, every, walls, insert_film, "
               "insert_liquid_content, file)", key);
      fail(msg);
    }
  }
  if ((initial_volume_ > 0.0) == (liquid_content_ > 0.0))
    fail("give exactly one of initial_volume or liquid_content");
  if (insert_film_ > 0.0 && insert_content_ > 0.0)
    fail("give at most one of insert_film or insert_liquid_content");
  if (liquid_content_ >= 1.0)
    fail("liquid_content is a fraction of the solid volume and must be < 1 (pendular "
         "regime: about 0.001 to 0.05)");
  if (model_ == Model::Suction && mu_ > 0.0)
    fail("mu (film flow between bridges) belongs to model migration; model suction sets one "
         "pressure for all bridges and has no film flow: remove mu");
  if (model_ == Model::Migration && suction_every_ != 1 && comm->me == 0) {
    snprintf(msg, sizeof msg,
             "Fix liquid/bridge (id %s): every applies to model suction only; ignored", id);
    error->warning(FLERR, msg);
  }
}

int FixLiquidBridge::setmask() { return POST_FORCE | PRE_EXCHANGE; }

/* ---------------------------------------------------------------------- */

void FixLiquidBridge::connect(const liquid::LiquidBridgeContact* contact, int volume_offset,
                              liquid::StepContacts* pair_contacts) {
  contact_ = contact;
  volume_offset_ = volume_offset;
  contacts_ = pair_contacts ? pair_contacts : &own_contacts_;
  contacts_->set_group(groupbit);
}

void liquid::connect_fix_liquid_bridge(LAMMPS* lmp, const LiquidBridgeContact& contact,
                                       int volume_history_offset, StepContacts* pair_contacts) {
  Fix* fix = lmp->modify->find_fix_style_strict("liquid/bridge", 0);
  if (!fix)
    lmp->error->all(FLERR, "cohesion liquid/bridge requires a fix liquid/bridge "
                           "(it holds the liquid the bridges are made of)");
  auto* bridges = static_cast<FixLiquidBridge*>(fix);
  bridges->connect(&contact, volume_history_offset, pair_contacts);
  lmp->neighbor->register_contact_dist_factor(bridges->required_contact_distance_factor());
}

double FixLiquidBridge::grain_solid_volume_sum(double& ngrains) {
  double local[2] = {0.0, 0.0}, global[2];
  for (int i = 0; i < atom->nlocal; ++i)
    if (atom->mask[i] & groupbit) {
      local[0] += 4.0 / 3.0 * M_PI * std::pow(atom->radius[i], 3);
      local[1] += 1.0;
    }
  MPI_Allreduce(local, global, 2, MPI_DOUBLE, MPI_SUM, world);
  ngrains = global[1];
  return global[0];
}

// The pair loop sees a separated pair only while its gap is below
// (contact_distance_factor - 1) * (R_i + R_j); bridges up to
// max_bridge_volume must rupture within that reach.
double FixLiquidBridge::required_contact_distance_factor() {
  double ngrains = 0.0;
  const double solid = grain_solid_volume_sum(ngrains);
  double r_local[2] = {1e300, 1e300}, r[2];  // smallest radius, minus the largest
  for (int i = 0; i < atom->nlocal; ++i)
    if (atom->mask[i] & groupbit) {
      r_local[0] = std::min(r_local[0], atom->radius[i]);
      r_local[1] = std::min(r_local[1], -atom->radius[i]);
    }
  MPI_Allreduce(r_local, r, 2, MPI_DOUBLE, MPI_MIN, world);
  double rmin = r[0], rmax = -r[1];
  // Grains inserted later (fix insert/*) come from particle distributions.
  for (int k = 0; k < modify->nfix; ++k)
    if (modify->fix[k] && strcmp(modify->fix[k]->style, "particledistribution/discrete") == 0) {
      auto* pd = static_cast<FixParticledistributionDiscrete*>(modify->fix[k]);
      rmin = std::min(rmin, pd->min_rad());
      rmax = std::max(rmax, pd->max_rad());
    }
  if (!(rmax > 0.0) || !(rmin > 0.0)) return 1.0;  // no grain yet, none announced
  if (max_bridge_volume_ <= 0.0) {
    // Default (documented): 8 initial bridges, or for liquid_content 8 times
    // the liquid per grain (at least 16 initial bridges at coordination 4),
    // and at least 8 times the film an inserted grain brings.
    if (initial_volume_ > 0.0) max_bridge_volume_ = 8.0 * initial_volume_;
    else if (ngrains > 0.0) max_bridge_volume_ = 8.0 * liquid_content_ * solid / ngrains;
    const double inserted = insert_film_ > 0.0 ? insert_film_
                                               : insert_content_ * 4.0 / 3.0 * M_PI * rmax * rmax * rmax;
    max_bridge_volume_ = std::max(max_bridge_volume_, 8.0 * inserted);
  }
  if (max_bridge_volume_ <= 0.0) return 1.0;
  double theta_max = 0.0;
  for (int t = 1; t <= atom->ntypes; ++t)
    for (int u = 1; u <= atom->ntypes; ++u)
      theta_max = std::max(theta_max, contact_->contact_angle(t, u));
  // Largest s_c, reached between the smallest grains: Lian's s_c does not
  // depend on R, Willett's (V^(1/3) + 0.1 V^(2/3) / R) falls as R grows;
  // and the reach is a factor on R_i + R_j, smallest for them too.
  rmin_ = rmin;
  rmax_ = rmax;
  const capillary::BridgeParams p{rmin, rmin, theta_max, contact_->surface_tension()};
  const double s_c = capillary::rupture_distance(contact_->rupture_law(), p, max_bridge_volume_);
  // LIGGGHTS keeps a pair's history at a neighbour-list rebuild only while
  // its gap is inside the reach, and a bridge may have stretched by up to a
  // skin since this fix last looked at it: keep a margin of one skin.
  covered_gap_factor_ = capillary::required_reach_factor(s_c, neighbor->skin, rmin);
  return 1.0 + covered_gap_factor_;
}

// Checks at every init (run, minimize), before the tables are built.
void FixLiquidBridge::check_setup_prerequisites() {
  char msg[384];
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
  int bad_local = 0, bad = 0;
  for (int i = 0; i < atom->nlocal; ++i)
    if ((atom->mask[i] & groupbit) && !(atom->radius[i] > 0.0 && std::isfinite(atom->radius[i]))) {
      bad_local = static_cast<int>(atom->tag[i]);
      break;
    }
  MPI_Allreduce(&bad_local, &bad, 1, MPI_INT, MPI_MAX, world);
  if (bad) {
    snprintf(msg, sizeof msg,
             "grain with atom ID %d (and maybe others) has radius <= 0; every grain of the "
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
  images_ = liquid::find_ghost_image_provider(modify);
  if (neighbor->contactDistanceFactor < 1.0 + covered_gap_factor_ * (1.0 - 1e-12))
    error->fix_error(FLERR, this, "neighbor contact_distance_factor too small for "
                                  "max_bridge_volume (internal: cohesion model did not "
                                  "register it)");
  contact_->prepare_tables(rmin_, rmax_);
  table_nodes_at_init_ = built_table_nodes();
  check_contacts_ = getenv("LIQUID_FIX_CHECK_CONTACTS") != nullptr;
  pair_list_steps_ = own_pass_steps_ = 0;
  if (model_ == Model::Suction && contact_->force_law() == capillary::ForceLaw::Off && comm->me == 0)
    error->warning(FLERR, "Fix liquid/bridge: model suction with capillary_force off");
}

/* ---------------------------------------------------------------------- */

// Visits every pair of the pair style's neighbour list that holds a bridge
// or touches (all_pairs: every pair), both grains in the group.
template <typename F>
void FixLiquidBridge::for_each_contact(F&& visit, bool all_pairs) {
  NeighList* list = pair_->list;
  NeighList* hist = pair_->listgranhistory;
  if (!list || !hist) return;
  const int dnum = pair_->dnum();
  double** x = atom->x;
  double* radius = atom->radius;
  int* mask = atom->mask;
  const int nlocal = atom->nlocal;
  for (int ii = 0; ii < list->inum; ++ii) {
    const int i = list->ilist[ii];
    if (!(mask[i] & groupbit)) continue;
    const int* jlist = list->firstneigh[i];
    double* all_hist = hist->firstdouble[i];
    for (int jj = 0; jj < list->numneigh[i]; ++jj) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!(mask[j] & groupbit)) continue;
      double* volume = &all_hist[dnum * jj + volume_offset_];
      const double d[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
      const double rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      const double radsum = radius[i] + radius[j];
      if (!all_pairs && *volume <= 0.0 && rsq >= radsum * radsum) continue;
      Contact c(i, j, j < nlocal, volume, d, rsq, radsum);
      visit(c);
    }
  }
}

// Per-grain scratch, owned + ghost, zeroed where a stage needs it.
void FixLiquidBridge::resize_scratch() {
  const size_t n = static_cast<size_t>(atom->nlocal + atom->nghost);
  if (events_.size() < n * kEventStride) {
    events_.resize(n * kEventStride);
    weight_sums_.resize(n * kMaxEvents);
    formation_.resize(n * 2);
    pressure_sums_.resize(n * 2);
  }
  for (size_t g = 0; g < n; ++g) events(static_cast<int>(g)).clear();  // no event yet
  new_count_.assign(atom->nlocal, 0.0);
  bridge_sum_.assign(atom->nlocal, 0.0);
}

void FixLiquidBridge::forward(CommStage stage, int per_atom) {
  comm_stage_ = stage;
  comm_forward = per_atom;
  comm->forward_comm_fix(this);
  if (images_) {  // extra ghosts (fix wedge/periodic): the event directions are vectors
    std::vector<int> vectors;
    if (stage == CommStage::Events)
      for (int k = 0; k < kMaxEvents; ++k) vectors.push_back(GrainEvents::direction_offset(k));
    images_->forward_images(this, vectors);
  }
  comm_forward = kEventStride;
}

// LIGGGHTS 3.8's Comm::forward_comm_fix expects the number of values per
// atom back (it multiplies by n itself).
int FixLiquidBridge::pack_comm(int n, int* list, double* buf, int, int*) {
  int m = 0;
  for (int k = 0; k < n; ++k) {
    const int i = list[k];
    switch (comm_stage_) {
      case CommStage::Film: buf[m++] = film_[i]; break;
      case CommStage::Events:
        for (int e = 0; e < kEventStride; ++e) buf[m++] = events_[i * kEventStride + e];
        break;
      case CommStage::Weights:
        for (int e = 0; e < kMaxEvents; ++e) buf[m++] = weight_sums_[i * kMaxEvents + e];
        break;
      case CommStage::Formation:
        buf[m++] = formation_[2 * i];
        buf[m++] = formation_[2 * i + 1];
        break;
      case CommStage::Pressure:
        buf[m++] = pressure_sums_[2 * i];
        buf[m++] = pressure_sums_[2 * i + 1];
        break;
    }
  }
  return comm_forward;
}

void FixLiquidBridge::unpack_comm(int n, int first, double* buf) {
  int m = 0;
  for (int i = first; i < first + n; ++i) {
    switch (comm_stage_) {
      case CommStage::Film: film_[i] = buf[m++]; break;
      case CommStage::Events:
        for (int e = 0; e < kEventStride; ++e) events_[i * kEventStride + e] = buf[m++];
        break;
      case CommStage::Weights:
        for (int e = 0; e < kMaxEvents; ++e) weight_sums_[i * kMaxEvents + e] = buf[m++];
        break;
      case CommStage::Formation:
        formation_[2 * i] = buf[m++];
        formation_[2 * i + 1] = buf[m++];
        break;
      case CommStage::Pressure:
        pressure_sums_[2 * i] = buf[m++];
        pressure_sums_[2 * i + 1] = buf[m++];
        break;
    }
  }
}

/* ---------------------------------------------------------------------- */

void FixLiquidBridge::setup(int) {
  pair_list_usable_ = false;  // setup reconciles and may initialise volumes
  if (!initialized_) initialise_bridges();
  else reconcile_after_rebuild();
  rebuild_pending_ = false;
  for (int i = 0; i < atom->nlocal; ++i) history_tag_[i] = atom->tag[i];
  check_bridges_in_reach();
  history_in_list_ = true;
  if (model_ == Model::Suction) suction_step(true);
  else if (mu_ > 0.0) check_film_flow_stability();
  if (file_every_ > 0 && !file_opened_) {
    open_file(file_append_);
    file_opened_ = true;
  }
  if (file_every_ > 0 && update->ntimestep % file_every_ == 0) write_file_row();
}

// Radius-ratio nodes built so far in the tables of all atom-type pairs.
int FixLiquidBridge::built_table_nodes() const {
  int nodes = 0;
  for (int t = 1; t <= atom->ntypes; ++t)
    for (int u = t; u <= atom->ntypes; ++u) nodes += contact_->table(t, u).built_nodes();
  return nodes;
}

void FixLiquidBridge::post_run() {
  if (getenv("LIQUID_FIX_STATS") && comm->me == 0 && screen) {
    fprintf(screen, "fix liquid/bridge: %ld root-find passes of model suction\n",
            suction_evaluations_);
    // init prepares every radius ratio of the grains' range: none should be
    // built inside the run (each costs 0.2-0.9 s of Young-Laplace solves)
    fprintf(screen, "fix liquid/bridge: %d Young-Laplace table nodes built during the run\n",
            contact_ ? built_table_nodes() - table_nodes_at_init_ : 0);
    fprintf(screen, "fix liquid/bridge: contact lists: %ld steps from the pair loop, %ld by "
            "a pass of the fix%s\n", pair_list_steps_, own_pass_steps_,
            check_contacts_ ? " (every pair loop's list checked against a pass)" : "");
  }
  if (!initialized_ || !pair_) {
    history_in_list_ = false;
    return;
  }
  measure_before_rebuild();  // grains may be deleted before the next run
  for (int i = 0; i < atom->nlocal; ++i) history_tag_[i] = atom->tag[i];
  // Store the contact history with the grains now, while the neighbour list
  // is valid. Else LIGGGHTS copies it from the list at the next run's setup,
  // after commands between runs (displace_atoms, create_atoms) may have
  // moved grains between processors or reordered them, so that the list's
  // indices point at other grains.
  store_history_with_grains();
}

// LIGGGHTS copies the contact history from the neighbour list to the grains
// (FixContactHistory's partner arrays) before each rebuild, and a restart
// file holds that copy. A restart written during a run (`restart N`) forces a
// rebuild at the start of its step, so without this the file would hold the
// bridges of the step before, next to the films, positions and balance of
// its own step: the liquid this step moved between bridges and films would
// be counted twice or lost when the run goes on from the file (M1 stopped
// there with "liquid was lost unaccounted"). Between runs the copy is current
// (post_run) and the list may not be built yet (after read_restart): no copy.
void FixLiquidBridge::store_history_with_grains() {
  if (!history_in_list_ || !pair_) return;
  if (FixContactHistory* history = pair_->get_fix_history()) history->pre_exchange();
  history_in_list_ = false;
}

// Every rebuild step, before LIGGGHTS' exchange (which drops the grains that
// left the box) and its new neighbour list: the liquid and the grains now.
void FixLiquidBridge::pre_exchange() {
  if (!initialized_ || !pair_) return;
  measure_before_rebuild();
  rebuild_pending_ = true;
}

void FixLiquidBridge::measure_before_rebuild() {
  double local[2] = {0.0, 0.0}, global[2];
  for (int i = 0; i < atom->nlocal; ++i) {
    if (film_[i] == kPendingFilm) continue;  // created since: not yet in the balance
    local[0] += film_[i];
    local[1] += 1.0;
  }
  for_each_contact([&](Contact& c) {
    if (*c.volume > 0.0) local[0] += *c.volume * c.ends();
  });
  MPI_Allreduce(local, global, 2, MPI_DOUBLE, MPI_SUM, world);
  before_total_ = global[0];
  before_grains_ = global[1];
  before_valid_ = true;
}

/* --------------- grains deleted, lost, created; rebuilds --------------- */

// Before the setup's neighbour build: `delete_atoms` (compress yes, the
// default) gives the grains new IDs 1..N, while the contact history still
// names each bridge's partner by its old ID, so the next neighbour build
// would attach bridges to the wrong pairs or drop them. Every grain carries
// its old ID (history_tag_); rename the partners. A partner that was deleted
// leaves its bridge's half on this grain as film (its own half, and its
// film, are accounted as removed in reconcile_after_rebuild()).
void FixLiquidBridge::setup_pre_exchange() {
  if (!initialized_ || !pair_) return;
  remap_history_partners();
}

void FixLiquidBridge::remap_history_partners() {
  FixContactHistory* history = pair_->get_fix_history();
  if (!history) return;
  const int nlocal = atom->nlocal;
  int* tag = atom->tag;
  int changed_local = 0, changed = 0;
  for (int i = 0; i < nlocal; ++i)
    if (history_tag_[i] > 0 && history_tag_[i] != tag[i]) changed_local = 1;
  MPI_Allreduce(&changed_local, &changed, 1, MPI_INT, MPI_MAX, world);
  if (!changed) return;

  // (old ID, new ID) of every grain, on every processor (setup only).
  std::vector<int> mine;
  mine.reserve(2 * nlocal);
  for (int i = 0; i < nlocal; ++i)
    if (history_tag_[i] > 0) {
      mine.push_back(history_tag_[i]);
      mine.push_back(tag[i]);
    }
  int nmine = static_cast<int>(mine.size());
  std::vector<int> counts(comm->nprocs), offsets(comm->nprocs, 0);
  MPI_Allgather(&nmine, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  for (int p = 1; p < comm->nprocs; ++p) offsets[p] = offsets[p - 1] + counts[p - 1];
  std::vector<int> all(offsets.back() + counts.back());
  MPI_Allgatherv(mine.data(), nmine, MPI_INT, all.data(), counts.data(), offsets.data(), MPI_INT,
                 world);
  std::vector<std::pair<int, int>> renamed;
  renamed.reserve(all.size() / 2);
  for (size_t k = 0; k + 1 < all.size(); k += 2) renamed.emplace_back(all[k], all[k + 1]);
  std::sort(renamed.begin(), renamed.end());

  int** partners = liquid::detail::history_partners(history);
  const int dnum = history->get_dnum();
  for (int i = 0; i < nlocal; ++i)
    for (int k = 0; k < history->n_partner(i); ++k) {
      int& partner = partners[i][k];
      auto it = std::lower_bound(renamed.begin(), renamed.end(), std::make_pair(partner, 0));
      if (it != renamed.end() && it->first == partner) {
        partner = it->second;
        continue;
      }
      double* values = history->contacthistory(i, k);
      if (values[volume_offset_] > 0.0) film_[i] += 0.5 * values[volume_offset_];
      for (int d = 0; d < dnum; ++d) values[d] = 0.0;
      partner = 0;  // no grain has ID 0: the entry is dropped
    }
  for (int i = 0; i < nlocal; ++i) history_tag_[i] = tag[i];
}

// After every neighbour-list rebuild (and at setup): LIGGGHTS has moved the
// grains between processors, dropped those that left the simulation, and
// rebuilt each pair's history from the per-grain copy it keeps (FixContact
// History's partner arrays, which still hold each grain's bridges from
// before). Accounts for what changed:
// - grains gone (left the box, deleted): their films and half of each of
//   their bridges are removed (measured: the liquid before the rebuild minus
//   what the remaining grains carried through it);
// - a bridge whose history LIGGGHTS dropped (gap beyond the reach at the
//   rebuild, or its partner gone): each remaining grain keeps its half as
//   film; with both grains still present it counts as a lost bridge;
// - grains created since (fix insert/*, create_atoms): their films are set
//   and accounted as added.
void FixLiquidBridge::reconcile_after_rebuild() {
  FixContactHistory* history = pair_->get_fix_history();
  const int nlocal = atom->nlocal;
  std::vector<double> partner_count(nlocal, 0.0), list_count(nlocal, 0.0);
  // sums: liquid carried, grains, added, ends dropped, list liquid, partner liquid
  double local[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}, global[6];
  for (int i = 0; i < nlocal; ++i) {
    if (film_[i] == kPendingFilm) {
      film_[i] = pending_film(i);
      local[2] += film_[i];
      continue;
    }
    local[0] += film_[i];
    local[1] += 1.0;
    if (!history) continue;
    for (int k = 0; k < history->n_partner(i); ++k) {
      const double V = history->contacthistory(i, k)[volume_offset_];
      if (V <= 0.0) continue;
      local[0] += 0.5 * V;
      local[5] += 0.5 * V;
      partner_count[i] += 1.0;
    }
  }
  for_each_contact([&](Contact& c) {
    if (*c.volume <= 0.0) return;
    list_count[c.i] += 1.0;
    if (c.j_owned) list_count[c.j] += 1.0;
    local[4] += *c.volume * c.ends();
  });
  for (int i = 0; i < nlocal; ++i) local[3] += std::max(partner_count[i] - list_count[i], 0.0);
  MPI_Allreduce(local, global, 6, MPI_DOUBLE, MPI_SUM, world);
  added_ += global[2];
  double dropped_liquid = 0.0;
  if (history && global[3] > 0.0) {
    // Rare: find the dropped entries, give their halves to the grains.
    std::set<std::pair<int, int>> restored;  // (grain, partner ID)
    int* tag = atom->tag;
    for_each_contact([&](Contact& c) {
      if (*c.volume <= 0.0) return;
      restored.emplace(c.i, tag[c.j]);
      if (c.j_owned) restored.emplace(c.j, tag[c.i]);
    });
    double dropped_local = 0.0;
    std::vector<int> partners_local;  // of the dropped bridge ends
    for (int i = 0; i < nlocal; ++i) {
      if (partner_count[i] <= list_count[i]) continue;
      for (int k = 0; k < history->n_partner(i); ++k) {
        const double V = history->contacthistory(i, k)[volume_offset_];
        const int partner = history->partner(i, k);
        if (V <= 0.0 || restored.count({i, partner})) continue;
        film_[i] += 0.5 * V;
        dropped_local += 0.5 * V;
        partners_local.push_back(partner);
      }
    }
    MPI_Allreduce(&dropped_local, &dropped_liquid, 1, MPI_DOUBLE, MPI_SUM, world);
    // A dropped bridge whose partner still exists (anywhere) is a lost
    // bridge, each end counting half; one with a partner gone is not.
    int n_local = static_cast<int>(partners_local.size());
    std::vector<int> counts(comm->nprocs), offsets(comm->nprocs, 0);
    MPI_Allgather(&n_local, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
    for (int p = 1; p < comm->nprocs; ++p) offsets[p] = offsets[p - 1] + counts[p - 1];
    const int n_all = offsets.back() + counts.back();
    std::vector<int> partners_all(n_all), exists_local(n_all, 0), exists(n_all, 0);
    MPI_Allgatherv(partners_local.data(), n_local, MPI_INT, partners_all.data(), counts.data(),
                   offsets.data(), MPI_INT, world);
    for (int k = 0; k < n_all; ++k) {
      const int m = partners_all[k] > 0 ? atom->map(partners_all[k]) : -1;
      exists_local[k] = m >= 0 && m < nlocal;
    }
    MPI_Allreduce(exists_local.data(), exists.data(), n_all, MPI_INT, MPI_MAX, world);
    lost_bridges_ += 0.5 * std::count(exists.begin(), exists.end(), 1);
  }
  // What the rebuilt list holds must be what the grains carried minus what
  // became film just now: anything else is liquid LIGGGHTS changed unseen.
  const double carried = global[5], held = global[4];
  const double scale = std::max(carried, initial_total_ + added_);
  if (std::fabs(carried - dropped_liquid - held) > 1e-9 * scale) {
    char msg[512];
    snprintf(msg, sizeof msg,
             "the contact history holds %.15g m^3 of bridge liquid after LIGGGHTS' neighbour "
             "list rebuild, but the grains carried %.15g m^3 into it (%.15g m^3 of it became "
             "film): LIGGGHTS rebuilt the bridges' history wrongly, and liquid would be lost "
             "(a grain touching two periodic images of another: the box must be wider than "
             "two neighbour reaches)",
             held, carried, dropped_liquid);
    fail_all(msg);
  }
  // Grains gone: only then is the difference more than round-off.
  if (before_valid_ && global[1] < before_grains_) removed_ += before_total_ - global[0];
  before_valid_ = false;
}

double FixLiquidBridge::pending_film(int i) const {
  if (!(atom->mask[i] & groupbit)) return 0.0;
  if (insert_content_ > 0.0)
    return insert_content_ * 4.0 / 3.0 * M_PI * std::pow(atom->radius[i], 3);
  return insert_film_;
}

// Before the run: every bridge must rupture inside the pair loop's reach
// (else its liquid could leave the neighbour list unseen).
void FixLiquidBridge::check_bridges_in_reach() {
  double* radius = atom->radius;
  int* type = atom->type;
  double worst_local = 0.0, worst = 0.0;
  for_each_contact([&](Contact& c) {
    if (*c.volume <= 0.0) return;
    const double s_c = contact_->rupture_distance(type[c.i], type[c.j], radius[c.i], radius[c.j],
                                                  *c.volume);
    worst_local = std::max(worst_local, (s_c + neighbor->skin) / (radius[c.i] + radius[c.j]));
  });
  MPI_Allreduce(&worst_local, &worst, 1, MPI_DOUBLE, MPI_MAX, world);
  if (worst > neighbor->contactDistanceFactor - 1.0) {
    char msg[384];
    snprintf(msg, sizeof msg,
             "bridges rupture at gaps up to %g (R_i+R_j) with the margin of one skin, beyond "
             "the neighbor list's reach %g (R_i+R_j); raise max_bridge_volume",
             worst, neighbor->contactDistanceFactor - 1.0);
    fail_all(msg);
  }
}

// Explicit film flow is stable while mu dt (n_i + n_j) |dP/dV| < 1 for every
// bridge (n: bridges per grain): check at the start of each run.
void FixLiquidBridge::check_film_flow_stability() {
  double* radius = atom->radius;
  int* type = atom->type;
  std::vector<double> count(atom->nlocal + atom->nghost, 0.0);
  for_each_contact([&](Contact& c) {
    if (*c.volume <= 0.0) return;
    count[c.i] += 1.0;
    if (c.j_owned) count[c.j] += 1.0;
  });
  resize_scratch();
  for (int i = 0; i < atom->nlocal; ++i) pressure_sums_[2 * i + 1] = count[i];
  forward(CommStage::Pressure, 2);
  double worst_local = 0.0, worst = 0.0;
  for_each_contact([&](Contact& c) {
    const double V = *c.volume;
    if (V <= 0.0) return;
    auto P = [&](double vol) {
      return contact_->laplace_pressure(type[c.i], type[c.j], radius[c.i], radius[c.j], vol, c.gap);
    };
    const double dPdV = std::fabs(P(1.01 * V) - P(0.99 * V)) / (0.02 * V);
    const double n = pressure_sums_[2 * c.i + 1] + pressure_sums_[2 * c.j + 1];
    worst_local = std::max(worst_local, mu_ * update->dt * n * dPdV);
  });
  MPI_Allreduce(&worst_local, &worst, 1, MPI_DOUBLE, MPI_MAX, world);
  if (worst >= 1.0) {
    char msg[384];
    snprintf(msg, sizeof msg,
             "film flow with mu = %g and timestep %g is unstable "
             "(mu*dt*n*|dP/dV| = %g >= 1); lower mu or the timestep", mu_, update->dt, worst);
    error->fix_error(FLERR, this, msg);
  }
}

// "Initially, all bridges have the same amount of liquid" (the paper): every
// contact touching at the start gets V0; with liquid_content, V0 spreads the
// liquid evenly over them (as film if there is no contact yet).
void FixLiquidBridge::initialise_bridges() {
  double local_count[2] = {0.0, 0.0}, counts[2];  // touching contacts, bridges already there
  for_each_contact([&](Contact& c) {
    if (*c.volume > 0.0) local_count[1] += c.ends();
    if (c.gap < 0.0) local_count[0] += c.ends();
  }, true);
  MPI_Allreduce(local_count, counts, 2, MPI_DOUBLE, MPI_SUM, world);
  if (counts[1] > 0.0) {
    char msg[512];
    snprintf(msg, sizeof msg,
             "the contact history already holds %.0f liquid bridges this fix did not set up "
             "(a restart file written with another fix liquid/bridge ID?); define the fix "
             "with the ID it had, so that it continues from their liquid", counts[1]);
    fail_all(msg);
  }
  for_each_contact([&](Contact& c) { *c.volume = 0.0; }, true);
  const double count = counts[0];
  double ngrains = 0.0;
  const double solid = grain_solid_volume_sum(ngrains);
  if (ngrains == 0.0 && liquid_content_ > 0.0 && insert_film_ <= 0.0 && insert_content_ <= 0.0)
    fail_all("liquid_content is a fraction of the grains' volume, but the group has no grain "
             "at the first run; give grains inserted later their liquid with insert_film or "
             "insert_liquid_content");
  const double total = initial_volume_ > 0.0 ? initial_volume_ * count : liquid_content_ * solid;
  const double v0 = count > 0.0 ? total / count : 0.0;
  for_each_contact([&](Contact& c) {
    if (c.gap < 0.0) *c.volume = v0;
  });
  const double film0 = (count > 0.0 || ngrains == 0.0) ? 0.0 : total / ngrains;
  for (int i = 0; i < atom->nlocal; ++i) film_[i] = (atom->mask[i] & groupbit) ? film0 : 0.0;
  if (formation_volume_ <= 0.0)  // with no grain yet: from what inserted grains bring
    formation_volume_ = 0.05 * (v0 > 0.0 ? v0 : (ngrains > 0.0 ? total / ngrains : 2.0 * insert_film_));
  initial_total_ = total;
  initialized_ = true;
  setup_content_ = liquid_content_;
  setup_volume_ = initial_volume_;
  if (comm->me == 0) {
    char msg[256];
    snprintf(msg, sizeof msg,
             "fix liquid/bridge: %.0f initial bridges of %g m^3, total liquid %g m^3, "
             "new bridges %g m^3\n", count, v0, total, formation_volume_);
    if (screen) fputs(msg, screen);
    if (logfile) fputs(msg, logfile);
  }
}

void FixLiquidBridge::post_force(int) {
  history_in_list_ = true;  // (again after a restart file written in the run)
  pair_list_usable_ = !rebuild_pending_;  // a reconciliation may change volumes
  if (rebuild_pending_) {
    reconcile_after_rebuild();
    rebuild_pending_ = false;
  }
  if (model_ == Model::Migration) migration_step();
  else suction_step(update->ntimestep % suction_every_ == 0);
  if (file_every_ > 0 && !file_opened_) {
    open_file(file_append_);
    file_opened_ = true;
  }
  if (file_every_ > 0 && update->ntimestep % file_every_ == 0) write_file_row();
}

// One step of M2. One pass over the neighbour list collects the bridged
// or touching contacts; the first stage on them finds ruptures and new
// contacts and sums each owned grain's bridges; one allreduce tells every
// processor whether the (rarer) exchange stages are needed.
void FixLiquidBridge::migration_step() {
  resize_scratch();
  collect_step_contacts();
  double local[2] = {0.0, 0.0}, global[2];  // ruptures, new contacts
  find_ruptures_and_contacts(local);
  MPI_Allreduce(local, global, 2, MPI_DOUBLE, MPI_SUM, world);
  ruptures_ += global[0];
  if (global[0] > 0.0) {
    redistribute_ruptured_liquid();
    if (global[1] > 0.0) sum_bridges_per_grain();  // volumes changed
  }
  if (global[1] > 0.0) formation_stage();
  if (mu_ > 0.0) film_flow_stage();
}

void FixLiquidBridge::collect_step_contacts() {
  if (pair_list_usable_ && contacts_->filled_by_pair_loop(update->ntimestep)) {
    ++pair_list_steps_;
    if (check_contacts_) check_pair_contacts();
    return;
  }
  ++own_pass_steps_;
  contacts_->invalidate();
  std::vector<Contact>& list = step_contacts();
  list.clear();  // keeps its storage
  for_each_contact([&](Contact& c) { list.push_back(c); });
}

// LIQUID_FIX_CHECK_CONTACTS (tests): the pair loop's list must be the one
// this fix's own pass gives, pair by pair and bit for bit.
void FixLiquidBridge::check_pair_contacts() {
  std::vector<Contact> own;
  for_each_contact([&](Contact& c) { own.push_back(c); });
  const std::vector<Contact>& pair = step_contacts();
  size_t k = 0;
  while (k < own.size() && k < pair.size() && own[k].i == pair[k].i && own[k].j == pair[k].j &&
         own[k].volume == pair[k].volume && own[k].r == pair[k].r && own[k].gap == pair[k].gap &&
         own[k].n[0] == pair[k].n[0] && own[k].n[1] == pair[k].n[1] && own[k].n[2] == pair[k].n[2])
    ++k;
  if (k == own.size() && k == pair.size()) return;
  char msg[256];
  snprintf(msg, sizeof msg,
           "internal: the pair loop's contact list differs from the neighbour list at step "
           BIGINT_FORMAT " (entry %zu of %zu / %zu)", update->ntimestep, k, pair.size(),
           own.size());
  error->fix_error(FLERR, this, msg);
}

// The Laplace pressure of a bridge, computed once per volume it has.
double FixLiquidBridge::bridge_pressure(Contact& c) {
  if (c.pressure_volume != *c.volume) {
    c.pressure = contact_->laplace_pressure(atom->type[c.i], atom->type[c.j], atom->radius[c.i],
                                            atom->radius[c.j], *c.volume, c.gap);
    c.pressure_volume = *c.volume;
  }
  return c.pressure;
}

void FixLiquidBridge::sum_bridges_per_grain() {
  std::fill(bridge_sum_.begin(), bridge_sum_.end(), 0.0);
  for (const Contact& c : step_contacts()) {
    if (*c.volume <= 0.0) continue;
    bridge_sum_[c.i] += *c.volume;
    if (c.j_owned) bridge_sum_[c.j] += *c.volume;
  }
}

/* ------------------------- M2: rupture --------------------------------- */

// Rupture (doc/physics.md section 3, M2): a bridge with s >= s_c gives V/2 to
// each grain (recorded here as an event of that grain end, with the
// direction of its rupture point); see redistribute_ruptured_liquid().
void FixLiquidBridge::find_ruptures_and_contacts(double counts[2]) {
  double* radius = atom->radius;
  int* type = atom->type;
  const double reach = neighbor->contactDistanceFactor - 1.0, skin = neighbor->skin;
  for (Contact& c : step_contacts()) {
    const double V = *c.volume;
    if (V <= 0.0) {
      if (c.gap < 0.0) {  // touching without a bridge: a new contact
        new_count_[c.i] += 1.0;
        if (c.j_owned) new_count_[c.j] += 1.0;
        counts[1] += c.ends();
      }
      continue;
    }
    if (c.gap > 0.0) {  // only a separated bridge can rupture
      const double Ri = radius[c.i], Rj = radius[c.j];
      const double s_c = contact_->rupture_distance(type[c.i], type[c.j], Ri, Rj, V);
      if (!capillary::bridge_in_reach(s_c, skin, reach, Ri, Rj)) report_out_of_reach(V, s_c);
      if (c.gap >= s_c) {
        const double toward_j[3] = {-c.n[0], -c.n[1], -c.n[2]};
        events(c.i).record(toward_j, 0.5 * V);
        if (c.j_owned) events(c.j).record(c.n, 0.5 * V);
        counts[0] += c.ends();
        *c.volume = 0.0;
        continue;
      }
    }
    bridge_sum_[c.i] += V;
    if (c.j_owned) bridge_sum_[c.j] += V;
  }
}

// ... then each half goes instantly to that grain's other bridges i with
// dV_i = A (P_f - P_i) / L_i, or stays as film if there is none.
void FixLiquidBridge::redistribute_ruptured_liquid() {
  double* radius = atom->radius;
  const double gamma = contact_->surface_tension();
  const size_t n = static_cast<size_t>(atom->nlocal + atom->nghost);
  std::fill(weight_sums_.begin(), weight_sums_.begin() + n * kMaxEvents, 0.0);
  forward(CommStage::Events, kEventStride);

  // Weight of a surviving bridge at grain end g for event k.
  auto weight = [&](int g, const double dir[3], double pressure, int k) {
    return capillary::rupture_weight(radius[g], gamma, dir, events(g).direction(k), pressure);
  };

  // Normalisation A per grain and event, summed at owned ends.
  for (Contact& c : step_contacts()) {
    const GrainEvents ev_i = events(c.i), ev_j = events(c.j);
    if (*c.volume <= 0.0 || !(ev_i.any() || (c.j_owned && ev_j.any()))) continue;
    const double P = bridge_pressure(c);
    const double toward_j[3] = {-c.n[0], -c.n[1], -c.n[2]};
    for (int k = 0; k < ev_i.count(); ++k)
      weight_sums_[c.i * kMaxEvents + k] += weight(c.i, toward_j, P, k);
    if (c.j_owned)
      for (int k = 0; k < ev_j.count(); ++k)
        weight_sums_[c.j * kMaxEvents + k] += weight(c.j, c.n, P, k);
  }
  // A grain with no other bridge keeps the liquid as film.
  for (int g = 0; g < atom->nlocal; ++g) {
    const GrainEvents ev = events(g);
    for (int k = 0; k < ev.count(); ++k)
      if (weight_sums_[g * kMaxEvents + k] <= 0.0) film_[g] += ev.half_volume(k);
  }

  forward(CommStage::Weights, kMaxEvents);

  // Every copy of every surviving bridge takes its share from both ends.
  for (Contact& c : step_contacts()) {
    if (*c.volume <= 0.0 || !(events(c.i).any() || events(c.j).any())) continue;
    const double P = bridge_pressure(c);
    const double toward_j[3] = {-c.n[0], -c.n[1], -c.n[2]};
    double received = 0.0;
    for (int end = 0; end < 2; ++end) {
      const int g = end == 0 ? c.i : c.j;
      const double* dir = end == 0 ? toward_j : c.n;
      const GrainEvents ev = events(g);
      for (int k = 0; k < ev.count(); ++k) {
        const double A = weight_sums_[g * kMaxEvents + k];
        if (A > 0.0) received += ev.half_volume(k) * weight(g, dir, P, k) / A;
      }
    }
    *c.volume += received;
  }
}

/* ------------------------- M2: formation ------------------------------- */

// Formation (doc/physics.md section 3, M2): a new contact's bridge takes its
// volume from the two grains' films first, then from their other bridges.
// A grain's film is liquid swollen by an earlier rupture at positive
// pressure, so all of it goes into the grain's new bridges; only what is
// missing to formation_volume/2 per grain end is drawn from its bridges
// (capillary::formation_draw). Called only when some processor has a new
// contact; where no grain end supplies anything the update leaves every
// volume as it is (new ones 0, the others times exactly 1).
void FixLiquidBridge::formation_stage() {
  for (int g = 0; g < atom->nlocal; ++g) {
    formation_[2 * g] = formation_[2 * g + 1] = 0.0;
    if (new_count_[g] == 0.0) continue;
    const capillary::FormationDraw d =
        capillary::formation_draw(formation_volume_, new_count_[g], film_[g], bridge_sum_[g]);
    film_[g] = 0.0;
    formation_[2 * g] = d.supply;
    formation_[2 * g + 1] = d.draw_fraction;
  }

  forward(CommStage::Formation, 2);

  double local_formed = 0.0;
  for (Contact& c : step_contacts()) {
    const double supply_i = formation_[2 * c.i], supply_j = formation_[2 * c.j];
    if (*c.volume <= 0.0 && c.gap < 0.0) {  // a new contact
      *c.volume = supply_i + supply_j;
      if (*c.volume > 0.0) local_formed += c.ends();
    } else if (*c.volume > 0.0) {
      *c.volume *= 1.0 - formation_[2 * c.i + 1] - formation_[2 * c.j + 1];
    }
  }
  double formed = 0.0;
  MPI_Allreduce(&local_formed, &formed, 1, MPI_DOUBLE, MPI_SUM, world);
  formations_ += formed;
}

/* ------------------------- M2: film flow ------------------------------- */

// Film flow (doc/physics.md section 3): dV_i/dt = mu sum_j (P_j - P_i) over the
// bridges j sharing a grain with i; per grain end this is S_g - n_g P_i.
void FixLiquidBridge::film_flow_stage() {
  std::fill(pressure_sums_.begin(), pressure_sums_.begin() + 2 * (atom->nlocal + atom->nghost), 0.0);
  for (Contact& c : step_contacts()) {
    if (*c.volume <= 0.0) continue;
    const double P = bridge_pressure(c);
    pressure_sums_[2 * c.i] += P;
    pressure_sums_[2 * c.i + 1] += 1.0;
    if (c.j_owned) {
      pressure_sums_[2 * c.j] += P;
      pressure_sums_[2 * c.j + 1] += 1.0;
    }
  }
  forward(CommStage::Pressure, 2);
  const double rate = mu_ * update->dt;
  for (Contact& c : step_contacts()) {
    const double V = *c.volume;
    if (V <= 0.0) continue;
    const double P = bridge_pressure(c);  // kept from the pass above
    const double dV = capillary::film_flow_increment(rate, pressure_sums_[2 * c.i],
                                                     pressure_sums_[2 * c.i + 1],
                                                     pressure_sums_[2 * c.j],
                                                     pressure_sums_[2 * c.j + 1], P);
    if (!capillary::film_flow_step_stable(V, dV)) {
      char msg[384];
      snprintf(msg, sizeof msg,
               "Fix liquid/bridge (id %s): film flow is unstable with mu = %g and timestep %g "
               "(a bridge of %g m^3 would lose %g m^3 in one step); lower mu or the timestep",
               id, mu_, update->dt, V, -dV);
      error->one(FLERR, msg);
    }
    *c.volume = V + dV;
  }
}

/* ------------------------- M1: suction --------------------------------- */

// M1 (doc/physics.md section 3): all bridges share one Laplace pressure, chosen
// so that the total liquid is conserved; V_i = V(P, s_i).
void FixLiquidBridge::suction_step(bool solve) {
  double* radius = atom->radius;
  int* type = atom->type;
  collect_step_contacts();
  const double reach = neighbor->contactDistanceFactor - 1.0, skin = neighbor->skin;
  if (!solve) {
    // Between solves: a bridge stretched past s_c gives V/2 to each grain
    // as film, collected into the bridges at the next solve.
    double local_ruptures = 0.0;
    for (Contact& c : step_contacts()) {
      const double V = *c.volume;
      if (V <= 0.0) continue;
      const double s_c =
          contact_->rupture_distance(type[c.i], type[c.j], radius[c.i], radius[c.j], V);
      if (!capillary::bridge_in_reach(s_c, skin, reach, radius[c.i], radius[c.j]))
        report_out_of_reach(V, s_c);
      if (c.gap < s_c) continue;
      film_[c.i] += 0.5 * V;
      if (c.j_owned) film_[c.j] += 0.5 * V;
      local_ruptures += c.ends();
      *c.volume = 0.0;
    }
    double global = 0.0;
    MPI_Allreduce(&local_ruptures, &global, 1, MPI_DOUBLE, MPI_SUM, world);
    ruptures_ += global;
    return;
  }
  double in_bridges, in_films, nbridges;
  const double total = totals(in_bridges, in_films, nbridges, true);
  // M1 holds all liquid in one balance: check it before redistributing.
  const double expected = initial_total_ + added_ - removed_;
  if (std::fabs(total - expected) > 1e-9 * std::max(balance_reference(), total)) {
    char msg[512];
    snprintf(msg, sizeof msg,
             "model suction finds %.15g m^3 of liquid where the balance expects %.15g m^3 "
             "(initial + added - removed): liquid was lost unaccounted; please report this",
             total, expected);
    fail_all(msg);
  }
  const double P = solve_suction_pressure(total);
  if (P == 0.0) return;  // no bridge can hold liquid now: keep it as film
  suction_pressure_ = P;
  // Every candidate contact takes V(P, s); the rest of the liquid waits as film.
  double local[3] = {0.0, 0.0, 0.0}, global[3];  // sum, formed, ruptured
  std::vector<Contact>& contacts = step_contacts();
  for (size_t k = 0; k < contacts.size(); ++k) {  // all candidates: bridged or touching
    Contact& c = contacts[k];
    const double before = *c.volume;
    const bool candidate = before > 0.0 || c.gap < 0.0;
    const double V = !candidate ? 0.0 : trial_valid_ ? trial_volumes_[k] : suction_volume(c, P, nullptr);
    *c.volume = V;
    if (V > 0.0) {  // in reach until the next solve (with a skin's margin)
      const double s_c =
          contact_->rupture_distance(type[c.i], type[c.j], radius[c.i], radius[c.j], V);
      if (!capillary::bridge_in_reach(s_c, skin, reach, radius[c.i], radius[c.j]))
        report_out_of_reach(V, s_c);
    }
    local[0] += V * c.ends();
    if (V > 0.0 && before <= 0.0) local[1] += c.ends();
    if (V <= 0.0 && before > 0.0) local[2] += c.ends();
  }
  MPI_Allreduce(local, global, 3, MPI_DOUBLE, MPI_SUM, world);
  formations_ += global[1];
  ruptures_ += global[2];
  // sum_i V(P, s_i) jumps where a bridge starts to exist (its smallest
  // stable volume at that gap), so P is taken on the side where the bridges
  // hold at most the total; the rest waits as film, evenly on the grains.
  double ngrains = 0.0;
  grain_solid_volume_sum(ngrains);
  const double rest_per_grain = std::max(total - global[0], 0.0) / ngrains;
  for (int i = 0; i < atom->nlocal; ++i)
    film_[i] = (atom->mask[i] & groupbit) ? rest_per_grain : 0.0;
}

// V(P, s) of a contact for model M1, and (if asked) dV/dP at fixed gap, 0
// where there is no bridge.
double FixLiquidBridge::suction_volume(const Contact& c, double pressure,
                                       double* dvolume_dpressure,
                                       capillary::LaplaceTable::VolumeScan* scan) {
  // the slope from the table's interpolant (capillary/laplace_table.h)
  return contact_->volume_at_pressure(atom->type[c.i], atom->type[c.j], atom->radius[c.i],
                                      atom->radius[c.j], pressure, c.gap, dvolume_dpressure, scan);
}

// Root of sum_i V(P, s_i) = total in x = ln(-P / (gamma/<R>)), the volumes
// falling as the suction rises: a bracketed, safeguarded Newton iteration
// (capillary::solve_suction_root) from the last pressure, with the slope
// sum_i dV_i/dP * dP/dx, one allreduce per iteration over the step's
// contacts. sum V(P) jumps where a bridge starts to exist, so the side
// holding at most the total is returned. Returns 0 if no bridge can exist.
double FixLiquidBridge::solve_suction_pressure(double total) {
  double* radius = atom->radius;
  double rsum_local[2] = {0.0, 0.0}, rsum[2];
  for (int i = 0; i < atom->nlocal; ++i)
    if (atom->mask[i] & groupbit) { rsum_local[0] += radius[i]; rsum_local[1] += 1.0; }
  MPI_Allreduce(rsum_local, rsum, 2, MPI_DOUBLE, MPI_SUM, world);
  if (rsum[1] == 0.0) return 0.0;
  const double scale = contact_->surface_tension() / (rsum[0] / rsum[1]);
  const std::vector<Contact>& contacts = step_contacts();
  trial_volumes_.resize(contacts.size());
  // the gaps hold still during the solve: each bridge's volume scan is kept
  // from pass to pass (LaplaceTable::VolumeScan, the same volumes bit for bit)
  trial_scans_.assign(contacts.size(), capillary::LaplaceTable::VolumeScan{});
  auto excess = [&](double x) {  // liquid held at x minus the total, and d/dx
    const double P = -scale * std::exp(x);
    double local[2] = {0.0, 0.0}, global[2];
    for (size_t k = 0; k < contacts.size(); ++k) {
      const Contact& c = contacts[k];
      double V = 0.0, dVdP = 0.0;
      if (*c.volume > 0.0 || c.gap < 0.0) {  // (the list's rule, to round-off)
        V = suction_volume(c, P, &dVdP, &trial_scans_[k]);
        local[0] += c.ends() * V;
        local[1] += c.ends() * dVdP;
      }
      trial_volumes_[k] = V;
    }
    MPI_Allreduce(local, global, 2, MPI_DOUBLE, MPI_SUM, world);
    ++suction_evaluations_;
    trial_x_ = x;
    return capillary::ValueAndSlope{global[0] - total, global[1] * P};  // dP/dx = P
  };
  const double x_min = std::log(1e-3), x_max = std::log(1e6);
  double x0 = suction_pressure_ < 0.0 ? std::log(-suction_pressure_ / scale) : std::log(10.0);
  x0 = std::min(std::max(x0, x_min), x_max);
  double x = x0;
  trial_valid_ = false;
  switch (capillary::solve_suction_root(excess, x0, x_min, x_max, total, kSuctionTolerance, x)) {
    case capillary::BracketResult::Found:
    case capillary::BracketResult::HoldsLess:  // the rest waits as film
      // the last pass ran at the root: its volumes are the ones to set (every rank
      // evaluates the same x sequence, so all agree on this)
      trial_valid_ = trial_x_ == x;
      return -scale * std::exp(x);
    case capillary::BracketResult::NoBridge: break;
  }
  return 0.0;
}

/* ------------------------- outputs ------------------------------------- */

double FixLiquidBridge::totals(double& in_bridges, double& in_films, double& nbridges,
                               bool from_step_contacts) {
  double local[3] = {0.0, 0.0, 0.0}, global[3];
  auto add = [&](const Contact& c) {
    if (*c.volume <= 0.0) return;
    local[0] += *c.volume * c.ends();
    local[2] += c.ends();
  };
  if (from_step_contacts)
    for (const Contact& c : step_contacts()) add(c);
  else
    for_each_contact(add);
  for (int i = 0; i < atom->nlocal; ++i) local[1] += film_value(film_[i]);
  MPI_Allreduce(local, global, 3, MPI_DOUBLE, MPI_SUM, world);
  in_bridges = global[0];
  in_films = global[1];
  nbridges = global[2];
  return in_bridges + in_films;
}

// The balance's scale: the initial liquid, or if the simulation started dry
// the liquid added since.
double FixLiquidBridge::balance_reference() const {
  return initial_total_ > 0.0 ? initial_total_ : added_;
}

void FixLiquidBridge::vector_values(double* values) {
  double in_bridges = 0.0, in_films = 0.0, nbridges = 0.0, total = 0.0;
  if (pair_) total = totals(in_bridges, in_films, nbridges);
  values[TOTAL_LIQUID] = total;
  values[BRIDGE_LIQUID] = in_bridges;
  values[FILM_LIQUID] = in_films;
  values[BRIDGE_COUNT] = nbridges;
  values[RUPTURES] = ruptures_;
  values[FORMATIONS] = formations_;
  values[BALANCE] = capillary::liquid_balance(total, initial_total_, added_, removed_);
  values[SUCTION_PRESSURE] = suction_pressure_;
  values[ADDED] = added_;
  values[REMOVED] = removed_;
  values[LOST_BRIDGES] = lost_bridges_;
}

double FixLiquidBridge::compute_vector(int n) {
  switch (n) {  // the counters need no pass over the bridges
    case RUPTURES: return ruptures_;
    case FORMATIONS: return formations_;
    case SUCTION_PRESSURE: return suction_pressure_;
    case ADDED: return added_;
    case REMOVED: return removed_;
    case LOST_BRIDGES: return lost_bridges_;
  }
  double values[VECTOR_SIZE];
  vector_values(values);
  return n >= 0 && n < VECTOR_SIZE ? values[n] : 0.0;
}

void FixLiquidBridge::liquid_per_atom(std::vector<double>& liquid) {
  liquid.assign(atom->nlocal, 0.0);
  for (int i = 0; i < atom->nlocal; ++i) liquid[i] = film_value(film_[i]);
  if (!pair_) return;
  for_each_contact([&](Contact& c) {
    if (*c.volume <= 0.0) return;
    liquid[c.i] += 0.5 * *c.volume;
    if (c.j_owned) liquid[c.j] += 0.5 * *c.volume;
  });
}

void FixLiquidBridge::bridge_rows(std::vector<BridgeRow>& rows) {
  rows.clear();
  if (!pair_) return;
  double** x = atom->x;
  double* radius = atom->radius;
  int* type = atom->type;
  int* tag = atom->tag;
  for_each_contact([&](Contact& c) {
    // One row per bridge world-wide: a copy shared with a ghost is listed by
    // the processor owning the grain with the smaller ID.
    if (*c.volume <= 0.0 || (!c.j_owned && tag[c.i] > tag[c.j])) return;
    BridgeRow row;
    row.tag_i = tag[c.i];
    row.tag_j = tag[c.j];
    for (int k = 0; k < 3; ++k) row.point[k] = x[c.i][k] - c.n[k] * (radius[c.i] + 0.5 * c.gap);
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
  return atom->nmax * (sizeof(double) + sizeof(int)) +
         (events_.capacity() + weight_sums_.capacity() + formation_.capacity() +
          pressure_sums_.capacity() + new_count_.capacity() + bridge_sum_.capacity()) *
             sizeof(double) +
         contacts_->list.capacity() * sizeof(Contact) + trial_volumes_.capacity() * sizeof(double) +
         trial_scans_.capacity() * sizeof(capillary::LaplaceTable::VolumeScan);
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
  film_[i] = initialized_ ? kPendingFilm : 0.0;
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
  store_history_with_grains();
  const std::vector<double> state = global_state();
  if (comm->me == 0) {
    const int size = static_cast<int>(state.size() * sizeof(double));
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(state.data(), sizeof(double), state.size(), fp);
  }
}

// LIGGGHTS hands over the bytes only: a version-2 state starts with its
// marker, a version-1 state (6 values) with the 0/1 `initialized` flag.
void FixLiquidBridge::restart(char* buf) {
  const double* state = reinterpret_cast<double*>(buf);
  set_global_state(state, state[0] == kStateVersion2 ? kStateSize : 6);
  before_valid_ = false;
  file_append_ = true;  // a continued run: its rows go after the earlier run's
  warn_if_setup_changed();
}

void FixLiquidBridge::report_out_of_reach(double volume, double rupture_distance) {
  char msg[384];
  snprintf(msg, sizeof msg,
           "a bridge grew to %g m^3, whose rupture distance %g m plus a margin of one skin "
           "(%g m) is beyond the pair loop's reach; raise max_bridge_volume",
           volume, rupture_distance, neighbor->skin);
  fail_one(msg);
}
