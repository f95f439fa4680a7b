// Geometry of an angular-periodic sector about the z axis (fix wedge/periodic,
// doc/fix_wedge_periodic.md): the sector phi_lo <= phi <= phi_hi of arc angle
// alpha = phi_hi - phi_lo <= pi, bounded by two half-planes through the axis
// ("faces"). Space is periodic under the rotation R(alpha) about z: a point
// beyond the upper face is the point R(-alpha) p inside the lower face, and
// vice versa. Pure geometry, no LIGGGHTS.
#pragma once

#include <string>
#include <vector>

namespace capillary {

/// Rotation about the z axis by a fixed angle, applied in place.
class ZRotation {
 public:
  explicit ZRotation(double angle);
  double angle() const { return angle_; }
  ZRotation inverse() const { return ZRotation(-angle_); }
  /// Rotates the vector v (positions, velocities, spins, forces alike).
  void apply(double v[3]) const {
    const double x = v[0], y = v[1];
    v[0] = c_ * x - s_ * y;
    v[1] = s_ * x + c_ * y;
  }

 private:
  double angle_, c_, s_;
};

class AngularSector {
 public:
  /// The sector phi_lo <= phi <= phi_hi (radians), 0 < phi_hi - phi_lo <= pi.
  /// Throws std::invalid_argument otherwise.
  AngularSector(double phi_lo, double phi_hi);

  double phi_lo() const { return phi_lo_; }
  double phi_hi() const { return phi_hi_; }
  double angle() const { return phi_hi_ - phi_lo_; }

  /// Signed distance of p to the plane of the lower / upper face, positive on
  /// the sector's side: r sin(phi - phi_lo), r sin(phi_hi - phi).
  double distance_lower(const double p[3]) const;
  double distance_upper(const double p[3]) const;

  /// Distance of p to the half-plane of a face (the face itself, not its
  /// plane's continuation through the axis), for points on the sector's side.
  double distance_to_lower_face(const double p[3]) const;
  double distance_to_upper_face(const double p[3]) const;

  bool contains(const double p[3]) const {
    return distance_lower(p) >= 0.0 && distance_upper(p) >= 0.0;
  }

  /// The number of sector angles (+1, -1 or 0) that p must be rotated by to
  /// come back into the sector: +1 beyond the lower face, -1 beyond the upper
  /// face. A point that one rotation does not bring back (it moved by more
  /// than a sector since the last check) gives 0 and sets *lost.
  int turns_into_sector(const double p[3], bool* lost) const;

  /// The images p needs as a ghost, a point of the sector within `cutoff` of
  /// a face: +1 (rotated by +alpha, beyond the upper face) when p is near the
  /// lower face, -1 when near the upper face; 0, 1 or 2 entries.
  std::vector<int> image_turns(const double p[3], double cutoff) const;

  /// True when a point at the distance r from the axis and its image are
  /// closer than twice the cutoff, 2 r sin(alpha / 2) < 2 cutoff: then one
  /// grain could meet another grain and its image at once.
  bool too_narrow_at(double r, double cutoff) const;

  /// The rotation by turns * alpha.
  ZRotation rotation(int turns) const { return ZRotation(turns * angle()); }

 private:
  double phi_lo_, phi_hi_;
  double cos_lo_, sin_lo_, cos_hi_, sin_hi_;
};

/// Offsets of the 3-vectors among per-contact history values named `names`:
/// every run of three consecutive names equal but for one character that is
/// x, y and z in turn ("shearx", "sheary", "shearz"; "r_torquex_old", ...).
/// A contact's history values at offsets k, k+1, k+2 then rotate like a vector.
std::vector<int> history_vector_offsets(const std::vector<std::string>& names);

}  // namespace capillary
