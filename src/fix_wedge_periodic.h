// fix wedge/periodic: an angular-periodic sector about the z axis
// (doc/fix_wedge_periodic.md). Space is periodic under the rotation by the
// sector angle alpha: a grain leaving through one face re-enters through the
// other, rotated by alpha, and grains near a face interact with rotated
// images of the grains near the other face.
//
// Where it acts in a LIGGGHTS 3.8 timestep (Verlet::run):
// - pre_exchange: grains beyond a face are rotated back into the sector
//   (position, velocity, spin) and marked; the mark travels with the grain;
// - pre_neighbor (after Comm::borders, before the neighbour build): the
//   contact-history vectors of marked grains are rotated (fix contacthistory
//   has by then copied them from the neighbour list into per-atom arrays),
//   their wall histories are dropped; then rotated images of the grains
//   within the ghost cutoff of either face are appended as extra ghosts;
// - pre_force: the images take their originals' positions, velocities and
//   spins, rotated (the ordinary forward_comm does not know them);
// - forward_images (liquid::GhostImageProvider): per-atom data other fixes
//   forward to ghosts reach the images, rotated.
// Images keep their original's atom ID, so contact histories (keyed by the
// partner's ID) follow a pair across the face. With newton off each side of
// a pair across a face is computed where its owned grain lives.
#ifdef FIX_CLASS
// For LIGGGHTS' own style generation (source-tree build, Make.sh); the
// CMake build registers the style at start-up (package_styles.cpp).
FixStyle(wedge/periodic,FixWedgePeriodic)
#else

#ifndef LMP_FIX_WEDGE_PERIODIC_H
#define LMP_FIX_WEDGE_PERIODIC_H

#include <vector>

#include "capillary/angular_sector.h"
#include "fix.h"
#include "ghost_image_provider.h"

namespace LAMMPS_NS {

class FixWedgePeriodic : public Fix, public liquid::GhostImageProvider {
 public:
  FixWedgePeriodic(class LAMMPS*, int, char**);
  ~FixWedgePeriodic();

  int setmask();
  void init();
  void setup_pre_exchange();
  void pre_exchange();
  void setup_pre_neighbor();
  void pre_neighbor();
  void setup_pre_force(int);
  void pre_force(int);
  double compute_vector(int);
  double memory_usage();

  void grow_arrays(int);
  void copy_arrays(int, int, int);
  void set_arrays(int);
  int pack_exchange(int, double*);
  int unpack_exchange(int, double*);

  void forward_images(Fix* fix, const std::vector<int>& vector_offsets);

 private:
  capillary::AngularSector sector_;
  double* pending_turns_ = nullptr;  // per atom: rotation not yet applied to its histories
  std::vector<int> image_original_;  // local index of each image's original
  std::vector<int> image_turns_;     // +1 / -1: image = R(turns * alpha) original
  int first_image_ = 0;              // local index of the first image
  double remapped_ = 0.0;            // grains brought back through a face so far
  double cutoff_ = 0.0;              // ghost cutoff the images are made for

  class FixContactHistory* pair_history_ = nullptr;
  std::vector<int> pair_history_vectors_;  // offsets of (x,y,z) triples in it

  void remap_crossing_grains();
  void rotate_pending_histories();
  void append_images();
  void refresh_images();
  void drop_wall_histories(int i);
  void find_pair_history();
};

}  // namespace LAMMPS_NS

#endif
#endif
