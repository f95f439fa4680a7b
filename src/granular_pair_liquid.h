// The package's own granular pair loop for `pair_style gran ... cohesion
// liquid/bridge` (issue 25; doc/pair_gran_cohesion_liquid_bridge.md, "Cost").
//
// It implements LIGGGHTS' granular pair interface (IGranularPairStyle) over
// the same contact model (ContactModel<GranStyle<...>>: LIGGGHTS' normal,
// tangential and rolling models with cohesion liquid/bridge), registered in
// package_styles.cpp for every combination with this cohesion model, so
// that decks keep their pair_style line. Pairs that touch, and separated
// pairs holding a bridge, get exactly the calls and arithmetic of LIGGGHTS'
// own loop (pair_gran_base.h), in the same order. The difference is the
// common case of the liquid's longer reach: a separated pair without a
// bridge whose contact history is already closed (its last visit ran every
// sub-model's surfacesClose, which zeroes the history, clears the
// tangential, cohesion and rolling flags and sets the normal one) costs a
// distance check, a flag test and a look at its history values, instead of
// the full set-up and the five surfacesClose calls that would leave it as
// it is (the pair is marked as such by a private flag bit, kClosedDry). Results are bit-identical to LIGGGHTS' loop (tests/liggghts/
// test_pair_loop.py compares both, pair by pair).
//
// Not for multicontact surface radii (storeSumDelta) or fix
// insert/stream/predefined's history copies: with those the loop visits
// every pair fully, as LIGGGHTS does.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "fix_insert_stream.h"  // pair_gran_base.h needs it first
#include "pair_gran_base.h"     // (and the fix insert/stream/predefined it knows)
#include "atom.h"
#include "comm.h"
#include "compute_pair_gran_local.h"
#include "contact_models.h"
#include "error.h"
#include "fix_contact_property_atom.h"
#include "fix_rigid.h"
#include "force.h"
#include "granular_pair_style.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair_gran.h"
#include "pointers.h"
#include "settings.h"
#include "update.h"

#include "fix_liquid_bridge.h"
#include "step_contacts.h"

// GCC and Clang: inline every call within the function (flatten).
#if defined(__GNUC__)
#define LIQUID_FLATTEN __attribute__((flatten))
#else
#define LIQUID_FLATTEN
#endif

namespace liquid {

/// The pairs of a neighbour list that the pair loop visits until the next
/// rebuild, counted by the first pass after the rebuild, which keeps only
/// them in the list, at its front (the rest are dormant, LiquidGranularPair):
/// grain ii's are the first count(ii) of its list, numbered from first(ii)
/// on for the force cache. `build`: the timestep of the list's build.
class LiquidActivePairs {
 public:
  bool valid_for(const LAMMPS_NS::NeighList* list, LAMMPS_NS::bigint build) const {
    return list == list_ && build == build_ && list->inum + 1 == static_cast<int>(first_.size());
  }
  void begin(const LAMMPS_NS::NeighList* list, LAMMPS_NS::bigint build) {
    list_ = list;
    build_ = build;
    first_.assign(1, 0);
    size_ = 0;
  }
  void add() { ++size_; }
  void end_atom() { first_.push_back(static_cast<int>(size_)); }
  void invalidate() { list_ = nullptr; }
  long size() const { return size_; }
  long first(int ii) const { return first_[ii]; }
  int count(int ii) const { return first_[ii + 1] - first_[ii]; }

 private:
  const LAMMPS_NS::NeighList* list_ = nullptr;
  LAMMPS_NS::bigint build_ = -1;
  std::vector<int> first_;  // per ii: the number of the pairs kept before its own
  long size_ = 0;
};

template <typename Model>
class LiquidGranularPair : private LAMMPS_NS::Pointers,
                           public LIGGGHTS::PairStyles::IGranularPairStyle {
 public:
  LiquidGranularPair(LAMMPS_NS::LAMMPS* lmp, LAMMPS_NS::PairGran* parent, int64_t hash)
      : Pointers(lmp), cmodel_(lmp, parent, false, hash) {}
  ~LiquidGranularPair() override {
    if (report_stats_ && screen)  // LIQUID_PAIR_LOOP_STATS: for tests and benchmarks
      fprintf(screen, "liquid pair loop: %lld passes (%lld listing), %lld pairs of the lists, "
                      "%lld visited (%lld in the passes between listings)\n", stats_.passes,
              stats_.listing_passes, stats_.list_pairs, stats_.visited, stats_.visited_between);
  }

  int64_t hashcode() override { return cmodel_.hashcode(); }
  bool contact_match(const std::string mtype, const std::string model) override {
    return cmodel_.contact_match(mtype, model);
  }
  int get_history_offset(const std::string name) override {
    return cmodel_.get_history_offset(name);
  }
  double stressStrainExponent() override { return cmodel_.stressStrainExponent(); }

  void settings(int nargs, char** args, LIGGGHTS::IContactHistorySetup* hsetup) override {
    ::Settings keywords(lmp);
    cmodel_.registerSettings(keywords);
    const bool ok = keywords.parseArguments(nargs, args);
    cmodel_.postSettings(hsetup);
    if (!ok) error->all(FLERR, keywords.error_message.c_str());
  }
  // Every run's init (PairGran::init_style) forgets the listed pairs: each
  // run's setup rebuilds the neighbour list and LIGGGHTS then sets
  // neighbor->ncalls back to 0 (Verlet::setup), so a list made in the last
  // run, whose only build was its setup's, would pass for the new one
  // (valid_for: same list, same count, same inum) with stale counts.
  void init_granular() override {
    cmodel_.connectToProperties(force->registry);
    active_.invalidate();
  }

  // The restart file holds the model combination's hash code; reading it
  // back checks that the pair_style line names the same combination.
  void write_restart_settings(FILE* fp) override {
    int64_t hash = cmodel_.hashcode();
    fwrite(&hash, sizeof(int64_t), 1, fp);
  }
  void read_restart_settings(FILE* fp, int64_t hash) override {
    if (comm->me != 0) return;
    int64_t stored = -1;
    if (fread(&stored, sizeof(int64_t), 1, fp) != 1) stored = -1;
    if ((hash != -1 ? hash : stored) != cmodel_.hashcode())
      error->one(FLERR, "wrong pair style loaded!");
  }

  // The whole pass in one function (issue 25): every call in it, down to
  // LIGGGHTS' sub-models (their surfacesIntersect/surfacesClose, which the
  // compiler would otherwise leave as calls at this size) and add_forces, is
  // inlined. 8-12 % off M2's step, bit-identical (bench/RESULTS.md).
  LIQUID_FLATTEN void compute_force(LAMMPS_NS::PairGran* pg, int eflag, int vflag, int addflag) override;

 private:
  using SurfacesIntersectData = LIGGGHTS::ContactModels::SurfacesIntersectData;
  using ForceData = LIGGGHTS::ContactModels::ForceData;

  // A private flag bit (LIGGGHTS uses bits 0-4 and 31): set by this loop
  // after a full surfacesClose that left the pair closed and dry (normal
  // flag only; every sub-model's history zeroed, no bridge). Anything that
  // may change such a pair's history clears it: its next contact (the
  // tangential model sets its flag), a neighbour-list rebuild (LIGGGHTS
  // builds the flags anew, 1 or 0, restoring histories from the grains'
  // copies), and the fix, which writes volumes only at bridged or touching
  // pairs. A pair with flags == closed_and_dry() is skipped: its
  // surfacesClose would leave it as it is.
  static constexpr int kClosedDry = 1 << 29;
  static int closed_and_dry() { return LIGGGHTS::ContactModels::CONTACT_NORMAL_MODEL | kClosedDry; }
  static void mark_if_closed_and_dry(int* flags, const double* history, int dnum) {
    if (!flags || !history || *flags != LIGGGHTS::ContactModels::CONTACT_NORMAL_MODEL) return;
    for (int d = 0; d < dnum; ++d)
      if (history[d] != 0.0) return;
    *flags |= kClosedDry;
  }

  // A pair LIGGGHTS' loop has not touched since the list was built (no flag
  // set: beyond the reach, in the list's skin shell) and whose history is
  // zero. Until the next rebuild LIGGGHTS' loop would at most run its
  // surfacesClose (if it comes within the reach), which keeps the history at
  // zero and sets only the normal model's flag, which no model reads
  // (LIGGGHTS' contact history copies a pair with a flag set, and a copy of
  // zeros restores what a pair without one gets): it is dormant too.
  static bool untouched(const int* flags, const double* history, int dnum) {
    if (*flags != 0) return false;
    for (int d = 0; d < dnum; ++d)
      if (history[d] != 0.0) return false;
    return true;
  }

  void add_forces(LAMMPS_NS::PairGran* pg, int i, int j, int nlocal, bool newton_pair,
                  int addflag);

  // A closed, dry pair whose gap exceeds the skin cannot touch before the
  // next rebuild when LIGGGHTS checks the displacements at every step
  // (neigh_modify every 1 delay 0 check yes: every grain stays within half
  // a skin of where the list was built, radius growth included, at every
  // force evaluation; Neighbor::check_distance). Nothing else changes its
  // history (the fix writes volumes only at bridged or touching pairs), so
  // until the next rebuild such a dormant pair need not be visited at all:
  // its surfacesClose would leave it as it is.
  bool dormant_pairs_stay_dormant() const {
    return neighbor->every == 1 && neighbor->delay == 0 && neighbor->dist_check == 1 &&
           !neighbor->build_once;
  }
  // The gap beyond which a closed dry pair is dormant: the skin, with a
  // margin far above the positions' round-off.
  double dormant_gap() const { return 1.0001 * neighbor->skin; }

  // The force cache of fix liquid/bridge's contacts (none before the
  // cohesion model connects them).
  ContactForceCache* contact_force_cache() {
    auto* fix = static_cast<FixLiquidBridge*>(modify->find_fix_style("liquid/bridge", 0));
    StepContacts* contacts = fix ? fix->pair_contacts() : nullptr;
    return contacts ? &contacts->contact_forces : nullptr;
  }

  LiquidActivePairs active_;
  long last_listed_ = 0;
  struct Stats {
    long long passes = 0, listing_passes = 0, list_pairs = 0, visited = 0;
    long long built_pairs = 0;  // of the list as last built
    long long visited_between = 0;  // in the passes after a listing one
  } stats_;
  bool report_stats_ = getenv("LIQUID_PAIR_LOOP_STATS") != nullptr;

  LIGGGHTS::ContactModels::ContactModel<Model> cmodel_;
  SurfacesIntersectData sidata_;
  ForceData i_forces_, j_forces_;
  std::vector<LAMMPS_NS::FixInsertStreamPredefined*> inserting_;
};

template <typename Model>
void LiquidGranularPair<Model>::compute_force(LAMMPS_NS::PairGran* pg, int eflag, int vflag,
                                              int addflag) {
  if (eflag || vflag) pg->ev_setup(eflag, vflag);
  else pg->evflag = pg->vflag_fdotr = 0;

  double** x = atom->x;
  double** v = atom->v;
  double** omega = atom->omega;
  double* radius = atom->radius;
  double* rmass = atom->rmass;
  double* mass = atom->mass;
  int* type = atom->type;
  int* mask = atom->mask;
  int* tag = atom->tag;
  const int nlocal = atom->nlocal;
  const bool newton_pair = force->newton_pair;
  LAMMPS_NS::NeighList* list = pg->list;
  int** first_flags = pg->listgranhistory ? pg->listgranhistory->firstneigh : nullptr;
  double** first_history = pg->listgranhistory ? pg->listgranhistory->firstdouble : nullptr;
  const int dnum = pg->dnum();
  const int freeze_bit = pg->freeze_group_bit();
  const double reach_sq = neighbor->contactDistanceFactor * neighbor->contactDistanceFactor;
  const bool multicontact = pg->storeSumDelta();

  // fix insert/stream/predefined hands its grains' histories to the pairs
  inserting_.clear();
  const int ninsert = modify->n_fixes_style("insert/stream/predefined");
  for (int k = 0; k < ninsert; ++k) {
    auto* fix = static_cast<LAMMPS_NS::FixInsertStreamPredefined*>(
        modify->find_fix_style("insert/stream/predefined", k));
    if (fix->has_inserted()) inserting_.push_back(fix);
  }
  const bool fast_path = !multicontact && inserting_.empty() && !atom->shapetype_flag;
  // The first pass after a rebuild visits every pair and lists the pairs
  // that are not dormant; the later passes until the next rebuild visit
  // only those.
  const bool skip_dormant = fast_path && first_flags && dormant_pairs_stay_dormant();
  // (A pass at a step whose list was just built, ago == 0, lists again:
  // LAMMPS resets ncalls at each run's setup, and `run 0` builds twice at
  // one timestep, so neither tells a new list from the last one.)
  const bool use_active =
      skip_dormant && neighbor->ago > 0 && active_.valid_for(list, neighbor->lastcall);
  const bool list_active = skip_dormant && !use_active;
  if (list_active) active_.begin(list, neighbor->lastcall);
  else if (!skip_dormant) active_.invalidate();
  const double dormant_gap = this->dormant_gap();
  // The pairs visited until the next rebuild are numbered for the cache of
  // touching bridges' forces (step_contacts.h): the slot of a listed pair
  // is its place among the listed ones.
  ContactForceCache* const force_cache = contact_force_cache();
  const bool number_pairs = skip_dormant && force_cache && !atom->radvary_flag;
  if (force_cache) {
    force_cache->set_slot(-1);
    if (number_pairs && list_active) force_cache->begin_generation(last_listed_ + last_listed_ / 4);
  }
  if (report_stats_) {  // (the pairs of the list as LIGGGHTS built it)
    ++stats_.passes;
    if (list_active) ++stats_.listing_passes;
    long long listed = 0, visited = 0;
    for (int ii = 0; ii < list->inum; ++ii) {
      listed += list->numneigh[list->ilist[ii]];
      visited += use_active ? active_.count(ii) : list->numneigh[list->ilist[ii]];
    }
    if (!use_active) stats_.built_pairs = listed;  // (before the listing pass drops any)
    stats_.list_pairs += stats_.built_pairs;
    stats_.visited += visited;
    if (use_active) stats_.visited_between += visited;
  }

  SurfacesIntersectData& sidata = sidata_;
  std::memset(static_cast<void*>(&sidata), 0, sizeof sidata);
  std::memset(static_cast<void*>(&i_forces_), 0, sizeof i_forces_);
  std::memset(static_cast<void*>(&j_forces_), 0, sizeof j_forces_);
  sidata.area_ratio = 1.0;
  sidata.is_wall = false;
  sidata.computeflag = pg->computeflag();
  sidata.shearupdate = pg->shearupdate();
  cmodel_.beginPass(sidata, i_forces_, j_forces_);

  for (int ii = 0; ii < list->inum; ++ii) {
    const int i = list->ilist[ii];
    const double xi = x[i][0], yi = x[i][1], zi = x[i][2];
    int* const flags_i = first_flags ? first_flags[i] : nullptr;
    double* const history_i = first_history ? first_history[i] : nullptr;
    int* const jlist = list->firstneigh[i];
    int kept = 0;  // (listing pass) the pairs kept so far in i's list
    const int npairs = use_active ? active_.count(ii) : list->numneigh[i];
    sidata.i = i;
    sidata.radi = radius[i];
    for (int k = 0; k < npairs; ++k) {
      const int jj = k;  // (in the later passes the kept pairs are the list's first)
      const int j = jlist[jj] & NEIGHMASK;
      const double dx = xi - x[j][0], dy = yi - x[j][1], dz = zi - x[j][2];
      const double rsq = dx * dx + dy * dy + dz * dz;
      double radi = radius[i], radj = radius[j];
      int* const flags = flags_i ? &flags_i[jj] : nullptr;
      double* const history = history_i ? &history_i[dnum * jj] : nullptr;
      if (number_pairs) force_cache->set_slot(use_active ? active_.first(ii) + k : active_.size());
      // (after the pair's visit) lists it for the next passes unless dormant;
      // a dormant pair leaves the neighbour list until its next rebuild (the
      // kept pairs move up in their order, history and flags with them)
      auto list_unless_dormant = [&]() {
        if (!list_active) return;
        const double far = radi + radj + dormant_gap;
        if (rsq > far * far && (*flags == closed_and_dry() || untouched(flags, history, dnum)))
          return;
        if (kept != jj) {
          jlist[kept] = jlist[jj];
          flags_i[kept] = flags_i[jj];
          for (int d = 0; d < dnum; ++d) history_i[dnum * kept + d] = history_i[dnum * jj + d];
        }
        ++kept;
        active_.add();
      };
      if (fast_path) {
        const double radsum = radi + radj;
        if (flags && *flags == closed_and_dry()) {
          if (rsq >= radsum * radsum) {
            list_unless_dormant();
            continue;
          }
          *flags &= ~kClosedDry;  // touching again
        } else if (rsq >= radsum * radsum && rsq >= reach_sq * radsum * radsum) {
          // Beyond the reach (the list's skin shell): LIGGGHTS' loop calls no
          // sub-model for such a pair, so neither does this one, and it skips
          // the pair's set-up too (issue 25).
          list_unless_dormant();
          continue;
        }
      }
      if (multicontact) {  // the surfaces' own radii per contact
        LAMMPS_NS::FixContactPropertyAtom* mc = pg->fix_store_multicontact_delta();
        const int cj = mc->has_partner(i, tag[j]);
        if (cj != -1) radi += mc->contacthistory(i, cj)[3];
        const int ci = mc->has_partner(j, tag[i]);
        if (ci != -1) radj += mc->contacthistory(j, ci)[3];
      }
      const double radsum = radi + radj;
      sidata.radj = radj;
      sidata.j = j;
      sidata.delta[0] = dx;
      sidata.delta[1] = dy;
      sidata.delta[2] = dz;
      sidata.rsq = rsq;
      sidata.radsum = radsum;
      sidata.contact_flags = flags;
      sidata.contact_history = history;
      for (LAMMPS_NS::FixInsertStreamPredefined* fix : inserting_)
        fix->copy_history(i, j, sidata.contact_history);
      i_forces_.reset();
      j_forces_.reset();
      sidata.v_i = v[i];
      sidata.v_j = v[j];
      sidata.itype = type[i];
      sidata.jtype = type[j];

      if (rsq < radsum * radsum && cmodel_.checkSurfaceIntersect(sidata)) {
        const double r = sqrt(rsq);
        const double rinv = 1.0 / r;
        double mi = rmass ? rmass[i] : mass[type[i]];
        double mj = rmass ? rmass[j] : mass[type[j]];
        if (pg->fr_pair()) {  // a grain of a rigid body: the body's mass
          const double* body_mass = pg->mr_pair();
          if (body_mass[i] > 0.0) mi = body_mass[i];
          if (body_mass[j] > 0.0) mj = body_mass[j];
        }
        double meff = mi * mj / (mi + mj);
        if (mask[i] & freeze_bit) meff = mj;
        if (mask[j] & freeze_bit) meff = mi;
        sidata.r = r;
        sidata.rinv = rinv;
        sidata.meff = meff;
        sidata.mi = mi;
        sidata.mj = mj;
        if (atom->sphere_flag) {
          sidata.en[0] = dx * rinv;
          sidata.en[1] = dy * rinv;
          sidata.en[2] = dz * rinv;
        }
        sidata.omega_i = omega[i];
        sidata.omega_j = omega[j];
        cmodel_.surfacesIntersect(sidata, i_forces_, j_forces_);
        cmodel_.endSurfacesIntersect(sidata, 0, i_forces_, j_forces_);
        sidata.has_force_update = true;  // touching surfaces always exert a force
      } else if (rsq < reach_sq * radsum * radsum && !atom->shapetype_flag) {
        sidata.has_force_update = false;  // set by a model that applies a force
        cmodel_.surfacesClose(sidata, i_forces_, j_forces_);
        if (fast_path) mark_if_closed_and_dry(flags, history, dnum);
      } else {
        sidata.has_force_update = false;
      }
      if (sidata.has_force_update) add_forces(pg, i, j, nlocal, newton_pair, addflag);
      list_unless_dormant();
    }
    if (list_active) {
      list->numneigh[i] = kept;
      active_.end_atom();
    }
  }
  if (list_active) last_listed_ = active_.size();
  if (force_cache) force_cache->set_slot(-1);
  cmodel_.endPass(sidata, i_forces_, j_forces_);
  if (pg->cpl() && addflag) pg->cpl_pair_finalize();
  if (pg->storeContactForces()) pg->fix_contact_forces()->do_forward_comm();
  if (pg->storeContactForcesStress()) pg->fix_contact_forces_stress()->do_forward_comm();
}

// A pair's forces and torques onto its grains (times the relaxation
// factors), and what the outputs that ask for them record.
template <typename Model>
void LiquidGranularPair<Model>::add_forces(LAMMPS_NS::PairGran* pg, int i, int j, int nlocal,
                                           bool newton_pair, int addflag) {
  SurfacesIntersectData& sidata = sidata_;
  double** f = atom->f;
  double** torque = atom->torque;
  auto apply = [](double relax, double* force, double* moment, const ForceData& d) {
    for (int k = 0; k < 3; ++k) {
      force[k] += relax * d.delta_F[k];
      moment[k] += relax * d.delta_torque[k];
    }
  };
  if (sidata.computeflag) {
    apply(pg->relax(i), f[i], torque[i], i_forces_);
    if (newton_pair || j < nlocal) apply(pg->relax(j), f[j], torque[j], j_forces_);
    if (pg->store_sum_normal_force()) {
      const double fn = i_forces_.delta_F[0] * sidata.en[0] + i_forces_.delta_F[1] * sidata.en[1] +
                        i_forces_.delta_F[2] * sidata.en[2];
      *pg->get_sum_normal_force_ptr(i) += fn;
      if (j < nlocal || newton_pair) *pg->get_sum_normal_force_ptr(j) += fn;
    }
  }
  if (pg->cpl() && addflag) pg->cpl_add_pair(sidata, i_forces_);
  if (pg->evflag)
    pg->ev_tally_xyz(i, j, nlocal, newton_pair, 0.0, 0.0, i_forces_.delta_F[0],
                     i_forces_.delta_F[1], i_forces_.delta_F[2], sidata.delta[0],
                     sidata.delta[1], sidata.delta[2]);
  int* tag = atom->tag;
  if (pg->storeContactForces() && update->ntimestep % pg->storeContactForcesEvery() == 0) {
    double ft[6];
    if (pg->fix_contact_forces()->has_partner(i, tag[j]) == -1) {
      for (int k = 0; k < 3; ++k) { ft[k] = i_forces_.delta_F[k]; ft[3 + k] = i_forces_.delta_torque[k]; }
      pg->fix_contact_forces()->add_partner(i, tag[j], ft);
    }
    if (pg->fix_contact_forces()->has_partner(j, tag[i]) == -1) {
      for (int k = 0; k < 3; ++k) { ft[k] = j_forces_.delta_F[k]; ft[3 + k] = j_forces_.delta_torque[k]; }
      pg->fix_contact_forces()->add_partner(j, tag[i], ft);
    }
  }
  if (pg->storeContactForcesStress()) {
    double fp[4];
    if (pg->fix_contact_forces_stress()->has_partner(i, tag[j]) == -1) {
      for (int k = 0; k < 3; ++k) fp[k] = i_forces_.delta_F[k];
      fp[3] = static_cast<double>(j);
      pg->fix_contact_forces_stress()->add_partner(i, tag[j], fp);
    }
    if (pg->fix_contact_forces_stress()->has_partner(j, tag[i]) == -1) {
      for (int k = 0; k < 3; ++k) fp[k] = j_forces_.delta_F[k];
      fp[3] = static_cast<double>(i);
      pg->fix_contact_forces_stress()->add_partner(j, tag[i], fp);
    }
  }
}

}  // namespace liquid
