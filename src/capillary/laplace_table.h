// Tabulated Young-Laplace bridge: built once per contact angle (and radius-
// ratio node) on first use, interpolated smoothly and monotonically in V.
// Grid, interpolation, range of validity and the measured error bound:
// doc/capillary_young_laplace.md.
#pragma once

#include <array>
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "capillary/bridge.h"

namespace capillary {

/// Fast per-contact lookups backed by young_laplace.h. Thread-safe lazy
/// construction; lookups do not allocate and take no lock once the needed
/// radius-ratio nodes exist (first use of a new radius ratio builds one or two
/// nodes under a mutex, about 0.2-0.9 s each, or reads them from the on-disk
/// cache in well under a millisecond, bit for bit the same).
///
/// Conventions (doc/capillary_young_laplace.md):
/// - symmetric in R1 <-> R2; s < 0 gives the contact (s = 0) value;
/// - s >= max_separation(V): no bridge, pressure() and force() return 0;
/// - V <= 0: no bridge (0);
/// - V/R^3 (R = effective_radius) outside [kMinVolume, kMaxVolume]: clamped to
///   the range in the scaled variables (suction ~ V^-1/2, rupture gap ~ V^1/3,
///   force and the normalised gap kept): an extrapolation, outside the
///   validity range;
/// - radius ratio R2/R1 above kMaxRadiusRatio: clamped to it.
class LaplaceTable {
 public:
  /// The shared table for this contact angle [rad].
  static const LaplaceTable& for_contact_angle(double theta);

  /// Laplace pressure [Pa] (negative = suction), 0 if no bridge.
  double pressure(const BridgeParams& p, double volume, double separation) const;
  /// Attractive axial force [N] (negative only for repulsive bridges at
  /// contact angles near 90 deg), 0 if no bridge.
  double force(const BridgeParams& p, double volume, double separation) const;
  /// Rupture distance [m]: the largest gap at which the bridge exists.
  double max_separation(const BridgeParams& p, double volume) const;
  struct Node;
  /// One bridge's gap slice as volume() resolves it from the radii and the
  /// gap (the radius-ratio nodes and their weight, the radius, the scaled
  /// gap): a VolumeScan keeps it, the gap being the same from call to call.
  struct Slice {
    const Node* n0 = nullptr;  // (nullptr: not resolved yet)
    const Node* n1 = nullptr;
    double t = 0.0, R = 0.0, s_R = 0.0, scale = 0.0;
    int nv = 0;
  };
  /// What calls of volume() for one bridge at one gap (M1's root-find passes)
  /// keep for the next (doc/capillary_young_laplace.md, "M1's passes"):
  /// - the last point evaluated (L, P, dP/dL; on the rising branch also its
  ///   volume and how far down the bridge surely exists): a call whose
  ///   Newton step from it is below the Newton's last-step size returns it
  ///   without an evaluation, as the Newton itself would; else the Newton
  ///   starts there;
  /// - up to kSingleTurnAngle that Newton runs on the rising branch (where
  ///   dP/dL > 0 a root is the largest one) without grid rows;
  /// - where the scan of the grid rows decides (above kSingleTurnAngle, or
  ///   where the rising branch hands over): the cell of its root and the
  ///   range of P over the rows above it, so that a target outside that
  ///   range starts at that cell (`valid`), with the P and L-slopes of the
  ///   cell's two rows;
  /// - the slice.
  /// The roots are the plain call's to round-off. The caller resets
  /// `valid`, `has_point` and `slice` for a new gap (a new solve) and may
  /// set a hint and ask for an estimate.
  struct VolumeScan {
    bool valid = false;
    int row = 0;                 // the root cell's upper row
    double p_min = 0.0, p_max = 0.0;
    double p_upper = 0.0, slope_upper = 0.0;  // P, dP/dL at row
    double p_lower = 0.0, slope_lower = 0.0;  // ... at row - 1
    bool has_point = false;      // (independent of valid: both hold for one gap)
    double point_L = 0.0, point_P = 0.0, point_slope = 0.0;
    double point_floor = 0.0;    // the bridge exists from there to point_L (at this gap)
    double point_V = 0.0;        // exp(point_L) R^3 [m^3], kept by the rising branch (0: not kept)
    double L_lower = 0.0, L_upper = 0.0, R = 0.0;  // the root cell's rows' L; the radius
    /// Set by the caller before a fresh scan: a volume [m^3] near the root
    /// (M1: the bridge's volume from the last solve; 0: none). Up to
    /// kSingleTurnAngle the rising branch's Newton starts there; where the
    /// scan decides, the hint's cell is tried first (two grid rows instead
    /// of the rows from the top down).
    double hint_volume = 0.0;
    /// Set by the caller for an estimate (M1's first two passes, whose
    /// sums only steer the root find): up to kSingleTurnAngle, on the rising
    /// branch, one evaluation and the end of its Newton step, instead of the
    /// Newton run to its last step. Its error is of the order of the square
    /// of that step. The point evaluated is kept as for an exact call.
    bool estimate = false;
    /// The slice of the first call (reset it with the scan, for a new gap).
    Slice slice;
  };
  /// Contact angles up to which P(L) at a fixed gap turns at most once over
  /// the table's volume range, and only at a minimum (tested on a fine grid:
  /// PressureAtAFixedGapTurnsAtMostOnceAtAMinimum; above about 60 deg it can
  /// turn twice, with maxima).
  static constexpr double kSingleTurnAngle = 50.0 * 3.14159265358979323846 / 180.0;

  /// Volume [m^3] of the bridge with Laplace pressure P at gap s (M1 model):
  /// the largest such volume on the stable branch, i.e. the one that is also
  /// stable under pressure control; 0 if no bridge with that pressure exists
  /// at that gap within the table's volume range. If dvolume_dpressure is
  /// given, it receives dV/dP [m^3/Pa] at fixed gap of the returned branch
  /// (the analytic derivative of the interpolant), 0 where V = 0. `scan`
  /// (optional): what the calls for this bridge at this gap keep.
  double volume(const BridgeParams& p, double pressure, double separation,
                double* dvolume_dpressure, VolumeScan* scan) const;
  double volume(const BridgeParams& p, double pressure, double separation,
                double* dvolume_dpressure = nullptr) const;

  /// Stated relative error bound of pressure/force against direct solves, in
  /// the table's validity range (doc/capillary_young_laplace.md): relative to
  /// max(|value|, floor) with the pressure floor gamma / R and the force floor
  /// 2 pi gamma R * 0.01 (R = effective_radius), for s <= 0.98 s_max,
  /// V / R^3 in [kMinVolume, kMaxVolume], R2/R1 in [1, 2], theta in
  /// [0, 85 deg]; the rupture distance to the same relative bound. Measured
  /// worst errors: 1e-4 - 6e-4 (tests print them).
  static constexpr double kRelativeErrorBound = 1e-3;
  /// Validity range of V / R^3, R = effective_radius(R1, R2).
  static constexpr double kMinVolume = 1e-6;
  static constexpr double kMaxVolume = 0.3;
  /// Largest tabulated radius ratio R2/R1 (larger ratios are clamped).
  static constexpr double kMaxRadiusRatio = 3.0;

  /// (Node: the dimensionless contents of one radius-ratio node, exposed
  /// for tests and diagnostics; lengths in units of R = effective_radius.)
  struct Lookup;
  class GapSlice;

  /// A table for contact angle theta with the default node cache
  /// (default_cache_directory()).
  explicit LaplaceTable(double theta);
  /// ... with nodes cached in cache_directory ("" : no cache).
  LaplaceTable(double theta, std::string cache_directory);

  /// Where built radius-ratio nodes are kept between runs
  /// (doc/capillary_young_laplace.md, "Cache"): $LIQUID_TABLE_CACHE if set
  /// ("", "0" or "off": no cache), else $XDG_CACHE_HOME/liggghts-liquid/
  /// laplace-table, else $HOME/.cache/liggghts-liquid/laplace-table; "" if
  /// none of these is set.
  static std::string default_cache_directory();
  const std::string& cache_directory() const { return cache_directory_; }
  ~LaplaceTable();
  LaplaceTable(const LaplaceTable&) = delete;
  LaplaceTable& operator=(const LaplaceTable&) = delete;

  double contact_angle() const { return theta_; }
  /// Number of radius-ratio nodes built so far (computed or read from the cache).
  int built_nodes() const;
  /// How many of them were read from the on-disk cache.
  int loaded_nodes() const { return loaded_.load(std::memory_order_relaxed); }

 private:
  static constexpr int kRatioNodes = 17;  // ratio nodes c_k = (k h)^3, h = 0.05

  const Node& node(int k) const;
  const Node& build(int k) const;
  int locate_ratio(const BridgeParams& p, Lookup* out) const;
  bool locate(const BridgeParams& p, double volume, Lookup* out) const;
  GapSlice slice(const BridgeParams& p, double separation) const;
  double scanned_volume(const GapSlice& g, double pressure, double* dvolume_dpressure,
                        VolumeScan* scan) const;
  double cell_root(const GapSlice& g, double pressure, double lo, double f_lo, double hi,
                   double f_hi, double hint_L, VolumeScan* scan, double* dvolume_dpressure) const;
  double rising_root(const GapSlice& g, double pressure, double L, double L_ref, double V_ref,
                     VolumeScan* scan, double* dvolume_dpressure) const;
  double rising_estimate(const GapSlice& g, double pressure, double L, double L_ref, double V_ref,
                         VolumeScan* scan, double* dvolume_dpressure) const;

  double theta_;
  bool single_turn_;  // theta_ <= kSingleTurnAngle
  std::string cache_directory_;
  mutable std::atomic<int> loaded_{0};
  mutable std::array<std::atomic<const Node*>, kRatioNodes> nodes_{};
  mutable std::vector<std::unique_ptr<Node>> owned_;  // guarded by build_mutex_
  mutable std::mutex build_mutex_;
};

}  // namespace capillary
