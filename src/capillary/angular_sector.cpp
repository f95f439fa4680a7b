// Geometry of an angular-periodic sector: see angular_sector.h.
#include "capillary/angular_sector.h"

#include <cmath>
#include <stdexcept>

namespace capillary {

ZRotation::ZRotation(double angle) : angle_(angle), c_(std::cos(angle)), s_(std::sin(angle)) {}

AngularSector::AngularSector(double phi_lo, double phi_hi)
    : phi_lo_(phi_lo), phi_hi_(phi_hi), cos_lo_(std::cos(phi_lo)), sin_lo_(std::sin(phi_lo)),
      cos_hi_(std::cos(phi_hi)), sin_hi_(std::sin(phi_hi)) {
  const double alpha = phi_hi - phi_lo;
  if (!(alpha > 0.0) || alpha > M_PI * (1.0 + 1e-12))
    throw std::invalid_argument("the sector angle phi_hi - phi_lo must be in (0, pi]");
}

double AngularSector::distance_lower(const double p[3]) const {
  return -sin_lo_ * p[0] + cos_lo_ * p[1];
}

double AngularSector::distance_upper(const double p[3]) const {
  return sin_hi_ * p[0] - cos_hi_ * p[1];
}

// The face is the half-plane t >= 0 of its plane, t the coordinate along the
// face's direction (cos phi, sin phi); behind the axis the nearest point of
// the face is the axis itself.
double AngularSector::distance_to_lower_face(const double p[3]) const {
  const double t = cos_lo_ * p[0] + sin_lo_ * p[1];
  return t >= 0.0 ? std::fabs(distance_lower(p)) : std::hypot(p[0], p[1]);
}

double AngularSector::distance_to_upper_face(const double p[3]) const {
  const double t = cos_hi_ * p[0] + sin_hi_ * p[1];
  return t >= 0.0 ? std::fabs(distance_upper(p)) : std::hypot(p[0], p[1]);
}

int AngularSector::turns_into_sector(const double p[3], bool* lost) const {
  *lost = false;
  if (contains(p)) return 0;
  // Beyond which face: the one whose half-plane is nearer (for alpha <= pi
  // the outside of the sector is split by the plane bisecting its opening).
  const int turns = distance_to_lower_face(p) <= distance_to_upper_face(p) ? +1 : -1;
  double q[3] = {p[0], p[1], p[2]};
  rotation(turns).apply(q);
  if (!contains(q)) {
    *lost = true;
    return 0;
  }
  return turns;
}

std::vector<int> AngularSector::image_turns(const double p[3], double cutoff) const {
  std::vector<int> turns;
  if (distance_to_lower_face(p) < cutoff) turns.push_back(+1);
  if (distance_to_upper_face(p) < cutoff) turns.push_back(-1);
  return turns;
}

bool AngularSector::too_narrow_at(double r, double cutoff) const {
  return r * std::sin(0.5 * angle()) < cutoff;
}

std::vector<int> history_vector_offsets(const std::vector<std::string>& names) {
  std::vector<int> offsets;
  for (size_t k = 0; k + 2 < names.size();) {
    const std::string &a = names[k], &b = names[k + 1], &c = names[k + 2];
    bool vector = a.size() == b.size() && a.size() == c.size() && !a.empty();
    size_t where = std::string::npos;
    for (size_t i = 0; vector && i < a.size(); ++i) {
      if (a[i] == b[i] && a[i] == c[i]) continue;
      if (where != std::string::npos || a[i] != 'x' || b[i] != 'y' || c[i] != 'z') vector = false;
      where = i;
    }
    if (vector && where != std::string::npos) {
      offsets.push_back(static_cast<int>(k));
      k += 3;
    } else {
      ++k;
    }
  }
  return offsets;
}

}  // namespace capillary
