// capillary::Exchange in LIGGGHTS terms: see liquid_exchange.h.
#include "liquid_exchange.h"

#include <algorithm>
#include <cstdlib>

#include "capillary/migration_stages.h"
#include "comm.h"
#include "fix.h"
#include "ghost_image_provider.h"

namespace liquid {

LiggghtsExchange::LiggghtsExchange(LAMMPS_NS::Fix* fix, LAMMPS_NS::Comm* comm, MPI_Comm world)
    : fix_(fix), comm_(comm), world_(world),
      whole_rows_(std::getenv("LIQUID_DENSE_EXCHANGE") != nullptr) {}

int LiggghtsExchange::max_stride() { return capillary::GrainEvents::kStride; }

namespace {
// Adds the wall time from its construction to its end to `seconds`.
class Stopwatch {
 public:
  Stopwatch(double& seconds, long& calls) : seconds_(seconds), start_(MPI_Wtime()) { ++calls; }
  ~Stopwatch() { seconds_ += MPI_Wtime() - start_; }

 private:
  double& seconds_;
  double start_;
};
}  // namespace

void LiggghtsExchange::forward(double* per_grain, int stride,
                               const std::vector<int>& vector_offsets) {
  Stopwatch clock(timing_.forward_seconds, timing_.forwards);
  rows_ = per_grain;
  stride_ = stride;
  fix_->comm_forward = stride;
  comm_->forward_comm_fix(fix_);
  forward_to_images(vector_offsets);
}

void LiggghtsExchange::forward_rows(double* per_grain, int stride, RowLength length,
                                    const std::vector<int>& vector_offsets) {
  if (whole_rows_) {
    forward(per_grain, stride, vector_offsets);
    return;
  }
  Stopwatch clock(timing_.forward_seconds, timing_.forwards);
  rows_ = per_grain;
  stride_ = stride;
  length_ = length;
  comm_->forward_comm_variable_fix(fix_);  // (the buffers hold comm_forward() per atom)
  length_ = nullptr;
  forward_to_images(vector_offsets);
}

// Extra ghosts (fix wedge/periodic) take whole rows from their originals,
// 3-vectors turned into their frame; then the stage is over.
void LiggghtsExchange::forward_to_images(const std::vector<int>& vector_offsets) {
  fix_->comm_forward = stride_;
  if (images_) images_->forward_images(fix_, vector_offsets);
  fix_->comm_forward = comm_forward();
  rows_ = nullptr;
}

// LIGGGHTS 3.8's Comm::forward_comm_fix expects the number of values per
// atom back (it multiplies by n itself); forward_comm_variable_fix the
// number of values in the buffer.
int LiggghtsExchange::pack(int n, const int* list, double* buf) const {
  if (length_) return pack_rows_in_use(n, list, buf);
  int m = 0;
  for (int k = 0; k < n; ++k) {
    const double* row = rows_ + static_cast<size_t>(list[k]) * stride_;
    for (int e = 0; e < stride_; ++e) buf[m++] = row[e];
  }
  return stride_;
}

void LiggghtsExchange::unpack(int n, int first, const double* buf) {
  if (length_) {
    unpack_rows_in_use(n, first, buf);
    return;
  }
  int m = 0;
  for (int i = first; i < first + n; ++i) {
    double* row = rows_ + static_cast<size_t>(i) * stride_;
    for (int e = 0; e < stride_; ++e) row[e] = buf[m++];
  }
}

// forward_rows' message for one swap: the number of rows in use, then for
// each its index in the swap's list, its length and its values.
int LiggghtsExchange::pack_rows_in_use(int n, const int* list, double* buf) const {
  int m = 1, rows = 0;
  for (int k = 0; k < n; ++k) {
    const double* row = rows_ + static_cast<size_t>(list[k]) * stride_;
    const int length = length_(row, stride_);
    if (length <= 0) continue;
    buf[m++] = k;
    buf[m++] = length;
    for (int e = 0; e < length; ++e) buf[m++] = row[e];
    ++rows;
  }
  buf[0] = rows;
  return m;
}

void LiggghtsExchange::unpack_rows_in_use(int n, int first, const double* buf) {
  if (n <= 0) return;  // (nothing was sent: buf holds no message)
  double* ghosts = rows_ + static_cast<size_t>(first) * stride_;
  auto zero_rows = [&](int from, int to) {
    std::fill(ghosts + static_cast<size_t>(from) * stride_, ghosts + static_cast<size_t>(to) * stride_, 0.0);
  };
  const int rows = static_cast<int>(buf[0]);
  int m = 1, next = 0;  // the first ghost row not yet set
  for (int r = 0; r < rows; ++r) {
    const int k = static_cast<int>(buf[m++]), length = static_cast<int>(buf[m++]);
    zero_rows(next, k);
    double* row = ghosts + static_cast<size_t>(k) * stride_;
    for (int e = 0; e < length; ++e) row[e] = buf[m++];
    std::fill(row + length, row + stride_, 0.0);
    next = k + 1;
  }
  zero_rows(next, n);
}

void LiggghtsExchange::sum(double* values, int n) {
  Stopwatch clock(timing_.reduction_seconds, timing_.reductions);
  MPI_Allreduce(MPI_IN_PLACE, values, n, MPI_DOUBLE, MPI_SUM, world_);
}

void LiggghtsExchange::max(double* values, int n) {
  Stopwatch clock(timing_.reduction_seconds, timing_.reductions);
  MPI_Allreduce(MPI_IN_PLACE, values, n, MPI_DOUBLE, MPI_MAX, world_);
}

std::vector<int> LiggghtsExchange::gather_all(const std::vector<int>& mine) {
  Stopwatch clock(timing_.reduction_seconds, timing_.reductions);
  int nprocs = 1;
  MPI_Comm_size(world_, &nprocs);
  int n = static_cast<int>(mine.size());
  std::vector<int> counts(nprocs), offsets(nprocs, 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, world_);
  for (int p = 1; p < nprocs; ++p) offsets[p] = offsets[p - 1] + counts[p - 1];
  std::vector<int> all(offsets.back() + counts.back());
  MPI_Allgatherv(mine.data(), n, MPI_INT, all.data(), counts.data(), offsets.data(), MPI_INT,
                 world_);
  return all;
}

}  // namespace liquid
