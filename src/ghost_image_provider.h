// The one interface between a fix that makes extra ghost atoms of its own
// ("images", e.g. fix wedge/periodic: copies of grains rotated across the
// sector's faces) and a fix that forwards per-atom data to ghosts (e.g. fix
// liquid/bridge). The ordinary Comm::forward_comm_fix fills only the ghosts
// made by Comm::borders(); the images get the same data from their original
// atoms when the forwarding fix calls forward_images() right after each
// forward_comm_fix, with the same pack_comm / unpack_comm stage active.
#pragma once

#include <vector>

#include "fix.h"
#include "modify.h"

namespace liquid {

class GhostImageProvider {
 public:
  virtual ~GhostImageProvider() = default;

  /// Copies to every image what `fix` forwards now (fix->comm_forward values
  /// per atom, through fix->pack_comm of the original and fix->unpack_comm of
  /// the image). `vector_offsets` lists the 3-vectors among one atom's values
  /// (offset of the x component); they are transformed into the image's frame.
  virtual void forward_images(LAMMPS_NS::Fix* fix, const std::vector<int>& vector_offsets) = 0;
};

/// The image provider among the fixes of this LAMMPS instance, or nullptr.
inline GhostImageProvider* find_ghost_image_provider(LAMMPS_NS::Modify* modify) {
  for (int i = 0; i < modify->nfix; ++i)
    if (auto* provider = dynamic_cast<GhostImageProvider*>(modify->fix[i])) return provider;
  return nullptr;
}

}  // namespace liquid
