// fix wedge/periodic: see fix_wedge_periodic.h and doc/fix_wedge_periodic.md.
#include "fix_wedge_periodic.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "atom.h"
#include "atom_vec.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_contact_history.h"
#include "fix_property_atom.h"
#include "force.h"
#include "lammps.h"
#include "memory.h"
#include "modify.h"
#include "update.h"

#include "private_access.h"

using namespace LAMMPS_NS;
using namespace FixConst;

namespace liquid {
namespace detail {
// The names of the per-contact history values (FixContactHistory::history_id_,
// set from the pair style's history setup), to find the vectors among them.
struct ContactHistoryNames {
  using type = char** FixContactHistory::*;
  friend type member_pointer(ContactHistoryNames);
};
template struct PrivateMember<ContactHistoryNames, &FixContactHistory::history_id_>;
}  // namespace detail
}  // namespace liquid

namespace {

void rotate(const capillary::ZRotation& r, double* v) { r.apply(v); }

// A check every rank makes at the same point: if it fails on any rank, all
// stop with the message of the lowest failing rank (error->one would lose
// it in the buffered output of MPI_Abort).
void stop_if_any(LAMMPS* lmp, bool failed, const char* message) {
  int me = 0, nprocs = 1;
  MPI_Comm_rank(lmp->world, &me);
  MPI_Comm_size(lmp->world, &nprocs);
  int mine = failed ? me : nprocs, first = nprocs;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, lmp->world);
  if (first == nprocs) return;
  char buf[512] = {0};
  if (failed && me == first) snprintf(buf, sizeof buf, "%s", message);
  MPI_Bcast(buf, sizeof buf, MPI_CHAR, first, lmp->world);
  lmp->error->all(FLERR, buf);
}

capillary::AngularSector parse_sector(Error* error, const char* id, int narg, char** arg) {
  char msg[512];
  // fix ID group wedge/periodic axis z angles phi_lo phi_hi
  if (narg != 8 || strcmp(arg[3], "axis") != 0 || strcmp(arg[5], "angles") != 0) {
    snprintf(msg, sizeof msg,
             "fix wedge/periodic %s: syntax is 'fix ID all wedge/periodic axis z angles "
             "phi_lo phi_hi' (radians)", id);
    error->all(FLERR, msg);
  }
  if (strcmp(arg[4], "z") != 0) {
    snprintf(msg, sizeof msg,
             "fix wedge/periodic %s: only axis z is supported (got '%s'); orient the cell "
             "with its axis along z", id, arg[4]);
    error->all(FLERR, msg);
  }
  double phi[2];
  for (int k = 0; k < 2; ++k) {
    char* end = nullptr;
    phi[k] = strtod(arg[6 + k], &end);
    if (end == arg[6 + k] || *end != '\0' || !std::isfinite(phi[k])) {
      snprintf(msg, sizeof msg, "fix wedge/periodic %s: angle '%s' is not a number", id,
               arg[6 + k]);
      error->all(FLERR, msg);
    }
  }
  try {
    return capillary::AngularSector(phi[0], phi[1]);
  } catch (const std::invalid_argument&) {
    snprintf(msg, sizeof msg,
             "fix wedge/periodic %s: the sector angle phi_hi - phi_lo = %g must be > 0 and "
             "at most pi", id, phi[1] - phi[0]);
    error->all(FLERR, msg);
  }
  return capillary::AngularSector(0.0, 1.0);  // not reached
}

}  // namespace

/* ---------------------------------------------------------------------- */

FixWedgePeriodic::FixWedgePeriodic(LAMMPS* lmp, int narg, char** arg)
    : Fix(lmp, narg, arg), sector_(parse_sector(error, arg[0], narg, arg)) {
  if (igroup != 0) {
    char msg[256];
    snprintf(msg, sizeof msg,
             "fix wedge/periodic %s: the group must be 'all' (every atom lives in the sector)", id);
    error->all(FLERR, msg);
  }
  if (!atom->sphere_flag || !atom->tag_enable) {
    char msg[256];
    snprintf(msg, sizeof msg, "fix wedge/periodic %s requires atom_style granular (sphere)", id);
    error->all(FLERR, msg);
  }
  vector_flag = 1;
  size_vector = 2;
  global_freq = 1;
  extvector = 0;
  grow_arrays(atom->nmax);
  atom->add_callback(0);
  for (int i = 0; i < atom->nlocal; ++i) pending_turns_[i] = 0.0;
}

FixWedgePeriodic::~FixWedgePeriodic() {
  atom->delete_callback(id, 0);
  memory->destroy(pending_turns_);
}

int FixWedgePeriodic::setmask() { return PRE_EXCHANGE | PRE_NEIGHBOR | PRE_FORCE; }

void FixWedgePeriodic::init() {
  char msg[512];
  auto stop = [&](const char* why) {
    snprintf(msg, sizeof msg, "fix wedge/periodic %s: %s", id, why);
    error->all(FLERR, msg);
  };
  if (domain->triclinic) stop("needs an orthogonal box");
  if (domain->xperiodic || domain->yperiodic)
    stop("the box must not be periodic in x or y (the sector's faces are its periodicity)");
  if (comm->procgrid[0] != 1 || comm->procgrid[1] != 1) {
    snprintf(msg, sizeof msg,
             "fix wedge/periodic %s: the processor grid %d %d %d splits the sector in x or y; "
             "use 'processors 1 1 *' (images are made on the rank of their original, which "
             "a rotation about z keeps only for a grid split along z)",
             id, comm->procgrid[0], comm->procgrid[1], comm->procgrid[2]);
    error->all(FLERR, msg);
  }
  if (force->newton_pair)
    stop("requires newton off (a pair across a face is computed on both sides)");
  for (int i = 0; i < modify->nfix; ++i)
    if (modify->fix[i] != this && strcmp(modify->fix[i]->style, style) == 0)
      stop("only one fix wedge/periodic is allowed");
  find_pair_history();
}

// The pair style's contact history and the (x,y,z) triples among its values,
// found by name ("shearx", "sheary", "shearz" of tangential history, ...).
void FixWedgePeriodic::find_pair_history() {
  pair_history_ = nullptr;
  pair_history_vectors_.clear();
  for (int i = 0; i < modify->nfix; ++i)
    if (strcmp(modify->fix[i]->style, "contacthistory") == 0)
      pair_history_ = static_cast<FixContactHistory*>(modify->fix[i]);
  if (!pair_history_) return;
  char** names = pair_history_->*member_pointer(liquid::detail::ContactHistoryNames{});
  std::vector<std::string> list;
  for (int d = 0; d < pair_history_->get_dnum(); ++d) list.emplace_back(names ? names[d] : "");
  pair_history_vectors_ = capillary::history_vector_offsets(list);
}

/* ------------------------- remap through a face ------------------------ */

// write_restart calls setup_pre_exchange outside a run: nothing may move then,
// as no pre_neighbor follows to rotate the histories.
void FixWedgePeriodic::setup_pre_exchange() {
  if (update->setupflag) remap_crossing_grains();
}

void FixWedgePeriodic::pre_exchange() { remap_crossing_grains(); }

void FixWedgePeriodic::remap_crossing_grains() {
  double** x = atom->x;
  double** v = atom->v;
  double** omega = atom->omega;
  double local = 0.0;
  char msg[512];
  bool failed = false;
  for (int i = 0; i < atom->nlocal && !failed; ++i) {
    bool lost = false;
    const int turns = sector_.turns_into_sector(x[i], &lost);
    if (lost) {
      failed = true;
      snprintf(msg, sizeof msg,
               "fix wedge/periodic %s: atom %d at (%g, %g, %g) is farther outside the sector "
               "than one sector angle; it moved too far between neighbour list builds (check "
               "the timestep and neigh_modify) or started outside the sector",
               id, atom->tag[i], x[i][0], x[i][1], x[i][2]);
      break;
    }
    if (turns == 0) continue;
    const capillary::ZRotation r = sector_.rotation(turns);
    rotate(r, x[i]);
    rotate(r, v[i]);
    rotate(r, omega[i]);
    pending_turns_[i] += turns;
    local += 1.0;
  }
  stop_if_any(lmp, failed, msg);
  double global = 0.0;
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_SUM, world);
  remapped_ += global;
}

// By pre_neighbor fix contacthistory (whatever its place among the fixes) has
// copied every owned grain's contacts into its per-atom arrays, from the
// grain's own point of view: rotate the vectors of the remapped grains.
// Their partners' records need nothing: they were made against the image,
// which sat where the grain now is.
void FixWedgePeriodic::rotate_pending_histories() {
  for (int i = 0; i < atom->nlocal; ++i) {
    const int turns = static_cast<int>(std::lround(pending_turns_[i]));
    if (turns == 0) continue;
    pending_turns_[i] = 0.0;
    if (pair_history_ && !pair_history_vectors_.empty()) {
      const capillary::ZRotation r = sector_.rotation(turns);
      for (int m = 0; m < pair_history_->n_partner(i); ++m) {
        double* h = pair_history_->contacthistory(i, m);
        for (int offset : pair_history_vectors_) rotate(r, h + offset);
      }
    }
    drop_wall_histories(i);
  }
}

// A remapped grain touches other wall elements than before: its wall
// contacts start afresh, like new contacts (zero history), so that no
// tangential spring of the old frame is carried over to a coplanar element.
void FixWedgePeriodic::drop_wall_histories(int i) {
  for (int f = 0; f < modify->nfix; ++f) {
    Fix* fix = modify->fix[f];
    if (strcmp(fix->style, "contacthistory/mesh") == 0) {
      auto* mesh_history = static_cast<FixContactHistory*>(fix);
      const int dnum = mesh_history->get_dnum();
      for (int m = 0; m < mesh_history->n_partner(i); ++m)
        std::fill_n(mesh_history->contacthistory(i, m), dnum, 0.0);
    } else if (strncmp(fix->style, "wall/gran", 9) == 0) {
      // primitive walls keep their history in fix property/atom history_<wall ID>
      const std::string name = std::string("history_") + fix->id;
      const int k = modify->find_fix(name.c_str());
      if (k < 0) continue;
      auto* history = dynamic_cast<FixPropertyAtom*>(modify->fix[k]);
      if (!history) continue;
      if (history->array_atom)
        std::fill_n(history->array_atom[i], history->size_peratom_cols, 0.0);
      else if (history->vector_atom)
        history->vector_atom[i] = 0.0;
    }
  }
}

/* ------------------------- images -------------------------------------- */

void FixWedgePeriodic::setup_pre_neighbor() { pre_neighbor(); }

void FixWedgePeriodic::pre_neighbor() {
  rotate_pending_histories();
  append_images();
}

// After Comm::borders: every owned or ghost grain within the ghost cutoff of
// a face gets a rotated copy beyond the other face, packed and unpacked like
// a border atom (atom vector and every fix's border data), then rotated.
void FixWedgePeriodic::append_images() {
  cutoff_ = std::max(comm->cutghost[0], comm->cutghost[1]);
  double** x = atom->x;
  const int nall = atom->nlocal + atom->nghost;
  image_original_.clear();
  image_turns_.clear();
  char msg[512];
  bool failed = false;
  for (int i = 0; i < nall && !failed; ++i)
    for (int turns : sector_.image_turns(x[i], cutoff_)) {
      const double r = std::hypot(x[i][0], x[i][1]);
      if (sector_.too_narrow_at(r, cutoff_)) {
        failed = true;
        snprintf(msg, sizeof msg,
                 "fix wedge/periodic %s: atom %d at radius %g is within the ghost cutoff %g "
                 "of its own image (the sector is narrower than two cutoffs there, "
                 "2 r sin(alpha/2) < 2 cutoff); keep grains at r > %g",
                 id, atom->tag[i], r, cutoff_, cutoff_ / std::sin(0.5 * sector_.angle()));
        break;
      }
      image_original_.push_back(i);
      image_turns_.push_back(turns);
    }
  stop_if_any(lmp, failed, msg);
  first_image_ = nall;
  const int n = static_cast<int>(image_original_.size());
  if (n > 0) {
    int per_atom = atom->avec->size_border + atom->avec->size_velocity;
    for (int f = 0; f < modify->nfix; ++f) per_atom += modify->fix[f]->comm_border;
    std::vector<double> buf(static_cast<size_t>(n) * per_atom + 64);
    atom->avec->pack_border_vel(n, image_original_.data(), buf.data(), 0, nullptr);
    atom->avec->unpack_border_vel(n, first_image_, buf.data());  // grows the arrays
    atom->nghost += n;
  }
  double** xx = atom->x;
  double** v = atom->v;
  double** omega = atom->omega;
  for (int k = 0; k < n && !failed; ++k) {
    const int g = first_image_ + k;
    const capillary::ZRotation r = sector_.rotation(image_turns_[k]);
    rotate(r, xx[g]);
    rotate(r, v[g]);
    rotate(r, omega[g]);
    // The neighbour bins cover the box (the sub-domain in x and y) plus the
    // ghost cutoff; an image beyond would fall outside them.
    for (int d = 0; d < 2; ++d)
      if (!failed && (xx[g][d] < domain->boxlo[d] - 0.5 * cutoff_ ||
                      xx[g][d] > domain->boxhi[d] + 0.5 * cutoff_)) {
        failed = true;
        snprintf(msg, sizeof msg,
                 "fix wedge/periodic %s: the image of atom %d lies at (%g, %g, %g), outside "
                 "the box in %c; the box must hold the sector plus a margin of the ghost "
                 "cutoff %g beyond both faces",
                 id, atom->tag[g], xx[g][0], xx[g][1], xx[g][2], d == 0 ? 'x' : 'y', cutoff_);
      }
  }
  stop_if_any(lmp, failed, msg);
  if (atom->map_style) atom->map_set();  // owned grains stay first in the map
}

// Every step, after the ordinary forward_comm: positions, velocities, spins
// (and radius, mass) of the images from their originals.
void FixWedgePeriodic::refresh_images() {
  double** x = atom->x;
  double** v = atom->v;
  double** omega = atom->omega;
  double* radius = atom->radius;
  double* rmass = atom->rmass;
  const int n = static_cast<int>(image_original_.size());
  for (int k = 0; k < n; ++k) {
    const int i = image_original_[k], g = first_image_ + k;
    const capillary::ZRotation r = sector_.rotation(image_turns_[k]);
    for (int d = 0; d < 3; ++d) {
      x[g][d] = x[i][d];
      v[g][d] = v[i][d];
      omega[g][d] = omega[i][d];
    }
    rotate(r, x[g]);
    rotate(r, v[g]);
    rotate(r, omega[g]);
    radius[g] = radius[i];
    if (rmass) rmass[g] = rmass[i];
  }
}

void FixWedgePeriodic::setup_pre_force(int) { refresh_images(); }

void FixWedgePeriodic::pre_force(int) { refresh_images(); }

void FixWedgePeriodic::forward_images(Fix* fix, const std::vector<int>& vector_offsets) {
  const int n = static_cast<int>(image_original_.size());
  const int stride = fix->comm_forward;
  if (n == 0 || stride <= 0) return;
  std::vector<double> buf(static_cast<size_t>(n) * stride);
  int pbc[6] = {0, 0, 0, 0, 0, 0};
  for (int k = 0; k < n; ++k) {
    double* one = &buf[static_cast<size_t>(k) * stride];
    int i = image_original_[k];
    fix->pack_comm(1, &i, one, 0, pbc);
    const capillary::ZRotation r = sector_.rotation(image_turns_[k]);
    for (int offset : vector_offsets) rotate(r, one + offset);
    fix->unpack_comm(1, first_image_ + k, one);
  }
}

/* ------------------------- output and per-atom data ------------------- */

double FixWedgePeriodic::compute_vector(int n) {
  if (n == 0) return remapped_;
  double local = static_cast<double>(image_original_.size()), global = 0.0;
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_SUM, world);
  return global;
}

double FixWedgePeriodic::memory_usage() {
  return atom->nmax * sizeof(double) + 2 * image_original_.capacity() * sizeof(int);
}

void FixWedgePeriodic::grow_arrays(int nmax) {
  memory->grow(pending_turns_, nmax, "wedge/periodic:pending_turns");
}

void FixWedgePeriodic::copy_arrays(int i, int j, int) { pending_turns_[j] = pending_turns_[i]; }

void FixWedgePeriodic::set_arrays(int i) { pending_turns_[i] = 0.0; }

int FixWedgePeriodic::pack_exchange(int i, double* buf) {
  buf[0] = pending_turns_[i];
  return 1;
}

int FixWedgePeriodic::unpack_exchange(int nlocal, double* buf) {
  pending_turns_[nlocal] = buf[0];
  return 1;
}
