// capillary::Exchange in LIGGGHTS terms (doc/physics.md section 5): a stage's
// per-grain rows go to the ghosts by Comm::forward_comm_fix (through the
// owning fix's pack_comm / unpack_comm, which call pack() / unpack() here)
// and to the images of a liquid::GhostImageProvider (fix wedge/periodic);
// sums and maxima over the ranks are MPI_Allreduce on the fix's world.
#pragma once

#include <mpi.h>

#include <vector>

#include "capillary/contact_network.h"

namespace LAMMPS_NS {
class Fix;
class Comm;
}  // namespace LAMMPS_NS

namespace liquid {

class GhostImageProvider;

class LiggghtsExchange : public capillary::Exchange {
 public:
  /// `fix`: the fix whose pack_comm / unpack_comm call pack() / unpack();
  /// its comm_forward is set to each stage's stride.
  LiggghtsExchange(LAMMPS_NS::Fix* fix, LAMMPS_NS::Comm* comm, MPI_Comm world);
  void set_images(GhostImageProvider* images) { images_ = images; }

  void forward(double* per_grain, int stride, const std::vector<int>& vector_offsets) override;
  /// Only the rows in use, with their lengths, by Comm::forward_comm_variable_fix
  /// (a count and, per row in use, its index in the swap, its length and its
  /// values); the ghosts' other rows are set to zero. LIQUID_DENSE_EXCHANGE
  /// set: whole rows, as forward().
  void forward_rows(double* per_grain, int stride, RowLength length,
                    const std::vector<int>& vector_offsets) override;
  void sum(double* values, int n) override;
  void max(double* values, int n) override;
  /// Every rank's `mine`, concatenated in rank order.
  std::vector<int> gather_all(const std::vector<int>& mine);

  /// The fix's pack_comm / unpack_comm: the rows of the stage in progress
  /// (whole rows, or forward_rows' messages).
  int pack(int n, const int* list, double* buf) const;
  void unpack(int n, int first, const double* buf);
  /// The largest stride any stage forwards.
  static int max_stride();

  /// Wall time spent in the exchanges so far on this rank, waits for the
  /// other ranks included (LIQUID_FIX_STATS reports it).
  struct Timing {
    long forwards = 0, reductions = 0;  // forward / forward_rows; sum / max / gather_all
    double forward_seconds = 0.0, reduction_seconds = 0.0;
  };
  const Timing& timing() const { return timing_; }
  /// The fix's comm_forward between stages, from which LIGGGHTS sizes its
  /// buffers at init: room for forward_rows' messages (a row in use takes
  /// its index and length besides its values).
  static int comm_forward() { return max_stride() + 2; }

 private:
  void forward_to_images(const std::vector<int>& vector_offsets);
  int pack_rows_in_use(int n, const int* list, double* buf) const;
  void unpack_rows_in_use(int n, int first, const double* buf);

  LAMMPS_NS::Fix* fix_;
  LAMMPS_NS::Comm* comm_;
  MPI_Comm world_;
  GhostImageProvider* images_ = nullptr;
  double* rows_ = nullptr;
  int stride_ = 0;
  RowLength length_ = nullptr;  // set: forward_rows' messages
  bool whole_rows_ = false;     // LIQUID_DENSE_EXCHANGE
  Timing timing_;
};

}  // namespace liquid
