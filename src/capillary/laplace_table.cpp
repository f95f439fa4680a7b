// Tabulated Young-Laplace bridge (doc/physics.md section 2). Grid, interpolation
// and error bound: doc/capillary_young_laplace.md section 4.
//
// Radius ratio: c = (R2 - R1) / (R2 + R1) in [0, 1) (c ~ ln(R2/R1) / 2),
// nodes c_k = (k h)^3, h = 0.05, built lazily, linear interpolation in c
// between two nodes. The cubic spacing follows the |c|^(2/3) dependence of
// the rupture distance near equal spheres (symmetry-breaking branch point,
// young_laplace.cpp) for contact angles above about 30 deg.
//
// One node: lengths in units of the Derjaguin radius R = 2 R1 R2 / (R1 + R2),
// v = V / R^3. Grid: L = ln v uniform over [ln kMinVolume, ln kMaxVolume]
// (kVolumeNodes, plus kVolumeMargin nodes beyond each end so that the
// validity range avoids the one-sided end slopes), and the gap coordinate
// psi uniform over [0, 1] (kGapNodes; psi = 1 contact, psi = 0 rupture):
//   x = s / s_max(v),  X = x (1 + e) / (x + e),  psi = sqrt(1 - X),
//   e = 2 v^(1/4).
// The rational stretch X(x) resolves the contact region, where P and F vary
// on the gap scale ~ sqrt(V / R) << s_max for small bridges (it makes the
// near-hyperbolic P(s) ~ 1/(s + s0) nearly linear in X); the square root
// resolves rupture, where P and F go like sqrt(s_max - s) (psi is smooth
// there: psi^2 = e (1 - x) / (x + e)). Per node and grid point: the suction
// u R / gamma and the force F / (2 pi gamma R); per volume: s_max / R and e.
// Interpolation: bicubic Hermite (C1) in (L, psi) with five-point node
// slopes; the L-slopes pass a Fritsch-Carlson (Hyman) filter, so each
// psi-row is monotone in V wherever its data are.
//
// Lookup (locate, field_at), kept short for the per-contact cost: the ratio
// interval from a bucket table, one division for the radii, one log for the
// volume cell, one division and one square root for psi. Both ratio nodes
// share the cells and the Hermite bases; their blend weights (and the output
// scale) are folded into the L-basis, so that their data enter one sum.
// (value, L-slope) pairs are processed two doubles at a time.
#include "capillary/laplace_table.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>
#include <type_traits>

#include <unistd.h>

#include "capillary/young_laplace.h"

namespace capillary {

namespace {

constexpr int kVolumeNodes = 41;
constexpr int kVolumeMargin = 2;
constexpr int kVolumeRows = kVolumeNodes + 2 * kVolumeMargin;  // most volumes a node holds
constexpr int kGapNodes = 25;
constexpr double kRatioStep = 0.05;  // in c^(1/3)

// c_k = (k h)^3: radius-ratio coordinate of node k.
constexpr double ratio_node(int k) {
  return (k * kRatioStep) * (k * kRatioStep) * (k * kRatioStep);
}

// The nodes c_k and 1 / (c_{k+1} - c_k) for the kRatioIntervals intervals
// between them, tabulated so that a lookup only reads them.
constexpr int kRatioIntervals = 16;
constexpr std::array<double, kRatioIntervals + 1> kRatioNodeValues = [] {
  std::array<double, kRatioIntervals + 1> a{};
  for (int k = 0; k <= kRatioIntervals; ++k) a[k] = ratio_node(k);
  return a;
}();
constexpr std::array<double, kRatioIntervals> kInverseRatioSpacing = [] {
  std::array<double, kRatioIntervals> a{};
  for (int k = 0; k < kRatioIntervals; ++k) a[k] = 1.0 / (ratio_node(k + 1) - ratio_node(k));
  return a;
}();

// Ratio interval search without a loop (a search loop mispredicts whenever
// consecutive contacts have different radius ratios): uniform buckets of
// width 1/kRatioBuckets in c, each holding at most one node, so the bucket's
// first interval and one comparison give the interval.
constexpr int kRatioBuckets = 1024;
constexpr double kRatioSearchEnd = 0.5;  // c_max = (3 - 1) / (3 + 1): the buckets cover [0, c_max]
constexpr int kUsedRatioBuckets = static_cast<int>(kRatioSearchEnd * kRatioBuckets) + 1;
constexpr std::array<unsigned char, kUsedRatioBuckets> kBucketInterval = [] {
  std::array<unsigned char, kUsedRatioBuckets> a{};
  for (int b = 0; b < kUsedRatioBuckets; ++b) {
    int k = 0;
    while (k + 1 < kRatioIntervals && ratio_node(k + 1) <= static_cast<double>(b) / kRatioBuckets) ++k;
    a[b] = static_cast<unsigned char>(k);
  }
  return a;
}();
constexpr bool buckets_hold_at_most_one_node() {
  for (int b = 0; b < kUsedRatioBuckets; ++b) {
    int inside = 0;
    for (int k = 1; k < kRatioIntervals; ++k)
      inside += static_cast<double>(b) / kRatioBuckets < ratio_node(k) &&
                ratio_node(k) <= static_cast<double>(b + 1) / kRatioBuckets;
    if (inside > 1) return false;
  }
  return true;
}
static_assert(buckets_hold_at_most_one_node(), "ratio buckets too coarse");

// Ratio interval k (c_k <= c < c_{k+1}, k <= kRatioIntervals - 1) of c in
// [0, kRatioSearchEnd].
constexpr int ratio_interval(double c) {
  const double inside = std::min(std::max(0.0, c), kRatioSearchEnd);  // (and NaN -> 0)
  const int k = kBucketInterval[static_cast<int>(inside * kRatioBuckets)];
  return k + (k + 1 < kRatioIntervals && kRatioNodeValues[k + 1] <= c ? 1 : 0);
}

// The search the buckets replace; both agree at every node, next to it and
// on a fine grid (checked at compile time).
constexpr int linear_ratio_interval(double c) {
  int k = 0;
  while (k + 1 < kRatioIntervals && ratio_node(k + 1) <= c) ++k;
  return k;
}
constexpr bool ratio_search_agrees() {
  for (int n = 0; n <= 4000; ++n) {
    const double c = kRatioSearchEnd * n / 4000;
    if (ratio_interval(c) != linear_ratio_interval(c)) return false;
  }
  for (int k = 0; k <= kRatioIntervals; ++k) {
    for (const double f : {1.0 - 1e-15, 1.0, 1.0 + 1e-15}) {
      const double c = std::min(ratio_node(k) * f, kRatioSearchEnd);
      if (ratio_interval(c) != linear_ratio_interval(c)) return false;
    }
  }
  return true;
}
static_assert(ratio_search_agrees(), "bucket search differs from the linear search");

// Stretch parameter e = 2 v^(1/4) of the gap coordinate (header comment).
inline double gap_stretch(double v) { return 2.0 * std::sqrt(std::sqrt(v)); }

// Gap fraction x = s / s_max at gap coordinate psi, the inverse of
// psi = sqrt(1 - X), X = x (1 + e) / (x + e): x = e X / (1 + e - X).
inline double gap_fraction(double psi, double e) {
  const double X = 1.0 - psi * psi;
  return e * X / (1.0 + e - X);
}

// Two doubles in one SSE2 register (GCC/Clang vector extension: element-wise
// arithmetic, a scalar operand applies to both lanes): the lookup works on
// (value, slope) pairs, which halves its arithmetic instructions.
typedef double Pair __attribute__((vector_size(16)));
inline Pair splat(double a) { return Pair{a, a}; }
inline double sum(Pair p) { return p[0] + p[1]; }

// Cubic Hermite basis on [0, 1] (slope terms pre-multiplied by h) as the
// weights of each end's (value, slope): at0 = (h00, h10), at1 = (h01, h11).
// Factored forms, h00 = (1 + 2t) (1 - t)^2, h10 = t (1 - t)^2,
// h01 = t^2 (3 - 2t), h11 = -t^2 (1 - t): fewer dependent operations than the
// expanded cubics, and exactly (1, 0), (0, 0) at t = 0 and (0, 0), (1, 0) at 1.
struct Basis {
  Pair at0, at1;
  explicit Basis(double t) {
    const Pair tt = splat(t), u = 1.0 - tt;
    at0 = (u * u) * (Pair{1.0, 0.0} + Pair{2.0, 1.0} * tt);
    at1 = (tt * tt) * (Pair{3.0, -1.0} + Pair{-2.0, 1.0} * tt);
  }
  // Cubic through the two ends' (value, slope) pairs.
  double interpolate(Pair end0, Pair end1) const { return sum(at0 * end0 + at1 * end1); }
};

// Fourth-order (five-point) derivative estimates on a uniform grid (unit
// spacing), one-sided near the ends; lower order for very short grids.
std::vector<double> grid_slopes(const std::vector<double>& f) {
  const std::size_t n = f.size();
  std::vector<double> m(n, 0.0);
  if (n < 5) {
    for (std::size_t i = 0; i < n && n >= 2; ++i) {
      const std::size_t l = i > 0 ? i - 1 : 0, r = i + 1 < n ? i + 1 : n - 1;
      m[i] = (f[r] - f[l]) / static_cast<double>(r - l);
    }
    return m;
  }
  m[0] = (-25.0 * f[0] + 48.0 * f[1] - 36.0 * f[2] + 16.0 * f[3] - 3.0 * f[4]) / 12.0;
  m[1] = (-3.0 * f[0] - 10.0 * f[1] + 18.0 * f[2] - 6.0 * f[3] + f[4]) / 12.0;
  for (std::size_t i = 2; i + 2 < n; ++i)
    m[i] = (f[i - 2] - 8.0 * f[i - 1] + 8.0 * f[i + 1] - f[i + 2]) / 12.0;
  m[n - 2] = (3.0 * f[n - 1] + 10.0 * f[n - 2] - 18.0 * f[n - 3] + 6.0 * f[n - 4] - f[n - 5]) / 12.0;
  m[n - 1] = (25.0 * f[n - 1] - 48.0 * f[n - 2] + 36.0 * f[n - 3] - 16.0 * f[n - 4] + 3.0 * f[n - 5]) / 12.0;
  return m;
}

// Fritsch-Carlson / Hyman filter: slopes keep the sign of the adjacent
// secants and at most 3 times their size, zero at local extrema of the data,
// so the Hermite interpolant is monotone on every monotone interval.
void monotone_filter(const std::vector<double>& f, std::vector<double>* m) {
  const std::size_t n = f.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double left = i > 0 ? f[i] - f[i - 1] : f[1] - f[0];
    const double right = i + 1 < n ? f[i + 1] - f[i] : f[n - 1] - f[n - 2];
    double& s = (*m)[i];
    if (left * right <= 0.0) {
      s = 0.0;
      continue;
    }
    const double bound = 3.0 * std::min(std::fabs(left), std::fabs(right));
    s = std::copysign(std::min(std::fabs(s), bound), left);
  }
}

// Values and unit-spacing slopes of one field at every grid point, stored
// inline (fixed size, row-major in (volume, gap)) so that a lookup reaches
// them from the node pointer with one load. A point holds the pairs
// (f, f_L) and (f_w, f_Lw), each a (value, L-slope) pair like the weights
// Basis::at0 and at1 of the interpolation in L.
struct HermiteField {
  struct alignas(32) Point {  // (aligned: no point straddles a cache line)
    Pair f;   // value and L-slope
    Pair fw;  // w-slope and its L-slope (cross slope)
  };
  std::array<Point, kVolumeRows * kGapNodes> c{};

  void build(const std::vector<double>& values, int nv) {
    constexpr int nw = kGapNodes;
    std::vector<double> fl(nv * nw);
    for (int j = 0; j < nw; ++j) {  // L-slopes along each w-row, monotone
      std::vector<double> row(nv);
      for (int i = 0; i < nv; ++i) row[i] = values[i * nw + j];
      std::vector<double> m = grid_slopes(row);
      monotone_filter(row, &m);
      for (int i = 0; i < nv; ++i) fl[i * nw + j] = m[i];
    }
    for (int i = 0; i < nv; ++i) {  // w-slopes and cross slopes along columns
      std::vector<double> col(values.begin() + i * nw, values.begin() + (i + 1) * nw);
      std::vector<double> colL(fl.begin() + i * nw, fl.begin() + (i + 1) * nw);
      const std::vector<double> m = grid_slopes(col), mL = grid_slopes(colL);
      for (int j = 0; j < nw; ++j) {
        const int k = i * nw + j;
        c[k] = {Pair{values[k], fl[k]}, Pair{m[j], mL[j]}};
      }
    }
  }

  // The points (i, j), (i, j + 1) and, kGapNodes further, (i + 1, j), (i + 1, j + 1).
  const Point* cell(int i, int j) const { return &c[i * kGapNodes + j]; }
};

// Rupture gap and gap stretch of one tabulated volume, each with its unit-
// spacing L-slope, so that a volume cell's numbers are 64 contiguous bytes.
struct VolumeRow {
  Pair smax;     // s_max / R and slope (monotone-filtered)
  Pair stretch;  // gap stretch e(v) and slope
};

}  // namespace

struct LaplaceTable::Node {
  double a = 1.0;               // R1 / R2 of the node
  double log_v0 = 0.0, dlog_v = 1.0;
  double inv_dlog_v = 1.0;
  int nv = 0;                   // volume nodes actually solved (may stop early)
  std::array<VolumeRow, kVolumeRows> rows{};
  HermiteField suction;         // u R / gamma
  HermiteField force;           // F / (2 pi gamma R)
};

namespace {

// Builds one radius-ratio node: for each volume the stable branch (young_
// laplace.h), continued from the previous volume's contact bridge, sampled
// at the kGapNodes rupture coordinates.
std::unique_ptr<LaplaceTable::Node> build_node(double theta, double c) {
  auto node = std::make_unique<LaplaceTable::Node>();
  const double a = (1.0 - c) / (1.0 + c);        // R1/R2
  const double R_over_R2 = 2.0 * a / (1.0 + a);  // effective radius / R2
  node->a = a;
  node->dlog_v = (std::log(LaplaceTable::kMaxVolume) - std::log(LaplaceTable::kMinVolume)) /
                 (kVolumeNodes - 1);
  node->log_v0 = std::log(LaplaceTable::kMinVolume) - kVolumeMargin * node->dlog_v;
  std::vector<double> u, F, smax, stretch;
  ScaledBridge hint;
  bool have_hint = false;
  for (int i = 0; i < kVolumeRows; ++i) {
    const double v = std::exp(node->log_v0 + i * node->dlog_v);
    const double v_scaled = v * R_over_R2 * R_over_R2 * R_over_R2;  // V / R2^3
    ScaledStableBranch branch(a, theta, v_scaled, have_hint ? &hint : nullptr);
    if (!branch.valid() && have_hint) branch = ScaledStableBranch(a, theta, v_scaled);
    if (!branch.valid()) break;  // the node's range ends here
    hint = branch.contact();
    have_hint = true;
    smax.push_back(branch.max_gap() / R_over_R2);
    const double e = gap_stretch(v);
    stretch.push_back(e);
    for (int j = 0; j < kGapNodes; ++j) {
      const double psi = static_cast<double>(j) / (kGapNodes - 1);
      const double w = std::sqrt(std::max(0.0, 1.0 - gap_fraction(psi, e)));
      const ScaledBridge b = branch.at_rupture_coordinate(w);
      u.push_back(b.suction * R_over_R2);   // u* = u R2 / gamma -> u R / gamma
      F.push_back(b.force / R_over_R2);     // F / (2 pi gamma R2) -> / (2 pi gamma R)
    }
    node->nv = i + 1;
  }
  if (node->nv < 2) {
    node->nv = 0;
    return node;
  }
  node->inv_dlog_v = 1.0 / node->dlog_v;
  std::vector<double> smax_slope = grid_slopes(smax);
  monotone_filter(smax, &smax_slope);
  const std::vector<double> stretch_slope = grid_slopes(stretch);
  for (int i = 0; i < node->nv; ++i)
    node->rows[i] = {Pair{smax[i], smax_slope[i]}, Pair{stretch[i], stretch_slope[i]}};
  node->suction.build(u, node->nv);
  node->force.build(F, node->nv);
  return node;
}

// ---- On-disk cache of built nodes (doc/capillary_young_laplace.md, "Cache").
//
// One file per (build fingerprint, contact angle, ratio node): a header and
// the node's bytes as built (Node is trivially copyable and zero-initialised
// before it is filled, so its padding is zero too). A node read back is
// therefore the node a fresh build gives, bit for bit, as long as the code
// and the compiler that build it are the same: the fingerprint
// (LIQUID_TABLE_BUILD_HASH, src/capillary/CMakeLists.txt) hashes the sources
// of the build (laplace_table, young_laplace, toroidal, bridge.h), the
// compiler and its flags. Files are written under a unique temporary name
// and renamed into place (atomic on POSIX), so ranks and runs writing the
// same node at once never expose a partial file; any header mismatch, short
// read or checksum failure counts as a miss (the node is built and the file
// rewritten).

#ifndef LIQUID_TABLE_BUILD_HASH
// Built outside CMake: a fingerprint of this compilation only.
#define LIQUID_TABLE_BUILD_HASH __VERSION__ " " __DATE__ " " __TIME__
#endif

constexpr std::uint64_t kCacheFormat = 1;  // bump when the file layout changes

std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h = 1469598103934665603ull) {
  const auto* b = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  return h;
}

std::uint64_t build_fingerprint() {
  static const std::uint64_t h = [] {
    const char* text = LIQUID_TABLE_BUILD_HASH;
    std::uint64_t v = fnv1a(text, std::strlen(text));
    const std::uint64_t layout[] = {kCacheFormat, sizeof(LaplaceTable::Node), kVolumeNodes,
                                    kVolumeMargin, kGapNodes};
    return fnv1a(layout, sizeof layout, v);
  }();
  return h;
}

struct CacheHeader {
  char magic[8];
  std::uint64_t fingerprint;
  std::uint64_t theta_bits;
  std::uint64_t node;
  std::uint64_t size;
  std::uint64_t checksum;  // of the node's bytes
};

std::uint64_t bits_of(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

CacheHeader cache_header(double theta, int k) {
  CacheHeader h{};
  std::memcpy(h.magic, "LIQLAPT", 8);
  h.fingerprint = build_fingerprint();
  h.theta_bits = bits_of(theta);
  h.node = static_cast<std::uint64_t>(k);
  h.size = sizeof(LaplaceTable::Node);
  return h;
}

std::filesystem::path cache_file(const std::string& dir, double theta, int k) {
  char name[96];
  std::snprintf(name, sizeof name, "node-%016llx-%016llx-%02d.bin",
                static_cast<unsigned long long>(build_fingerprint()),
                static_cast<unsigned long long>(bits_of(theta)), k);
  return std::filesystem::path(dir) / name;
}

static_assert(std::is_trivially_copyable<LaplaceTable::Node>::value,
              "the cache stores nodes as bytes");

std::unique_ptr<LaplaceTable::Node> load_node(const std::string& dir, double theta, int k) {
  std::ifstream in(cache_file(dir, theta, k), std::ios::binary);
  if (!in) return nullptr;
  CacheHeader h{}, want = cache_header(theta, k);
  if (!in.read(reinterpret_cast<char*>(&h), sizeof h)) return nullptr;
  want.checksum = h.checksum;
  if (std::memcmp(&h, &want, sizeof h) != 0) return nullptr;
  auto node = std::make_unique<LaplaceTable::Node>();
  if (!in.read(reinterpret_cast<char*>(node.get()), sizeof(LaplaceTable::Node))) return nullptr;
  if (in.peek() != std::char_traits<char>::eof()) return nullptr;  // longer than a node
  if (fnv1a(node.get(), sizeof(LaplaceTable::Node)) != h.checksum) return nullptr;
  return node;
}

void store_node(const std::string& dir, double theta, int k, const LaplaceTable::Node& node) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const std::filesystem::path target = cache_file(dir, theta, k);
  static std::atomic<unsigned> serial{0};
  char suffix[96];
  std::snprintf(suffix, sizeof suffix, ".tmp-%ld-%zx-%u", static_cast<long>(getpid()),
                std::hash<std::thread::id>()(std::this_thread::get_id()), serial++);
  std::filesystem::path tmp = target;
  tmp += suffix;
  CacheHeader h = cache_header(theta, k);
  h.checksum = fnv1a(&node, sizeof node);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return;
    out.write(reinterpret_cast<const char*>(&h), sizeof h);
    out.write(reinterpret_cast<const char*>(&node), sizeof node);
    out.close();
    if (!out) {
      std::filesystem::remove(tmp, ec);
      return;
    }
  }
  std::filesystem::rename(tmp, target, ec);  // atomic replace; a reader sees old or new
  if (ec) std::filesystem::remove(tmp, ec);
}

}  // namespace

std::string LaplaceTable::default_cache_directory() {
  const char* env = std::getenv("LIQUID_TABLE_CACHE");
  if (env) {
    if (*env == '\0' || std::strcmp(env, "off") == 0 || std::strcmp(env, "0") == 0) return "";
    return env;
  }
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  if (xdg && *xdg == '/') return std::string(xdg) + "/liggghts-liquid/laplace-table";
  const char* home = std::getenv("HOME");
  if (home && *home == '/') return std::string(home) + "/.cache/liggghts-liquid/laplace-table";
  return "";
}

// Everything a lookup needs after locating (p, V): the two ratio nodes and
// their weights, the scale R, the volume cell with its Hermite basis, and
// the rupture gap and gap stretch there.
struct LaplaceTable::Lookup {
  const Node* n0 = nullptr;
  const Node* n1 = nullptr;
  double t = 0.0;       // weight of n1 (n0 has 1 - t)
  double R = 0.0;       // effective radius
  double inv_R = 0.0;   // 1 / R
  int i = 0;            // volume cell
  Basis bx{0.0};        // Hermite basis at the position in the cell
  double extra = 0.0;   // ln v beyond the table range (0 inside)
  double smax = 0.0;    // rupture gap [m]
  double smax_R = 0.0;  // rupture gap / R
  double stretch = 0.0; // gap stretch e(v) at the clamped volume
};

LaplaceTable::LaplaceTable(double theta) : LaplaceTable(theta, default_cache_directory()) {}

LaplaceTable::LaplaceTable(double theta, std::string cache_directory)
    : theta_(theta),
      single_turn_(theta <= kSingleTurnAngle),
      cache_directory_(std::move(cache_directory)) {
  for (auto& n : nodes_) n.store(nullptr, std::memory_order_relaxed);
}

LaplaceTable::~LaplaceTable() = default;

const LaplaceTable& LaplaceTable::for_contact_angle(double theta) {
  static std::mutex cache_mutex;
  static std::map<double, std::unique_ptr<LaplaceTable>> cache;
  std::lock_guard<std::mutex> lock(cache_mutex);
  auto& entry = cache[theta];
  if (!entry) entry = std::make_unique<LaplaceTable>(theta);
  return *entry;
}

int LaplaceTable::built_nodes() const {
  int n = 0;
  for (const auto& p : nodes_) n += p.load(std::memory_order_acquire) != nullptr;
  return n;
}

inline const LaplaceTable::Node& LaplaceTable::node(int k) const {
  const Node* p = nodes_[k].load(std::memory_order_acquire);
  return p ? *p : build(k);
}

// Slow path of node(): builds node k under the mutex (double-checked).
const LaplaceTable::Node& LaplaceTable::build(int k) const {
  std::lock_guard<std::mutex> lock(build_mutex_);
  const Node* p = nodes_[k].load(std::memory_order_relaxed);
  if (!p) {
    std::unique_ptr<Node> built;
    if (!cache_directory_.empty()) built = load_node(cache_directory_, theta_, k);
    if (built) {
      loaded_.fetch_add(1, std::memory_order_relaxed);
    } else {
      built = build_node(theta_, ratio_node(k));
      if (!cache_directory_.empty()) store_node(cache_directory_, theta_, k, *built);
    }
    owned_.push_back(std::move(built));
    p = owned_.back().get();
    nodes_[k].store(p, std::memory_order_release);
  }
  return *p;
}

// The radius-ratio part of locate(): the two ratio nodes and their weight,
// R and 1 / R; returns the number of volume rows both nodes hold.
inline int LaplaceTable::locate_ratio(const BridgeParams& p, Lookup* q) const {
  static_assert(kRatioNodes == kRatioIntervals + 1, "ratio grid");
  static_assert(kMaxRadiusRatio < 3.1, "c_max must lie inside the last ratio node");
  const double lo = std::min(p.R1, p.R2), hi = std::max(p.R1, p.R2);
  const double sum = lo + hi, product = lo * hi;
  const double inv = 1.0 / (sum * product);  // the only division here
  constexpr double c_max = (kMaxRadiusRatio - 1.0) / (kMaxRadiusRatio + 1.0);
  static_assert(c_max <= kRatioSearchEnd, "ratio buckets must cover c_max");
  const double c = std::min((hi - lo) * product * inv, c_max);  // (R2 - R1) / (R2 + R1)
  const int k = ratio_interval(c);
  q->t = (c - kRatioNodeValues[k]) * kInverseRatioSpacing[k];
  q->n0 = &node(k);
  q->n1 = q->t > 0.0 ? &node(k + 1) : q->n0;
  q->R = 2.0 * product * product * inv;       // 2 R1 R2 / (R1 + R2)
  q->inv_R = 0.5 * sum * sum * inv;           // (R1 + R2) / (2 R1 R2)
  return std::min(q->n0->nv, q->n1->nv);
}

inline bool LaplaceTable::locate(const BridgeParams& p, double volume, Lookup* q) const {
  if (!(volume > 0.0)) return false;
  const int nv = locate_ratio(p, q);
  if (nv < 2) return false;
  const double log_v = std::log(volume * (q->inv_R * q->inv_R * q->inv_R));
  const double pos = (log_v - q->n0->log_v0) * q->n0->inv_dlog_v;
  // Truncation equals floor for pos >= 0, and the clamp maps pos < 0 to 0.
  q->i = std::clamp(static_cast<int>(pos), 0, nv - 2);
  const double x = std::min(std::max(pos - q->i, 0.0), 1.0);  // (branch-free clamp)
  q->bx = Basis(x);
  q->extra = (pos - (q->i + x)) * q->n0->dlog_v;
  // Rupture gap: the ratio nodes' data blended first (they are ready before
  // x; linear in t, so the same as blending the interpolants), then one
  // Hermite cubic in L.
  const VolumeRow* r0 = &q->n0->rows[q->i];
  const VolumeRow* r1 = &q->n1->rows[q->i];
  const double t0 = 1.0 - q->t;
  q->smax_R = q->bx.interpolate(t0 * r0[0].smax + q->t * r1[0].smax,
                                t0 * r0[1].smax + q->t * r1[1].smax);
  // Outside the volume range: s_max ~ V^(1/3).
  if (q->extra != 0.0) q->smax_R *= std::exp(q->extra / 3.0);
  q->smax = q->R * q->smax_R;
  q->stretch = q->bx.interpolate(r0[0].stretch, r0[1].stretch);  // same for every ratio node
  return true;
}

namespace {

// Gap coordinate scaled to the gap grid, (kGapNodes - 1) psi, at gap
// 0 <= s < s_max: psi^2 = 1 - X = e (s_max - s) / (s + e s_max) (header
// comment), one division and no cancellation near rupture. In units of R,
// so that it need not wait for s_max in metres; the clamp catches s_max - s
// rounding to below 0 there.
inline double scaled_gap_coordinate(double s, const LaplaceTable::Lookup& q) {
  constexpr double scale2 = (kGapNodes - 1) * (kGapNodes - 1);
  const double s_R = s * q.inv_R, e = q.stretch;
  return std::sqrt(std::max(0.0, scale2 * e * (q.smax_R - s_R) / (s_R + e * q.smax_R)));
}

// Per gap node j + dj (dj = 0, 1) of a cell: pairs whose two lanes add up to
// the field value and to its w-slope there, interpolated in L.
struct GapNodes {
  Pair value[2], slope[2];
};

// One node's cell p (HermiteField::cell) interpolated in L with the weights
// w0, w1 of volume rows i, i + 1 (the L-basis times the node's ratio weight).
inline GapNodes along_L(const HermiteField::Point* p, Pair w0, Pair w1) {
  GapNodes g;
  for (int dj = 0; dj < 2; ++dj) {
    g.value[dj] = w0 * p[dj].f + w1 * p[kGapNodes + dj].f;
    g.slope[dj] = w0 * p[dj].fw + w1 * p[kGapNodes + dj].fw;
  }
  return g;
}

// One field (member f of Node) times scale at the located volume cell and
// scaled gap coordinate yw: both ratio nodes interpolated in L on the same
// cell, their blend weights and the scale folded into the L-basis (known
// before yw, so no multiplication follows the loads), which leaves the
// values and w-slopes at gap nodes j and j + 1; then the cubic in psi.
inline double field_at(const LaplaceTable::Lookup& q, HermiteField LaplaceTable::Node::*f,
                       double yw, double scale) {
  const int j = std::min(static_cast<int>(yw), kGapNodes - 2);
  const double w0 = (1.0 - q.t) * scale, w1 = q.t * scale;
  GapNodes g = along_L((q.n0->*f).cell(q.i, j), w0 * q.bx.at0, w0 * q.bx.at1);
  if (q.t > 0.0) {  // (always true between two nodes, never on a single one)
    const GapNodes g1 = along_L((q.n1->*f).cell(q.i, j), w1 * q.bx.at0, w1 * q.bx.at1);
    for (int dj = 0; dj < 2; ++dj) {
      g.value[dj] = g.value[dj] + g1.value[dj];
      g.slope[dj] = g.slope[dj] + g1.slope[dj];
    }
  }
  // Both lane sums at once: (value, w-slope) at gap node j + dj.
  auto lane_sums = [&](int dj) {
    return Pair{g.value[dj][0], g.slope[dj][0]} + Pair{g.value[dj][1], g.slope[dj][1]};
  };
  return Basis(yw - j).interpolate(lane_sums(0), lane_sums(1));
}

}  // namespace

double LaplaceTable::max_separation(const BridgeParams& p, double volume) const {
  Lookup q;
  return locate(p, volume, &q) ? q.smax : 0.0;
}

double LaplaceTable::pressure(const BridgeParams& p, double volume, double separation) const {
  Lookup q;
  if (!locate(p, volume, &q)) return 0.0;
  const double s = separation > 0.0 ? separation : 0.0;
  if (s >= q.smax) return 0.0;
  double scale = -p.gamma * q.inv_R;  // P = -u gamma / R from the tabulated u R / gamma
  if (q.extra != 0.0) scale *= std::exp(-0.5 * q.extra);  // outside the volume range: u ~ V^(-1/2)
  return field_at(q, &Node::suction, scaled_gap_coordinate(s, q), scale);
}

double LaplaceTable::force(const BridgeParams& p, double volume, double separation) const {
  Lookup q;
  if (!locate(p, volume, &q)) return 0.0;
  const double s = separation > 0.0 ? separation : 0.0;
  if (s >= q.smax) return 0.0;
  // F = 2 pi gamma R F* from the tabulated F* = F / (2 pi gamma R).
  return field_at(q, &Node::force, scaled_gap_coordinate(s, q), 2.0 * M_PI * p.gamma * q.R);
}

namespace {

// Derivative of Basis with respect to t: the weights of each end's
// (value, slope) in p'(t), h00' = -6 t (1 - t), h10' = (1 - t) (1 - 3t),
// h01' = 6 t (1 - t), h11' = t (3t - 2).
struct BasisSlope {
  Pair at0, at1;
  explicit BasisSlope(double t) {
    const double u = 1.0 - t;
    at0 = Pair{-6.0 * t * u, u * (1.0 - 3.0 * t)};
    at1 = Pair{6.0 * t * u, t * (3.0 * t - 2.0)};
  }
  double interpolate(Pair end0, Pair end1) const { return sum(at0 * end0 + at1 * end1); }
};

}  // namespace

// The suction field of one radius-ratio blend at a fixed gap as a function
// of L = ln(V / R^3) alone, with its analytic derivative: what volume()
// solves. The ratio nodes, the radii and the gap are resolved once per call;
// an evaluation then needs no logarithm (it works in L) and no lookup.
class LaplaceTable::GapSlice {
 public:
  GapSlice(const Node* n0, const Node* n1, double t, double R, double inv_R, double gamma,
           double s)
      : n0_(n0), n1_(n1), t_(t), R_(R), s_R_(s * inv_R), scale_(-gamma * inv_R),
        nv_(std::min(n0->nv, n1->nv)) {}
  explicit GapSlice(const Slice& k)
      : n0_(k.n0), n1_(k.n1), t_(k.t), R_(k.R), s_R_(k.s_R), scale_(k.scale), nv_(k.nv) {}
  Slice kept() const { return Slice{n0_, n1_, t_, R_, s_R_, scale_, nv_}; }

  bool valid() const { return nv_ >= 2; }
  double s_R() const { return s_R_; }
  // L of volume grid row i (the rows of both ratio nodes coincide).
  double row_L(int i) const { return n0_->log_v0 + i * n0_->dlog_v; }
  // The grid row at or below L (clamped to the rows' cells).
  int row_below(double L) const { return cell(L).i; }
  int rows() const { return nv_; }
  double R() const { return R_; }

  // Rupture gap / R of volume row i (the Hermite interpolant there).
  double row_smax(int i) const {
    return (1.0 - t_) * n0_->rows[i].smax[0] + t_ * n1_->rows[i].smax[0];
  }

  // s_max / R at L and, if slope, d(s_max / R)/dL; the same interpolant
  // as locate().
  double smax(double L, double* slope) const {
    Cell c = cell(L);
    const VolumeRow* r0 = &n0_->rows[c.i];
    const VolumeRow* r1 = &n1_->rows[c.i];
    const double t0 = 1.0 - t_;
    const Pair e0 = t0 * r0[0].smax + t_ * r1[0].smax, e1 = t0 * r0[1].smax + t_ * r1[1].smax;
    double v = Basis(c.x).interpolate(e0, e1);
    double d = c.extra == 0.0 ? BasisSlope(c.x).interpolate(e0, e1) * n0_->inv_dlog_v : 0.0;
    if (c.extra != 0.0) {
      v *= std::exp(c.extra / 3.0);
      d = v / 3.0;
    }
    if (slope) *slope = d;
    return v;
  }

  // Pressure [Pa] at L and, if slope, dP/dL at fixed gap; false if the gap
  // is at or beyond rupture there. If floor: an L below which the bridge
  // surely exists down to (L itself where that is not known): s_max falls
  // at most at its L-slope here over a step that short, taken twice.
  bool pressure(double L, double* P, double* slope, double* floor = nullptr) const {
    const Cell c = cell(L);
    const VolumeRow* r0 = &n0_->rows[c.i];
    const VolumeRow* r1 = &n1_->rows[c.i];
    const double t0 = 1.0 - t_;
    const Basis bx(c.x);
    const BasisSlope dbx(c.x);
    const Pair m0 = t0 * r0[0].smax + t_ * r1[0].smax, m1 = t0 * r0[1].smax + t_ * r1[1].smax;
    Curve k;
    k.smax = bx.interpolate(m0, m1);
    k.dsmax = dbx.interpolate(m0, m1) * n0_->inv_dlog_v;
    k.e = bx.interpolate(r0[0].stretch, r0[1].stretch);
    k.de = dbx.interpolate(r0[0].stretch, r0[1].stretch) * n0_->inv_dlog_v;
    k.scale = scale_;
    k.dx_dL = n0_->inv_dlog_v;
    if (c.extra != 0.0) {  // clamped (locate()): only the scaling laws depend on L
      k.smax *= std::exp(c.extra / 3.0);
      k.dsmax = k.smax / 3.0;
      k.de = 0.0;
      k.dx_dL = 0.0;
      k.scale *= std::exp(-0.5 * c.extra);
      k.clamped = true;
    }
    if (floor) {
      *floor = L;
      if (!k.clamped && k.dsmax > 0.0 && s_R_ < k.smax) *floor = L - 0.5 * (k.smax - s_R_) / k.dsmax;
    }
    // Values and w-slopes at gap nodes j, j + 1, interpolated in L (Basis)
    // and differentiated in L (BasisSlope).
    return at_gap(k, [&](const HermiteField::Point* q, Pair* g, Pair* gx) {
      for (int dj = 0; dj < 2; ++dj) {
        const HermiteField::Point& a = q[dj];
        const HermiteField::Point& b = q[kGapNodes + dj];
        g[dj] = Pair{sum(bx.at0 * a.f + bx.at1 * b.f), sum(bx.at0 * a.fw + bx.at1 * b.fw)};
        gx[dj] = Pair{sum(dbx.at0 * a.f + dbx.at1 * b.f), sum(dbx.at0 * a.fw + dbx.at1 * b.fw)};
      }
    }, c.i, P, slope);
  }

  // pressure() at L = row_L(i), read off the grid data (the interpolant's
  // values and L-slopes there) without the L-interpolation.
  bool row_pressure(int i, double* P, double* slope) const {
    const double t0 = 1.0 - t_;
    const Pair m = t0 * n0_->rows[i].smax + t_ * n1_->rows[i].smax;
    Curve k;
    k.smax = m[0];
    k.dsmax = m[1] * n0_->inv_dlog_v;
    k.e = n0_->rows[i].stretch[0];
    k.de = n0_->rows[i].stretch[1] * n0_->inv_dlog_v;
    k.scale = scale_;
    k.dx_dL = n0_->inv_dlog_v;
    return at_gap(k, [](const HermiteField::Point* q, Pair* g, Pair* gx) {
      for (int dj = 0; dj < 2; ++dj) {
        g[dj] = Pair{q[dj].f[0], q[dj].fw[0]};
        gx[dj] = Pair{q[dj].f[1], q[dj].fw[1]};
      }
    }, i, P, slope);
  }

 private:
  // The L-dependent quantities at one L: s_max / R, the gap stretch e, the
  // output scale and their L-derivatives (dx_dL: of the cell position).
  struct Curve {
    double smax, dsmax, e, de, scale, dx_dL;
    bool clamped = false;
  };

  // The gap part of a pressure evaluation: the scaled gap coordinate yw
  // (scaled_gap_coordinate) and its L-derivative, yw^2 = k^2 A / B with
  // A = e (smax - s), B = s + e smax, so
  //   d(yw)/dL = k^2 s (e' (smax - s) + e (1 + e) smax') / (2 yw B^2);
  // gather(point, g, gx) gives one ratio node's (value, w-slope) pairs at gap
  // nodes j, j + 1 (g) and their L-derivatives (gx) from its cell (i, j).
  template <class Gather>
  bool at_gap(const Curve& k, Gather gather, int i, double* P, double* slope) const {
    if (!(s_R_ < k.smax)) return false;
    constexpr double scale2 = (kGapNodes - 1) * (kGapNodes - 1);
    const double B = s_R_ + k.e * k.smax;
    const double yw = std::sqrt(std::max(0.0, scale2 * k.e * (k.smax - s_R_) / B));
    const int j = std::min(static_cast<int>(yw), kGapNodes - 2);
    Pair g[2], gx[2];
    gather(n0_->suction.cell(i, j), g, gx);
    if (t_ > 0.0) {  // blend the second ratio node in
      Pair h[2], hx[2];
      gather(n1_->suction.cell(i, j), h, hx);
      const double t0 = 1.0 - t_;
      for (int dj = 0; dj < 2; ++dj) {
        g[dj] = t0 * g[dj] + t_ * h[dj];
        gx[dj] = t0 * gx[dj] + t_ * hx[dj];
      }
    }
    const double tw = yw - j;
    *P = k.scale * Basis(tw).interpolate(g[0], g[1]);
    if (slope) {
      const double F_x = Basis(tw).interpolate(gx[0], gx[1]);
      const double F_w = BasisSlope(tw).interpolate(g[0], g[1]);
      const double dyw =
          yw > 0.0 ? scale2 * s_R_ * (k.de * (k.smax - s_R_) + k.e * (1.0 + k.e) * k.dsmax) /
                         (2.0 * yw * B * B)
                   : 0.0;
      double d = k.scale * (F_x * k.dx_dL + F_w * dyw);
      if (k.clamped) d -= 0.5 * *P;  // u ~ V^(-1/2) outside the range
      *slope = d;
    }
    return true;
  }

  struct Cell {
    int i;
    double x, extra;
  };
  // Volume cell of L, as in locate().
  Cell cell(double L) const {
    const double pos = (L - n0_->log_v0) * n0_->inv_dlog_v;
    Cell c;
    c.i = std::clamp(static_cast<int>(pos), 0, nv_ - 2);
    c.x = std::min(std::max(pos - c.i, 0.0), 1.0);
    c.extra = (pos - (c.i + c.x)) * n0_->dlog_v;
    return c;
  }

  const Node* n0_;
  const Node* n1_;
  double t_, R_, s_R_, scale_;
  int nv_;
};

LaplaceTable::GapSlice LaplaceTable::slice(const BridgeParams& p, double separation) const {
  Lookup q;
  locate_ratio(p, &q);
  return GapSlice(q.n0, q.n1, q.t, q.R, q.inv_R, p.gamma, separation > 0.0 ? separation : 0.0);
}

namespace {

// The cell Newton's last step in L (volume()): after a step below it the
// error is ~1e-16.
constexpr double kLastStep = 1e-8;

// The longest step in L an estimate (VolumeScan::estimate) takes.
constexpr double kEstimateStep = 0.05;

// How far outside the kept range of P over the rows above the root cell a
// target must lie for that cell to bracket it (VolumeScan).
double kept_range_margin(const LaplaceTable::VolumeScan& scan) {
  return 1e-12 * std::max(std::fabs(scan.p_min), std::fabs(scan.p_max));
}

// What volume() returns when a valid scan's kept cell brackets the target
// and the Newton step from its kept point is as short as the Newton's last
// step: the same numbers, without resolving the radius ratio and the gap
// (M1's later passes). 0 where that is not the case.
double kept_root(const LaplaceTable::VolumeScan& scan, double pressure, double* dvolume_dpressure) {
  if (!scan.valid) return 0.0;
  const double margin = kept_range_margin(scan);
  if (!(pressure < scan.p_min - margin || pressure > scan.p_max + margin)) return 0.0;  // (and NaN)
  const double f_upper = scan.p_upper - pressure, f_lower = scan.p_lower - pressure;
  if (f_upper == 0.0 || f_lower == 0.0 || (f_lower < 0.0) == (f_upper < 0.0)) return 0.0;
  const double step = (pressure - scan.point_P) / scan.point_slope;
  const double next = scan.point_L + step;
  if (!(std::fabs(step) < kLastStep && next >= scan.L_lower && next <= scan.L_upper)) return 0.0;
  const double V = std::exp(next) * scan.R * scan.R * scan.R;
  if (dvolume_dpressure) *dvolume_dpressure = V / scan.point_slope;
  return V;
}

// The rising branch (doc/capillary_young_laplace.md, "M1's passes"): up to
// kSingleTurnAngle, P(L) at a fixed gap turns at most once, and only at a
// minimum (PressureAtAFixedGapTurnsAtMostOnce). So where P rises at a root,
// it rises from there to the top of the range: that root is the largest one,
// the one the scan from the top finds. A Newton that converges to a root
// where dP/dL > 0, inside the range and where the bridge exists, needs no
// grid rows.
bool on_rising_branch(double L, double slope, double floor, double L_bottom, double L_top,
                      double next) {
  return slope > 0.0 && next >= L_bottom && next <= L_top && next >= floor &&
         std::fabs(next - L) < kLastStep;
}

// The volume at L from a point (L_ref, V_ref) of the same bridge and gap,
// exactly: V_ref exp(L - L_ref) for a step below the Newton's last (where
// 1 + d + d^2 / 2 is exp(d) to round-off), else exp(L) R^3. V_ref = 0: no
// such point. (The rising branch keeps its points' volumes, so that its
// last steps and M1's later passes need no exp.)
inline double volume_from(double L_ref, double V_ref, double L, double R) {
  const double d = L - L_ref;
  if (V_ref > 0.0 && std::fabs(d) < kLastStep) return V_ref * (1.0 + d * (1.0 + 0.5 * d));
  return std::exp(L) * R * R * R;
}

// The same for an estimate (VolumeScan::estimate), whose own error is of the
// order of the square of its step: exp's Taylor polynomial to the fourth
// order (its rest, d^5 / 120, is below that error) up to |d| = 0.1.
inline double estimated_volume_from(double L_ref, double V_ref, double L, double R) {
  const double d = L - L_ref;
  if (V_ref > 0.0 && std::fabs(d) <= 0.1)
    return V_ref * (1.0 + d * (1.0 + d * (0.5 + d * (1.0 / 6.0 + d * (1.0 / 24.0)))));
  return std::exp(L) * R * R * R;
}

// kept_root() on the rising branch: the Newton step from the kept point is
// the last one and lands where that point's root is the largest. R: the
// bridge's radius (the scan's, or the slice's once resolved).
double rising_kept_root(const LaplaceTable::VolumeScan& scan, double pressure, double L_bottom,
                        double L_top, double R, double* dvolume_dpressure) {
  if (!scan.has_point || !(scan.point_slope > 0.0)) return 0.0;
  const double next = scan.point_L + (pressure - scan.point_P) / scan.point_slope;
  if (!on_rising_branch(scan.point_L, scan.point_slope, scan.point_floor, L_bottom, L_top, next))
    return 0.0;  // (and NaN)
  const double V = volume_from(scan.point_L, scan.point_V, next, R);
  if (dvolume_dpressure) *dvolume_dpressure = V / scan.point_slope;
  return V;
}

// Keeps an evaluated point of the rising branch in `scan`, with its volume.
void keep_point(LaplaceTable::VolumeScan* scan, double L, double V, double P, double slope,
                double floor, double R) {
  scan->has_point = true;
  scan->point_L = L;
  scan->point_V = V;
  scan->point_P = P;
  scan->point_slope = slope;
  scan->point_floor = floor;
  scan->R = R;
}

}  // namespace

// Newton on the rising branch from L (on_rising_branch): the root's volume,
// or 0 where it does not get there within a few evaluations (the scan then
// decides). Every evaluation is kept in `scan` as its point.
double LaplaceTable::rising_root(const GapSlice& g, double pressure, double L, double L_ref,
                                 double V_ref, VolumeScan* scan, double* dvolume_dpressure) const {
  constexpr int kRisingEvaluations = 6;
  const double L_bottom = std::log(kMinVolume), L_top = std::log(kMaxVolume);
  double lo = L_bottom, hi = L_top;  // the root lies above lo and below hi
  for (int it = 0; it < kRisingEvaluations && L >= lo && L <= hi; ++it) {
    double P = 0.0, slope = 0.0, floor = L;
    if (!g.pressure(L, &P, &slope, &floor) || !(slope > 0.0)) return 0.0;
    const double V_L = volume_from(L_ref, V_ref, L, g.R());
    keep_point(scan, L, V_L, P, slope, floor, g.R());
    const double f = P - pressure;
    if (f < 0.0) lo = L; else hi = L;  // (rising: the root lies above where f < 0)
    const double next = L - f / slope;
    if (on_rising_branch(L, slope, floor, L_bottom, L_top, next)) {
      const double V = volume_from(L, V_L, next, g.R());
      if (dvolume_dpressure) *dvolume_dpressure = V / slope;
      return V;
    }
    L_ref = L;
    V_ref = V_L;
    L = next;
  }
  return 0.0;
}

// VolumeScan::estimate on the rising branch: one evaluation at L and the
// end of its Newton step (0 where P does not rise there: the exact call
// then decides).
double LaplaceTable::rising_estimate(const GapSlice& g, double pressure, double L, double L_ref,
                                     double V_ref, VolumeScan* scan,
                                     double* dvolume_dpressure) const {
  double P = 0.0, slope = 0.0, floor = L;
  if (!g.pressure(L, &P, &slope, &floor) || !(slope > 0.0)) return 0.0;
  // With a kept point (at this gap), the curvature from the two slopes
  // takes the step to second order: its error falls from the square of the
  // step to about that times the distance between the points.
  const double h = (pressure - P) / slope;
  // A long step may cross P's minimum (where, below it, no bridge holds
  // this suction: the bridge ruptures): the exact call decides.
  if (!(std::fabs(h) <= kEstimateStep)) return 0.0;
  double curvature = 0.0;  // d2P/dL2 / (dP/dL)
  if (scan->has_point && scan->point_L != L)
    curvature = (slope - scan->point_slope) / ((L - scan->point_L) * slope);
  const double next = L + h - 0.5 * curvature * h * h;
  // (the point's own volume only where it is exact: at the reference)
  keep_point(scan, L, L == L_ref ? V_ref : 0.0, P, slope, floor, g.R());
  // (below the floor the bridge may not exist at this pressure: the exact
  // call decides, as it does outside the range)
  if (!(next >= std::log(kMinVolume) && next <= std::log(kMaxVolume) && next >= floor)) return 0.0;
  const double V = estimated_volume_from(L_ref, V_ref, next, g.R());
  if (dvolume_dpressure) *dvolume_dpressure = V / slope;
  return V;
}

double LaplaceTable::volume(const BridgeParams& p, double pressure, double separation,
                            double* dvolume_dpressure) const {
  return volume(p, pressure, separation, dvolume_dpressure, nullptr);
}

double LaplaceTable::volume(const BridgeParams& p, double pressure, double separation,
                            double* dvolume_dpressure, VolumeScan* scan) const {
  // In L = ln(V / R^3) over the validity range [ln kMinVolume, ln kMaxVolume]
  // at fixed gap s: the largest L with P(L) = pressure. The lower end is the
  // smallest volume that still exists at gap s (s_max(L) = s) if that lies
  // above ln kMinVolume. Scan the volume grid rows from the top down for the
  // first sign change of f = P(L) - pressure (or a turn of P inside a cell
  // that crosses the target), then solve in that cell by Newton on the
  // interpolant with its analytic derivative, kept inside the bracket.
  const double L_bottom = std::log(kMinVolume), L_top = std::log(kMaxVolume);
  if (scan && scan->has_point) {
    const double V = single_turn_
                         ? rising_kept_root(*scan, pressure, L_bottom, L_top, scan->R, dvolume_dpressure)
                         : kept_root(*scan, pressure, dvolume_dpressure);
    if (V > 0.0) return V;
  }
  if (dvolume_dpressure) *dvolume_dpressure = 0.0;
  if (!std::isfinite(pressure)) return 0.0;
  // (resolved once per scan: the radii and the gap do not change)
  const GapSlice g = scan && scan->slice.n0 ? GapSlice(scan->slice) : slice(p, separation);
  if (scan && !scan->slice.n0) scan->slice = g.kept();
  if (!g.valid()) return 0.0;
  if (single_turn_ && scan) {  // the rising branch from the kept point or the hint
    double start = HUGE_VAL, L_ref = 0.0, V_ref = 0.0;  // (the start's reference volume)
    if (scan->has_point && scan->point_slope > 0.0) {
      // (the shortcut above, with the slice's radius: a scan without its own)
      const double V = rising_kept_root(*scan, pressure, L_bottom, L_top, g.R(), dvolume_dpressure);
      if (V > 0.0) return V;
      start = scan->point_L + (pressure - scan->point_P) / scan->point_slope;
      L_ref = scan->point_L;
      V_ref = scan->point_V;
    } else if (!scan->has_point && scan->hint_volume > 0.0) {
      const double R = g.R();
      start = L_ref = std::log(scan->hint_volume / (R * R * R));
      V_ref = scan->hint_volume;
    }
    if (start >= L_bottom && start <= L_top) {
      const double V =
          scan->estimate ? rising_estimate(g, pressure, start, L_ref, V_ref, scan, dvolume_dpressure)
                         : rising_root(g, pressure, start, L_ref, V_ref, scan, dvolume_dpressure);
      if (V > 0.0) return V;
    }
  }
  return scanned_volume(g, pressure, dvolume_dpressure, scan);
}

// volume() by the scan of the grid rows from the top down (see there): above
// kSingleTurnAngle, and wherever the rising branch hands over.
double LaplaceTable::scanned_volume(const GapSlice& g, double pressure, double* dvolume_dpressure,
                                    VolumeScan* scan) const {
  const double L_bottom = std::log(kMinVolume), L_top = std::log(kMaxVolume);
  constexpr int kBottomRow = kVolumeMargin, kTopRow = kVolumeMargin + kVolumeNodes - 1;
  // f and dP/dL at L, or at grid row `row` (>= 0) whose L it is; P itself
  // in *P_at if given.
  auto excess = [&](double L, int row, double* f, double* slope, double* P_at) {
    double P = 0.0;
    if (!(row >= 0 ? g.row_pressure(row, &P, slope) : g.pressure(L, &P, slope))) return false;
    *f = P - pressure;
    if (P_at) *P_at = P;
    return true;
  };
  auto result = [&](double L, double dPdL) {
    const double R = g.R(), V = std::exp(L) * R * R * R;
    if (dvolume_dpressure) *dvolume_dpressure = dPdL != 0.0 ? V / dPdL : 0.0;
    return V;
  };
  const bool rows_cover_top = kTopRow < g.rows();  // (else the top is an extrapolation)
  const int first_row = std::min(kTopRow, g.rows()) - 1;  // the scan's first row below the top
  double hi = L_top, f_hi = 0.0, d_hi = 0.0;
  int start = first_row;
  // What the scan learns for `scan` (VolumeScan): P over the rows passed, a turn there.
  bool record = scan != nullptr, turn_above = false;
  double p_min = 0.0, p_max = 0.0;
  auto passed = [&](double f) {  // a row the scan went past (its f; P = f + target)
    const double P = f + pressure;
    p_min = std::min(p_min, P);
    p_max = std::max(p_max, P);
  };
  const double margin = scan && scan->valid ? kept_range_margin(*scan) : 0.0;
  // P and dP/dL of the row just evaluated, of the one above it, and of the
  // root cell's lower row: what the scan keeps (VolumeScan)
  double row_P = 0.0, row_slope = 0.0, upper_P = 0.0, upper_slope = 0.0;
  double lower_P = 0.0, lower_slope = 0.0;
  // The scan's first lower row, if already known (f, dP/dL, P there).
  double hint_L = HUGE_VAL;  // (VolumeScan::hint_volume's L, if tried)
  bool start_known = false;
  double start_f = 0.0, start_d = 0.0, start_P = 0.0;
  if (scan && scan->valid && (pressure < scan->p_min - margin || pressure > scan->p_max + margin)) {
    // Every row above scan->row lies on one side of this target and no cell
    // there turns: the scan from the top would pass them all. Start at it.
    start = scan->row - 1;
    hi = g.row_L(scan->row);
    f_hi = scan->p_upper - pressure;  // (the row's P and slope, kept: the same bits)
    d_hi = scan->slope_upper;
    if (f_hi == 0.0) return result(hi, d_hi);
    start_known = true;  // (the kept root cell's lower row)
    start_f = scan->p_lower - pressure;
    start_d = scan->slope_lower;
    start_P = scan->p_lower;
    record = false;  // (what the scan knows stays valid)
  } else {
    if (scan) scan->valid = false;
    if (!excess(L_top, rows_cover_top ? kTopRow : -1, &f_hi, &d_hi, nullptr))
      return 0.0;  // no bridge at this gap in the range
    if (f_hi == 0.0) return result(L_top, d_hi);
    p_min = p_max = f_hi + pressure;
    // A hint (VolumeScan::hint_volume, near the root): where P(L) at a fixed gap
    // turns at most once (single_turn_), a cell whose upper row lies on the
    // top's side of the target and whose lower row does not holds the first
    // sign change from the top, and the rows above it lie between P(top) and
    // P(upper row) without a turn: what the scan from the top would find.
    // Else the scan runs as without the hint.
    if (scan && scan->hint_volume > 0.0 && single_turn_) {
      const double R = g.R();
      hint_L = std::log(scan->hint_volume / (R * R * R));
      const int i = g.row_below(hint_L);
      double fu = 0.0, du = 0.0, Pu = 0.0, fl = 0.0, dl = 0.0, Pl = 0.0;
      if (i >= kBottomRow && i + 1 <= first_row && excess(g.row_L(i + 1), i + 1, &fu, &du, &Pu) &&
          fu != 0.0 && (fu < 0.0) == (f_hi < 0.0) && excess(g.row_L(i), i, &fl, &dl, &Pl) &&
          (fl < 0.0) != (f_hi < 0.0)) {
        p_min = std::min(p_min, Pu);
        p_max = std::max(p_max, Pu);
        start = i;
        hi = g.row_L(i + 1);
        f_hi = fu;
        d_hi = du;
        upper_P = Pu;
        upper_slope = du;
        start_known = true;
        start_f = fl;
        start_d = dl;
        start_P = Pl;
      }
    }
  }
  // Smallest L with s_max(L) > s in (a, b), s_max(a) <= s < s_max(b): Newton
  // on the monotone s_max(L), bracketed.
  auto rupture_volume = [&](double a, double b) {
    const double s_R = g.s_R();
    double L = 0.5 * (a + b);
    for (int it = 0; it < 100 && b - a > 4e-16 * std::fabs(b); ++it) {
      double slope = 0.0;
      const double h = g.smax(L, &slope) - s_R;
      if (h > 0.0) b = L; else a = L;
      double next = slope > 0.0 ? L - h / slope : 0.5 * (a + b);
      if (!(next > a && next < b)) next = 0.5 * (a + b);
      if (next == L) break;
      L = next;
    }
    return b;
  };
  double lo = 0.0, f_lo = 0.0, d_lo = 0.0;
  bool bracketed = false;
  int bracket_row = -1;  // the lower row of the root cell, if a regular row
  for (int i = start; i >= kBottomRow - 1 && !bracketed; --i) {
    // Lower end of this step: row i, or the bottom of the range, or where
    // the bridge ruptures at gap s.
    bool last = i < kBottomRow;
    double L = last ? L_bottom : g.row_L(i);
    if (!last && L >= hi) continue;
    bool exists = true;
    if (start_known && i == start && !last) {
      f_lo = start_f;
      d_lo = start_d;
      row_P = start_P;
    } else {
      exists = excess(L, last ? -1 : i, &f_lo, &d_lo, &row_P);
    }
    row_slope = d_lo;
    if (!exists) {  // ruptured at L: the end lies above
      L = rupture_volume(L, hi);
      last = true;
      if (!excess(L, -1, &f_lo, &d_lo, nullptr)) return 0.0;  // (s_max(L) > s: cannot happen)
    }
    if (f_lo == 0.0) return result(L, d_lo);
    if ((f_lo < 0.0) != (f_hi < 0.0)) {
      lo = L;
      bracketed = true;
      if (!last) bracket_row = i;
      lower_P = row_P;
      lower_slope = row_slope;
      break;
    }
    // Same sign at both ends, but P(L) turns inside the cell (the slopes
    // differ in sign): two roots may lie inside, near the extremum (e.g. a
    // target suction just below the largest one at this gap). Find where
    // dP/dL = 0 (Illinois regula falsi on the slope) and bracket the upper
    // root between there and the cell's top if P there crosses the target.
    if ((d_lo < 0.0) != (d_hi < 0.0) && d_lo != 0.0 && d_hi != 0.0) {
      double a = L, b = hi, da = d_lo, db = d_hi, f_m = f_lo, d_m = 0.0, m = L;
      int side = 0;
      for (int it = 0; it < 60 && b - a > 1e-13 * std::fabs(b); ++it) {
        m = (a * db - b * da) / (db - da);
        if (!(m > a && m < b)) m = 0.5 * (a + b);
        if (!excess(m, -1, &f_m, &d_m, nullptr)) return 0.0;  // (cannot happen above L)
        if ((f_m < 0.0) != (f_hi < 0.0)) break;  // crossed: bracket found
        if (d_m == 0.0) break;
        if ((d_m < 0.0) == (da < 0.0)) {
          a = m;
          da = d_m;
          if (side == -1) db *= 0.5;
          side = -1;
        } else {
          b = m;
          db = d_m;
          if (side == 1) da *= 0.5;
          side = 1;
        }
      }
      if (f_m == 0.0) return result(m, d_m);
      if ((f_m < 0.0) != (f_hi < 0.0)) {
        lo = m;
        f_lo = f_m;
        d_lo = d_m;
        bracketed = true;
        if (!last) bracket_row = i;
        lower_P = row_P;  // (the row's own, not m's)
        lower_slope = row_slope;
        break;
      }
      turn_above = true;  // a turn the next target may cross: no shortcut past it
    }
    if (last) break;
    hi = L;
    f_hi = f_lo;
    d_hi = d_lo;
    upper_P = row_P;
    upper_slope = row_slope;
    passed(f_hi);
  }
  if (!bracketed) return 0.0;
  // Keep what the next target can use: the root cell's upper row (below the
  // scan's first row, or there is nothing to skip) and P over the rows above.
  if (record && !turn_above && bracket_row >= 0 && bracket_row + 1 < first_row) {
    scan->valid = true;
    scan->row = bracket_row + 1;
    scan->p_min = p_min;
    scan->p_max = p_max;
    scan->p_upper = upper_P;  // (row bracket_row + 1 was the loop's last row above)
    scan->slope_upper = upper_slope;
    scan->p_lower = lower_P;
    scan->slope_lower = lower_slope;
    scan->L_lower = g.row_L(bracket_row);
    scan->L_upper = g.row_L(bracket_row + 1);
    scan->R = g.R();
  }
  return cell_root(g, pressure, lo, f_lo, hi, f_hi, hint_L, scan, dvolume_dpressure);
}

// scanned_volume()'s last step: the root in [lo, hi] (f(lo), f(hi) of
// opposite signs), hint_L the hint's L if it was tried (else HUGE_VAL).
double LaplaceTable::cell_root(const GapSlice& g, double pressure, double lo, double f_lo,
                               double hi, double f_hi, double hint_L, VolumeScan* scan,
                               double* dvolume_dpressure) const {
  auto excess = [&](double L, double* f, double* slope, double* P_at) {
    double P = 0.0;
    if (!g.pressure(L, &P, slope)) return false;
    *f = P - pressure;
    *P_at = P;
    return true;
  };
  auto result = [&](double L, double dPdL) {
    const double R = g.R(), V = std::exp(L) * R * R * R;
    if (dvolume_dpressure) *dvolume_dpressure = dPdL != 0.0 ? V / dPdL : 0.0;
    return V;
  };
  // Root in [lo, hi] (f(lo), f(hi) of opposite signs): Newton from the
  // secant point, safeguarded by bisection; once a step is below 1e-8 in
  // ln V it is the last (quadratic convergence: the error after it is ~1e-16).
  // A kept point of an earlier call (VolumeScan): its Newton step to this
  // target, if it lands in the bracket, is the start, or the result if it is
  // as short as the loop's last step (kept_root() takes that case first).
  const bool lo_negative = f_lo < 0.0;
  double L = (lo * f_hi - hi * f_lo) / (f_hi - f_lo), f = 0.0, d = 0.0;
  if (!(L > lo && L < hi)) L = 0.5 * (lo + hi);
  if (scan && scan->has_point) {
    const double step = (pressure - scan->point_P) / scan->point_slope;
    const double next = scan->point_L + step;
    if (next >= lo && next <= hi) {
      if (std::fabs(step) < kLastStep) return result(next, scan->point_slope);
      if (next > lo && next < hi) L = next;
    }
  } else if (hint_L > lo && hint_L < hi) {
    L = hint_L;  // (the hint, if it lies in the bracket)
  }
  for (int it = 0; it < 100; ++it) {
    double P_at = 0.0;
    if (!excess(L, &f, &d, &P_at)) return 0.0;  // (cannot happen above L_min)
    if (scan && d != 0.0) {
      scan->has_point = true;
      scan->point_L = L;
      scan->point_P = P_at;
      scan->point_slope = d;
      scan->point_floor = L;  // (not known here: rising_kept_root steps down from it only by a new evaluation)
      scan->point_V = 0.0;    // (nor its volume: the rising branch takes exp(L) R^3)
      scan->R = g.R();
    }
    if (f == 0.0) break;
    if ((f < 0.0) == lo_negative) lo = L; else hi = L;
    const double step = d != 0.0 ? f / d : 0.0;
    double next = L - step;
    if (d != 0.0 && std::fabs(step) < kLastStep && next >= lo && next <= hi) {
      L = next;
      break;
    }
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (next == L || hi - lo <= 4e-16 * std::fabs(hi)) break;
    L = next;
  }
  return result(L, d);
}

}  // namespace capillary
