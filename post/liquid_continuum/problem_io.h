// Builds the continuum problems from the CSV written by post/bin_liquid.py:
// one row per bin per window with columns window, step_mean, x (or r), z, the
// liquid column (default bridge_volume_mean) and the rate column (default
// gamma_dot); n_snapshots, step_from and n_grains are used when present. Bin
// centres must lie on a uniform grid.
//
// One problem per target window (--targets one: the target window; all: every
// window after the initial one), all with the same grid, active cells and
// initial state. The rate field of a target is the mean of the windows from
// the initial to the target window, each weighted by the sheared time it
// stands for (doc/post_processing.md, "Rate average"): its number of
// snapshots, less one for the run's first snapshot, written at the first
// shear step with the grains still at rest (--rest-snapshot yes).
#ifndef LIQUID_CONTINUUM_PROBLEM_IO_H
#define LIQUID_CONTINUUM_PROBLEM_IO_H

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "csv_table.h"
#include "fv_model.h"

namespace continuum {

struct LoadOptions {
  std::string input;
  std::string geometry = "auto";  // auto | linear | circular
  std::string q_column = "bridge_volume_mean";
  std::string rate_column = "gamma_dot";
  std::string initial_window = "first";
  std::string initial_state = "measured";  // measured (the window's Q) | uniform (its mean)
  std::string rate_window = "mean";  // mean | piecewise | N
  std::string target_window = "last";
  std::string targets = "one";       // one (target_window) | all (every window after the initial)
  std::string target_file;
  bool want_target = false;
  double duration = std::numeric_limits<double>::quiet_NaN();
  std::string duration_column;
  double time_per_step = std::numeric_limits<double>::quiet_NaN();
  bool rest_snapshot = true;          // the run's first snapshot carries no sheared time
  std::string active = "every-window";  // every-window | span (Q0 and a rate in some window)
  double z_min = 0.625e-3;
  double z_max = std::numeric_limits<double>::infinity();
  double residual_z_min = -std::numeric_limits<double>::infinity();
  double residual_z_max = std::numeric_limits<double>::infinity();
};

struct LoadedProblem {
  std::vector<Problem> problems;  // one per target window
  std::vector<int> target_windows;
  std::string a_name;  // "x" or "r"
  int initial_window = 0;
  std::vector<int> windows;          // every window of the table
  std::vector<double> rate_weights;  // per entry of `windows`
  int cells_in_range = 0;            // cells in the z range
  int dropped_cells = 0;             // of those, cells left out (no data in some window)
  int dropped_rows = 0;              // z rows of the range left out entirely
  // Convenience for a single target.
  const Problem& problem() const { return problems.back(); }
  int target_window() const { return target_windows.back(); }
};

namespace detail {

inline std::vector<double> unique_sorted(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  std::sort(v.begin(), v.end());
  if (v.empty()) return v;
  const double tol = 1e-9 * std::max(std::fabs(v.back() - v.front()), std::fabs(v.back()) + 1e-300);
  std::vector<double> out{v.front()};
  for (double x : v)
    if (x - out.back() > tol) out.push_back(x);
  return out;
}

// Uniform axis from the distinct centres; spacing from the centres or, for a
// single centre, from the lo/hi columns.
inline void make_axis(const CsvTable& t, const std::string& name, std::vector<double>& centres,
                      double& spacing) {
  centres = unique_sorted(t.column(name));
  if (centres.empty()) throw InputError(t.path + ": column " + name + " has no finite value");
  if (centres.size() == 1) {
    if (t.has(name + "_lo") && t.has(name + "_hi")) {
      spacing = t.column(name + "_hi")[0] - t.column(name + "_lo")[0];
    } else {
      throw InputError(t.path + ": a single " + name + " value and no " + name + "_lo/_hi columns");
    }
    return;
  }
  spacing = (centres.back() - centres.front()) / static_cast<double>(centres.size() - 1);
  for (std::size_t k = 1; k < centres.size(); ++k)
    if (std::fabs(centres[k] - centres[k - 1] - spacing) > 1e-6 * spacing)
      throw InputError(t.path + ": the " + name + " bin centres are not uniformly spaced (or a row of bins is missing)");
}

inline int locate(double v, const std::vector<double>& c, double d) {
  const double k = (v - c.front()) / d;
  const long r = std::lround(k);
  if (std::fabs(k - static_cast<double>(r)) > 1e-4 || r < 0 || r >= static_cast<long>(c.size())) return -1;
  return static_cast<int>(r);
}

inline std::vector<int> window_ids(const CsvTable& t) {
  std::vector<int> ids;
  for (double w : t.column("window")) ids.push_back(static_cast<int>(std::lround(w)));
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

inline int resolve_window(const CsvTable& t, const std::string& spec) {
  const auto ids = window_ids(t);
  if (ids.empty()) throw InputError(t.path + ": no rows");
  if (spec == "first") return ids.front();
  if (spec == "last") return ids.back();
  char* end = nullptr;
  const long w = std::strtol(spec.c_str(), &end, 10);
  if (end == spec.c_str() || *end != '\0') throw InputError("window '" + spec + "': expected first, last or a number");
  if (w < 0) {
    if (-w > static_cast<long>(ids.size())) throw InputError(t.path + ": no window " + spec);
    return ids[ids.size() + w];
  }
  if (std::find(ids.begin(), ids.end(), static_cast<int>(w)) == ids.end())
    throw InputError(t.path + ": no window " + spec);
  return static_cast<int>(w);
}

// Per-cell values of one column in one window (NaN where no row).
inline std::vector<double> field(const CsvTable& t, const Grid& g, const std::string& a_name, int window,
                                 const std::string& column) {
  const auto& win = t.column("window");
  const auto& a = t.column(a_name);
  const auto& z = t.column("z");
  const auto& v = t.column(column);
  std::vector<double> out(g.cells(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    if (std::lround(win[r]) != window) continue;
    const int i = locate(a[r], g.a, g.da), j = locate(z[r], g.z, g.dz);
    if (i < 0 || j < 0) throw InputError(t.path + ": row " + std::to_string(r + 2) + " is not on the bin grid");
    out[g.index(i, j)] = v[r];
  }
  return out;
}

inline double window_value(const CsvTable& t, int window, const std::string& column) {
  const auto& win = t.column("window");
  const auto& v = t.column(column);
  for (std::size_t r = 0; r < t.rows(); ++r)
    if (std::lround(win[r]) == window) return v[r];
  throw InputError(t.path + ": no window " + std::to_string(window));
}

// Cell-wise weighted mean of fields over the entries with weight > 0 and a
// finite value (NaN where there is none).
inline std::vector<double> weighted_mean(const std::vector<std::vector<double>>& fields,
                                         const std::vector<double>& weights) {
  std::vector<double> out(fields.front().size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t c = 0; c < out.size(); ++c) {
    double s = 0.0, n = 0.0;
    for (std::size_t k = 0; k < fields.size(); ++k)
      if (weights[k] > 0.0 && std::isfinite(fields[k][c])) {
        s += weights[k] * fields[k][c];
        n += weights[k];
      }
    if (n > 0.0) out[c] = s / n;
  }
  return out;
}

// Sheared time each window stands for, in snapshots: n_snapshots (1 without
// that column), less one for the window holding the run's first snapshot
// (step_from equal to the smallest step_from) when rest_snapshot is set and
// the table has step_from. Windows thus weigh in proportion to the time they
// cover when the snapshots are equally spaced.
inline std::vector<double> rate_weights(const CsvTable& t, const std::vector<int>& ids, bool rest_snapshot) {
  std::vector<double> w(ids.size(), 1.0);
  if (t.has("n_snapshots"))
    for (std::size_t k = 0; k < ids.size(); ++k) w[k] = window_value(t, ids[k], "n_snapshots");
  if (rest_snapshot && t.has("step_from")) {
    double first = std::numeric_limits<double>::infinity();
    for (int id : ids) first = std::min(first, window_value(t, id, "step_from"));
    for (std::size_t k = 0; k < ids.size(); ++k)
      if (window_value(t, ids[k], "step_from") == first) w[k] = std::max(w[k] - 1.0, 0.0);
  }
  return w;
}

// The uniform start: every active cell holds the initial window's mean Q
// over the active cells (weighted by cell volume), so the integral is the
// measured one.
inline void uniform_initial_state(const Grid& grid, Problem& p) {
  double sum = 0.0, volume = 0.0;
  for (int c = 0; c < grid.cells(); ++c)
    if (p.active[c]) {
      const double v = grid.volume(c / grid.nz());
      sum += p.q0[c] * v;
      volume += v;
    }
  if (!(volume > 0.0)) return;
  for (int c = 0; c < grid.cells(); ++c)
    if (p.active[c]) p.q0[c] = sum / volume;
}

}  // namespace detail

inline LoadedProblem load_problem(const LoadOptions& o) {
  using namespace detail;
  const CsvTable t = read_csv(o.input);
  LoadedProblem lp;
  if (o.geometry == "auto") {
    if (t.has("x")) lp.a_name = "x";
    else if (t.has("r")) lp.a_name = "r";
    else throw InputError(o.input + ": neither an x nor an r column (not a bin_liquid.py CSV?)");
  } else if (o.geometry == "linear" || o.geometry == "circular") {
    lp.a_name = o.geometry == "linear" ? "x" : "r";
  } else {
    throw InputError("--geometry " + o.geometry + ": expected auto, linear or circular");
  }
  if (o.active != "every-window" && o.active != "span")
    throw InputError("--active " + o.active + ": expected every-window or span");
  Problem base;
  base.grid.geometry = lp.a_name == "x" ? Geometry::Linear : Geometry::Circular;
  make_axis(t, lp.a_name, base.grid.a, base.grid.da);
  make_axis(t, "z", base.grid.z, base.grid.dz);
  t.column("window");
  t.column(o.q_column);
  t.column(o.rate_column);
  const Grid& grid = base.grid;

  lp.windows = window_ids(t);
  lp.rate_weights = rate_weights(t, lp.windows, o.rest_snapshot);
  lp.initial_window = resolve_window(t, o.initial_window);
  base.q0 = field(t, grid, lp.a_name, lp.initial_window, o.q_column);

  if (o.targets == "one") {
    lp.target_windows = {resolve_window(t, o.target_window)};
  } else if (o.targets == "all") {
    for (int w : lp.windows)
      if (w > lp.initial_window) lp.target_windows.push_back(w);
    if (lp.target_windows.empty()) throw InputError(o.input + ": --targets all: no window after the initial one");
  } else {
    throw InputError("--targets " + o.targets + ": expected one or all");
  }
  if (o.targets == "all" && std::isfinite(o.duration))
    throw InputError("--targets all needs --duration-column or --time-per-step (one duration per window), not --duration");

  std::vector<std::vector<double>> rates;  // per entry of lp.windows
  for (int w : lp.windows) rates.push_back(field(t, grid, lp.a_name, w, o.rate_column));
  auto weight_of = [&](int w) {
    return lp.rate_weights[static_cast<std::size_t>(std::find(lp.windows.begin(), lp.windows.end(), w) -
                                                    lp.windows.begin())];
  };
  auto rate_of = [&](int w) -> const std::vector<double>& {
    return rates[static_cast<std::size_t>(std::find(lp.windows.begin(), lp.windows.end(), w) - lp.windows.begin())];
  };

  // Active cells: in the z range, with Q0 and, for every-window, grains and a
  // rate in every window that carries sheared time (span: the rate windows only).
  std::vector<double> n_grains_min(grid.cells(), std::numeric_limits<double>::infinity());
  if (t.has("n_grains"))
    for (int w : lp.windows) {
      const auto f = field(t, grid, lp.a_name, w, "n_grains");
      for (int c = 0; c < grid.cells(); ++c)
        n_grains_min[c] = std::min(n_grains_min[c], std::isfinite(f[c]) ? f[c] : 0.0);
    }
  const int last_target = *std::max_element(lp.target_windows.begin(), lp.target_windows.end());
  base.active.assign(grid.cells(), 0);
  std::vector<int> row_cells(grid.nz(), 0), row_active(grid.nz(), 0);
  for (int i = 0; i < grid.na(); ++i)
    for (int j = 0; j < grid.nz(); ++j) {
      const int c = grid.index(i, j);
      if (!(grid.z[j] > o.z_min && grid.z[j] < o.z_max)) continue;
      ++lp.cells_in_range;
      ++row_cells[j];
      bool ok = std::isfinite(base.q0[c]);
      bool any_rate = false;
      for (std::size_t k = 0; k < lp.windows.size(); ++k) {
        const int w = lp.windows[k];
        const bool in_span = w >= std::min(lp.initial_window, last_target) && w <= std::max(lp.initial_window, last_target);
        if (o.active == "every-window" && lp.rate_weights[k] > 0.0) ok = ok && std::isfinite(rates[k][c]);
        if (in_span && lp.rate_weights[k] > 0.0 && std::isfinite(rates[k][c])) any_rate = true;
      }
      if (o.active == "every-window") ok = ok && n_grains_min[c] > 0.0;
      else ok = ok && any_rate;  // span: a rate in some sheared window (the mean skips the others)
      if (ok) {
        base.active[c] = 1;
        ++row_active[j];
      } else {
        ++lp.dropped_cells;
      }
    }
  for (int j = 0; j < grid.nz(); ++j)
    if (row_cells[j] > 0 && row_active[j] == 0) ++lp.dropped_rows;
  if (o.initial_state == "uniform") detail::uniform_initial_state(grid, base);

  const CsvTable* target_table = &t;
  CsvTable tt;
  if (o.want_target && !o.target_file.empty()) {
    tt = read_csv(o.target_file);
    if (!tt.has(lp.a_name)) throw InputError(o.target_file + ": no " + lp.a_name + " column");
    target_table = &tt;
  }

  for (int wt : lp.target_windows) {
    Problem p = base;
    double duration = o.targets == "one" ? o.duration : std::numeric_limits<double>::quiet_NaN();
    if (!std::isfinite(duration) && !o.duration_column.empty())
      duration = window_value(t, wt, o.duration_column) - window_value(t, lp.initial_window, o.duration_column);
    if (!std::isfinite(duration) && std::isfinite(o.time_per_step))
      duration = (window_value(t, wt, "step_mean") - window_value(t, lp.initial_window, "step_mean")) * o.time_per_step;
    if (!std::isfinite(duration) || duration < 0.0)
      throw InputError("no valid duration for window " + std::to_string(wt) +
                       ": give --duration, --duration-column NAME or --time-per-step DT (target after the initial window)");
    std::vector<int> span;
    for (int w : lp.windows)
      if (w >= std::min(lp.initial_window, wt) && w <= std::max(lp.initial_window, wt)) span.push_back(w);
    if (o.rate_window == "mean") {
      std::vector<std::vector<double>> f;
      std::vector<double> wts;
      for (int w : span) {
        f.push_back(rate_of(w));
        wts.push_back(weight_of(w));
      }
      if (std::all_of(wts.begin(), wts.end(), [](double x) { return x <= 0.0; }))
        throw InputError("window " + std::to_string(wt) + ": no sheared time from the initial window to it (only the state at rest)");
      p.segments.push_back({duration, weighted_mean(f, wts)});
    } else if (o.rate_window == "piecewise") {
      if (span.size() < 2) {
        p.segments.push_back({duration, rate_of(span.front())});
      } else {
        std::vector<double> mids;
        for (int w : span) mids.push_back(window_value(t, w, "step_mean"));
        const double total = mids.back() - mids.front();
        if (!(total > 0)) throw InputError(o.input + ": step_mean does not increase from the initial to the target window");
        for (std::size_t k = 0; k + 1 < span.size(); ++k) {
          // between two windows: their mean rate; a window at rest stands aside
          const auto g = weighted_mean({rate_of(span[k]), rate_of(span[k + 1])},
                                       {weight_of(span[k]) > 0.0 ? 1.0 : 0.0, weight_of(span[k + 1]) > 0.0 ? 1.0 : 0.0});
          p.segments.push_back({duration * (mids[k + 1] - mids[k]) / total, g});
        }
      }
    } else {
      const int w = resolve_window(t, o.rate_window);
      p.segments.push_back({duration, rate_of(w)});
    }
    if (o.want_target) {
      const int w = target_table == &t ? wt : resolve_window(*target_table, o.target_window);
      p.target = field(*target_table, grid, lp.a_name, w, o.q_column);
      for (int i = 0; i < grid.na(); ++i)
        for (int j = 0; j < grid.nz(); ++j)
          if (!(grid.z[j] >= o.residual_z_min && grid.z[j] <= o.residual_z_max))
            p.target[grid.index(i, j)] = std::numeric_limits<double>::quiet_NaN();
    }
    // Zero the unused entries so that nothing undefined reaches the solver.
    for (int c = 0; c < grid.cells(); ++c)
      if (!p.active[c]) {
        p.q0[c] = 0.0;
        for (auto& s : p.segments) s.rate[c] = 0.0;
      } else {
        for (auto& s : p.segments)
          if (!std::isfinite(s.rate[c])) s.rate[c] = 0.0;  // span mode: no rate in an unweighted window
      }
    lp.problems.push_back(std::move(p));
  }
  return lp;
}

}  // namespace continuum

#endif
