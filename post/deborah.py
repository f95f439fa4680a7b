#!/usr/bin/env python3
"""The Deborah number of the film flow, De = |gamma_dot| tau_eq (doc/physics.md section 3,
"Rate dependence: the Deborah number of the film flow"), and its inverse.

  deborah.py de RUN_DIR [options]
      tau_eq of the run's film flow (run.json's mu), |gamma_dot| at the band centre and De;
      the largest stable mu at the run's timestep (from its last bridges dump); the crossover
      De_c the continuum argument expects (with C from the run's summary, if any).
  deborah.py mu --de 0.1,1,10 [RUN_DIR] [options]
      the mu that gives each target De at a reference run's network and band (or the
      options' values), with the dt_frac the fix's stability check then needs
      (--plain: "De mu dt_frac" lines for a shell loop).
  deborah.py paper [options]
      the paper's two cases (water ~5 min, UV glue ~7 h, 600 s per turn) on the De axis.
  deborah.py table RUN_DIR ... --csv rate.csv
      one row per run (De, depletion and band/outside ratios with their errors) for
      figures.py rate; M1 runs (model suction) and M2 runs with mu = 0 are marked as limits.
  deborah.py predict RUN_DIR ... --c-mm2 C --csv prediction.csv
      the continuum equation with the film flow's diffusivity D_f added,
      dQ/dt = Laplacian((C |gamma_dot| + D_f) Q) (doc/physics.md section 3), solved for each
      film-flow run from its own initial state and rate (its post/bins.csv) at the C of the
      M2 (mu = 0) run and D_f from the run's own tau_eq: its band depletion at the last
      window, with no parameter fitted to the run; also the same solve without D_f (what M2's equation
      gives for that run), so that their ratio can be set against the runs' depletion over
      M2's.

Definitions (SI units): tau_eq = 1 / (2 z mu |dP/dV|), z = 2 N_bridges / N_grains the
bridges per grain, |dP/dV| the slope of the Young-Laplace pressure at the mean bridge
volume V0 between two grains of the mean radius at contact (s = 0), by the same central
difference as fix liquid/bridge's stability check (P(1.01 V0) - P(0.99 V0)); pressures from
build/liquid-bridge-calc. |gamma_dot| = V / (sqrt(pi) W) at the centre of an erf band of
width W for the relative wall speed V. De = |gamma_dot| tau_eq.
"""

import argparse
import glob
import json
import math
import os
import subprocess
import sys

import numpy as np

import dumpio
from postutil import HelpFormatter, PostError, read_csv, run_main, write_csv
from runinfo import find_liquid_source, liquid_series, read_run_settings

#: Relative volume step of the central difference (the fix's: 1.01 V and 0.99 V).
REL_STEP = 0.01
#: Deck defaults used when an older run.json lacks the key (split_bottom_linear.in).
DECK_DEFAULTS = {"tension": 0.05, "contact_angle": 0.0, "mu": 0.0, "dt_frac": 0.25}
#: The paper's numbers (Mani et al. 2012): equilibration times [s], circular cell.
PAPER = {"tau_water": 300.0, "tau_glue": 7 * 3600.0, "period": 600.0, "r_slit_mm": 150.0}


def repo_root():
    return os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def default_calculator():
    return os.path.join(repo_root(), "build", "liquid-bridge-calc")


# ------------------------------------------------------------ pressures ---

def laplace_pressures(calc, r1, r2, volume, gap, theta_deg, gamma):
    """Laplace pressures [Pa] of the package's Young-Laplace table, one per bridge, from the
    liquid-bridge-calc program (arrays broadcast)."""
    r1, r2, volume, gap = np.broadcast_arrays(*(np.atleast_1d(np.asarray(a, float)) for a in (r1, r2, volume, gap)))
    lines = ["R1 R2 volume separation theta_deg gamma"]
    lines += ["%.17g %.17g %.17g %.17g %.17g %.17g" % (a, b, v, s, theta_deg, gamma)
              for a, b, v, s in zip(r1, r2, volume, gap)]
    if not (os.path.isfile(calc) and os.access(calc, os.X_OK)):
        raise PostError("%s: no liquid-bridge-calc program (build the package, or give --calc)" % calc)
    p = subprocess.run([calc], input="\n".join(lines) + "\n", capture_output=True, text=True)
    if p.returncode != 0:
        raise PostError("%s failed (exit %d): %s" % (calc, p.returncode, p.stderr.strip()))
    out = [line.split("\t") for line in p.stdout.splitlines() if line.strip()]
    if not out or "pressure_laplace" not in out[0]:
        raise PostError("%s: no pressure_laplace column in its output" % calc)
    k = out[0].index("pressure_laplace")
    values = np.array([float(row[k]) for row in out[1:]])
    if len(values) != len(r1):
        raise PostError("%s: %d rows for %d bridges" % (calc, len(values), len(r1)))
    return values


def pressure_slope(calc, r1, r2, volume, gap, theta_deg, gamma, h=REL_STEP):
    """|dP/dV| [Pa/m^3] by the central difference of fix liquid/bridge's stability check."""
    volume = np.atleast_1d(np.asarray(volume, float))
    both = laplace_pressures(calc, np.concatenate([np.broadcast_to(r1, volume.shape)] * 2),
                             np.concatenate([np.broadcast_to(r2, volume.shape)] * 2),
                             np.concatenate([(1 + h) * volume, (1 - h) * volume]),
                             np.concatenate([np.broadcast_to(gap, volume.shape)] * 2), theta_deg, gamma)
    n = len(volume)
    return np.abs(both[:n] - both[n:]) / (2 * h * volume), 0.5 * (both[:n] + both[n:])


# ------------------------------------------------------------ the formulas ---

def band_rate(speed, width):
    """|gamma_dot| at the centre of an erf band of width W for the relative wall speed V."""
    return speed / (math.sqrt(math.pi) * width)


def tau_eq(mu, z, slope):
    """Equilibration time of the film flow: 1 / (2 z mu |dP/dV|); inf for mu = 0."""
    return math.inf if mu <= 0 else 1.0 / (2.0 * z * mu * slope)


def mu_for(de, rate, z, slope):
    """The mu that gives De = rate tau_eq."""
    return rate / (2.0 * z * slope * de)


def crossover_de(z, radius, c):
    """De at which the film flow's diffusivity (z - 1) R^2 / (3 z tau_eq) equals the shear's
    C |gamma_dot| (doc/physics.md section 3, "Rate dependence"): De_c = (z - 1) R^2 / (3 z C)."""
    return (z - 1.0) * radius ** 2 / (3.0 * z * c)


# ------------------------------------------------------------ a run's numbers ---

def first_dump(run_dir, pattern):
    """The run's dumps matching PATTERN, also gzipped (a committed run, or a view of one:
    post/run_view.py links to the .gz), in the order of their steps."""
    paths = glob.glob(os.path.join(run_dir, pattern)) + glob.glob(os.path.join(run_dir, pattern + ".gz"))
    return sorted(paths, key=dumpio.natural_key)


def network_of_run(run_dir, settings):
    """Grains, mean bridge count and mean bridge volume over the measured shear of a run
    (the fix's file and the first atoms dump)."""
    src = find_liquid_source(run_dir, settings)
    if src is None:
        raise PostError("%s: no liquid.txt (the fix's file); give --bridges-per-grain and --bridge-volume"
                        % run_dir)
    series, _, _ = liquid_series(src, settings.get("fix_id"))
    step0 = settings.get("first_shear_step")
    sel = series["step"] >= step0 if step0 is not None else np.ones(len(series["step"]), bool)
    if not sel.any():
        sel = np.ones(len(series["step"]), bool)
    # the liquid of the first equal bridges (fix: formation_volume = 1/20 of it by default)
    first_count = series["bridges"][0] - series.get("formations", np.zeros(1))[0] + series.get("ruptures", np.zeros(1))[0]
    initial_volume = float(series["bridge_liquid"][0] / first_count) if first_count > 0 else math.nan
    bridges = float(np.mean(series["bridges"][sel]))
    volume = float(np.mean(series["bridge_liquid"][sel] / series["bridges"][sel]))
    atoms = first_dump(run_dir, settings.get("atoms_dump", "atoms.*.dump"))
    if not atoms:
        raise PostError("%s: no atoms dump to count the grains; give --bridges-per-grain" % run_dir)
    snap = next(dumpio.read_atoms([atoms[0]], progress=False))
    grains = len(snap.columns["x"])
    return {"grains": grains, "bridges": bridges, "bridge_volume": volume,
            "bridges_per_grain": 2.0 * bridges / grains, "source": os.path.basename(src),
            "initial_volume": initial_volume}


def band_width_of_run(run_dir, settings):
    """Mean erf width W [m] over the heights the depletion uses (post/band.csv, good fits at
    z >= the depletion's z_min); None without band.csv."""
    w, _, src = band_of_run(run_dir, settings)
    return w, src


def band_of_run(run_dir, settings):
    """Mean erf width W and centre a_c [m] over the heights the depletion uses
    (post/band.csv, good fits at z >= the depletion's z_min); Nones without band.csv."""
    path = os.path.join(run_dir, "post", "band.csv")
    if not os.path.exists(path):
        return None, None, None
    t = read_csv(path)
    z_min = 0.0
    summary = read_summary(run_dir)
    if summary and summary.get("depletion"):
        z_min = summary["depletion"].get("z_min") or 0.0
    ok = (t["ok"] > 0) & (t["z"] >= z_min - 1e-12) & np.isfinite(t["width"])
    if not ok.any():
        return None, None, None
    return (float(np.mean(t["width"][ok])), float(np.mean(t["a_c"][ok])),
            "post/band.csv, mean of %d heights z >= %.1f mm" % (ok.sum(), z_min * 1e3))


def circular_speed(settings, centre):
    """The circular cell's relative speed across the band, Omega r_c (the inner part turns
    once per period, the outer rests), at the band centre r_c, else at the slit."""
    r = centre if centre is not None else settings.get("slit")
    if r is None or not settings.get("period"):
        return None, None
    where = "the band centre r_c = %.2f mm" % (r * 1e3) if centre is not None else "the slit"
    return 2.0 * math.pi * r / float(settings["period"]), "Omega r at %s (period %g s)" % (where, settings["period"])


def read_summary(run_dir):
    path = os.path.join(run_dir, "post", "summary.json")
    if not os.path.exists(path):
        return None
    with open(path) as fh:
        return json.load(fh)


def stiffness_factor(run_dir, settings, calc, slope0, z):
    """S = max over the bridges of (n_i + n_j) |dP/dV| / (2 z |dP/dV|(V0)) in the run's last
    bridges dump (at each bridge's own volume and gap, radii from the atoms dump of the same
    step): the fix's check reads mu dt 2 z |dP/dV|(V0) S < 1, i.e. tau_eq > S dt."""
    bpaths = first_dump(run_dir, settings.get("bridges_dump", "bridges.*.dump"))
    apaths = first_dump(run_dir, settings.get("atoms_dump", "atoms.*.dump"))
    if not bpaths or not apaths:
        return None
    b = None
    for snap in dumpio.read_bridges([bpaths[-1]], required=("id_i", "id_j", "volume", "gap"), progress=False):
        b = snap
    a = None
    for snap in dumpio.read_atoms(apaths, required=("id", "radius"), want=lambda s: s == b.timestep,
                                  progress=False):
        a = snap
    if b is None or a is None:
        return None
    c = b.columns
    live = c["volume"] > 0
    ii, jj, vol, gap = c["id_i"][live], c["id_j"][live], c["volume"][live], c["gap"][live]
    if len(vol) == 0:
        return None
    radius = dict(zip(a.columns["id"].tolist(), a.columns["radius"].tolist()))
    r1 = np.array([radius[i] for i in ii.tolist()])
    r2 = np.array([radius[j] for j in jj.tolist()])
    count = {}
    for g in np.concatenate([ii, jj]).tolist():
        count[g] = count.get(g, 0) + 1
    n = np.array([count[i] + count[j] for i, j in zip(ii.tolist(), jj.tolist())], float)
    slope, _ = pressure_slope(calc, r1, r2, vol, gap, settings_value(settings, "contact_angle"),
                              settings_value(settings, "tension"))
    worst = n * slope
    k = int(np.argmax(worst))
    out = {"S_dump": float(worst[k] / (2.0 * z * slope0)), "step": int(b.timestep), "bridges": int(len(vol)),
           "worst_n": float(n[k]), "worst_volume": float(vol[k]), "worst_gap": float(gap[k]),
           "worst_slope": float(slope[k]), "n_max": float(n.max())}
    # With film flow a bridge below the formation volume fills within tau_eq; the stiffest
    # bridges are then the newly formed ones (V_f = initial volume / 20, the fix's default)
    # on the grains with the most bridges. Without film flow (mu = 0) the dump also holds
    # bridges drained below V_f that nothing refills: S_dump overestimates S there.
    v_f = formation_volume(settings)
    if v_f:
        s_f, _ = pressure_slope(calc, 0.5 * (settings["rmin"] + settings["rmax"]),
                                0.5 * (settings["rmin"] + settings["rmax"]), v_f, 0.0,
                                settings_value(settings, "contact_angle"), settings_value(settings, "tension"))
        out["formation_volume"] = v_f
        out["S_formation"] = float(n.max() * s_f[0] / (2.0 * z * slope0))
    film = settings_value(settings, "mu") > 0
    out["S"] = out["S_dump"] if film or "S_formation" not in out else out["S_formation"]
    out["S_from"] = "this run's bridges (mu > 0)" if out["S"] == out["S_dump"] else \
        "new bridges at the formation volume %.3g m^3 with n_i + n_j = %g (mu = 0 run)" % (v_f, n.max())
    return out


def formation_volume(settings):
    """The fix's default formation volume, 1/20 of the first equal bridges' volume."""
    v = settings.get("_initial_volume")
    return v / 20.0 if v and math.isfinite(v) else None


def settings_value(settings, key):
    v = settings.get(key)
    return DECK_DEFAULTS[key] if v is None else float(v)


def analyse(args, run_dir=None, need_mu=True):
    """Every number of `de` (and the reference of `mu`) as a dict."""
    settings = read_run_settings(run_dir) if run_dir else {}
    if run_dir and not settings:
        raise PostError("%s: no run.json" % run_dir)
    notes = []
    for key in ("tension", "contact_angle", "mu"):
        if run_dir and key not in settings and getattr(args, key, None) is None:
            notes.append("run.json has no %s: the deck's default %g" % (key, DECK_DEFAULTS[key]))
    pick = lambda opt, key, scale=1.0: (opt * scale if opt is not None else  # noqa: E731
                                        (settings_value(settings, key) if key in DECK_DEFAULTS else settings.get(key)))
    res = {"run_dir": run_dir, "notes": notes}
    res["mu"] = pick(getattr(args, "mu", None), "mu")
    res["speed"] = pick(args.speed, "speed")
    res["speed_source"] = "option" if args.speed is not None else "run.json speed"
    circular = settings.get("geometry") == "circular"
    res["tension"] = pick(args.tension, "tension")
    res["contact_angle"] = pick(args.contact_angle, "contact_angle")
    rmin, rmax = pick(args.rmin_mm, "rmin", 1e-3), pick(args.rmax_mm, "rmax", 1e-3)
    res["dt"] = pick(args.dt, "dt")
    for name, v in (("speed", res["speed"]), ("rmin", rmin), ("rmax", rmax)):
        if v is None and not (name == "speed" and circular):  # (circular: from the band, below)
            raise PostError("no %s: give a run folder (run.json) or --%s" % (name, name.replace("_", "-")
                                                                               + ("-mm" if name[0] == "r" else "")))
    res["radius"] = 0.5 * (rmin + rmax)
    # the bridge network
    if args.bridges_per_grain is not None and args.bridge_volume is not None:
        res["network"] = {"bridges_per_grain": args.bridges_per_grain, "bridge_volume": args.bridge_volume,
                          "source": "options"}
    elif run_dir:
        res["network"] = network_of_run(run_dir, settings)
        if args.bridges_per_grain is not None:
            res["network"]["bridges_per_grain"] = args.bridges_per_grain
        if args.bridge_volume is not None:
            res["network"]["bridge_volume"] = args.bridge_volume
    else:
        raise PostError("no run folder: give --bridges-per-grain and --bridge-volume")
    z, v0 = res["network"]["bridges_per_grain"], res["network"]["bridge_volume"]
    slope, p0 = pressure_slope(args.calc, res["radius"], res["radius"], v0, 0.0, res["contact_angle"],
                               res["tension"])
    res["pressure"], res["slope"] = float(p0[0]), float(slope[0])
    # the band
    centre = None
    if args.band_width_mm is not None:
        res["band_width"], res["band_width_source"] = args.band_width_mm * 1e-3, "option"
        if circular and run_dir:
            centre = band_of_run(run_dir, settings)[1]
    else:
        w, centre, src = band_of_run(run_dir, settings) if run_dir else (None, None, None)
        if w is None and settings.get("band_width_mm") is not None:
            w, src = float(settings["band_width_mm"]) * 1e-3, "run.json band_width_mm (the deck's estimate)"
            notes.append("no post/band.csv: W is the deck's estimate, run post/pipeline.py first")
        if w is None:
            raise PostError("no band width: give --band-width-mm or post-process the run first")
        res["band_width"], res["band_width_source"] = w, src
    if res["speed"] is None and circular:
        res["speed"], res["speed_source"] = circular_speed(settings, centre)
        if res["speed"] is None:
            raise PostError("%s: no period or slit in run.json: give --speed" % run_dir)
    res["rate"] = band_rate(res["speed"], res["band_width"])
    if need_mu:
        if res["mu"] is None:
            raise PostError("no mu: give --mu")
        res["tau_eq"] = tau_eq(res["mu"], z, res["slope"])
        res["De"] = res["rate"] * res["tau_eq"]
    # stability and the crossover
    res["stability"] = None
    if run_dir and not args.no_stability:
        settings["_initial_volume"] = res["network"].get("initial_volume")
        res["stability"] = stiffness_factor(run_dir, settings, args.calc, res["slope"], z)
    if res["stability"] is None and args.stiffness_factor is not None:
        res["stability"] = {"S": args.stiffness_factor, "source": "option"}
    if res["stability"] is not None and res["dt"] is not None:
        s = res["stability"]["S"]
        res["mu_max"] = 1.0 / (res["dt"] * 2.0 * z * res["slope"] * s)
        res["tau_eq_min"] = s * res["dt"]
        res["De_min"] = res["rate"] * res["tau_eq_min"]
    c = args.c_mm2 * 1e-6 if args.c_mm2 is not None else None
    summary = read_summary(run_dir) if run_dir else None
    cont = (summary or {}).get("continuum") or {}
    if c is None and cont.get("C_mm2") and not cont.get("fit_at_range_edge"):
        c = cont["C_mm2"] * 1e-6
    if c:
        res["C"] = c
        res["De_c"] = crossover_de(z, res["radius"], c)
    return res


def describe(res):
    net = res["network"]
    lines = []
    if res["run_dir"]:
        lines.append("run %s" % res["run_dir"])
    if "grains" in net:
        lines.append("bridge network (%s, mean over the measured shear): %d grains, %.0f bridges, "
                     "z = %.3g bridges per grain, V0 = %.4g m^3" % (net["source"], net["grains"], net["bridges"],
                                                                 net["bridges_per_grain"], net["bridge_volume"]))
    else:
        lines.append("bridge network (options): z = %.3g bridges per grain, V0 = %.4g m^3"
                     % (net["bridges_per_grain"], net["bridge_volume"]))
    lines.append("Young-Laplace at V0 (R1 = R2 = %.4g mm, s = 0, theta = %g deg, gamma = %g N/m): P = %.5g Pa, "
                 "|dP/dV| = %.5g Pa/m^3" % (res["radius"] * 1e3, res["contact_angle"], res["tension"],
                                            res["pressure"], res["slope"]))
    lines.append("band: W = %.4g mm (%s), V = %.5g m/s (%s) -> |gamma_dot| = V/(sqrt(pi) W) = %.5g 1/s"
                 % (res["band_width"] * 1e3, res["band_width_source"], res["speed"], res["speed_source"],
                    res["rate"]))
    if "De" in res:
        lines.append("mu = %.5g m^3/(Pa s): tau_eq = 1/(2 z mu |dP/dV|) = %.5g s, De = |gamma_dot| tau_eq = %.5g"
                     % (res["mu"], res["tau_eq"], res["De"]))
    st = res.get("stability")
    if st is not None and "mu_max" in res:
        where = ("last bridges dump, step %d, %d bridges, stiffest: n_i + n_j = %g, V = %.3g m^3, s = %.3g mm, "
                 "S_dump = %.4g; S from %s"
                 % (st["step"], st["bridges"], st["worst_n"], st["worst_volume"], st["worst_gap"] * 1e3,
                    st["S_dump"], st["S_from"]) if "step" in st else st.get("source", ""))
        lines.append("stability (fix: mu dt (n_i + n_j) |dP/dV| < 1; %s): S = %.4g, tau_eq > S dt = %.4g s; "
                     "at dt = %.4g s mu_max = %.4g m^3/(Pa s), De_min = %.4g"
                     % (where, st["S"], res["tau_eq_min"], res["dt"], res["mu_max"], res["De_min"]))
    if "De_c" in res:
        lines.append("continuum crossover (film diffusivity = C |gamma_dot|): De_c = (z - 1) R^2 / (3 z C) = %.4g "
                     "(C = %.4g mm^2)" % (res["De_c"], res["C"] * 1e6))
    for n in res["notes"]:
        lines.append("note: " + n)
    return "\n".join(lines)


# ------------------------------------------------------------ commands ---

def cmd_de(args):
    res = analyse(args, args.run_dir)
    print(describe(res))
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(res, fh, indent=2, default=float)


def parse_list(text, name):
    try:
        values = [float(x) for x in text.replace(" ", ",").split(",") if x]
    except ValueError:
        raise PostError("%s: expected a comma list of numbers, got %r" % (name, text)) from None
    if not values or any(not (v > 0 and math.isfinite(v)) for v in values):
        raise PostError("%s: expected positive numbers, got %r" % (name, text))
    return values


def cmd_mu(args):
    res = analyse(args, args.run_dir, need_mu=False)
    z = res["network"]["bridges_per_grain"]
    rows = []
    for de in parse_list(args.de, "--de"):
        mu = mu_for(de, res["rate"], z, res["slope"])
        dt_frac = args.dt_frac
        if "mu_max" in res and mu > args.margin * res["mu_max"]:
            dt_frac = args.dt_frac * args.margin * res["mu_max"] / mu
        rows.append((de, mu, tau_eq(mu, z, res["slope"]), dt_frac))
    if args.plain:
        for de, mu, _, f in rows:
            print("%.6g %.6g %.6g" % (de, mu, f))
        return
    print(describe(res))
    print("%12s %14s %12s %10s" % ("De", "mu [m^3/Pa s]", "tau_eq [s]", "dt_frac"))
    for de, mu, tau, f in rows:
        print("%12.4g %14.5g %12.5g %10.4g%s" % (de, mu, tau, f, "  (smaller than %g: stability)" % args.dt_frac
                                                  if f < args.dt_frac else ""))


def cmd_paper(args):
    """The paper's two cases: circular cell, |gamma_dot| = Omega R_s / (sqrt(pi) W)."""
    speed = 2 * math.pi / args.period * args.r_slit_mm * 1e-3
    rate = band_rate(speed, args.band_width_mm * 1e-3)
    w, r, z = args.band_width_mm * 1e-3, args.radius_mm * 1e-3, args.bridges_per_grain
    # reading (b): the paper's time is the film flow's over a band width, W^2 / D_f
    local = (z - 1.0) * r ** 2 / (3.0 * z * w ** 2)
    print("circular cell: Omega R_s = %.4g m/s (%g s per turn, R_s = %g mm), W = %g mm -> |gamma_dot| = %.4g 1/s"
          % (speed, args.period, args.r_slit_mm, args.band_width_mm, rate))
    out = {"speed": speed, "rate": rate, "cases": {}}
    for name, tau in (("water", args.tau_water), ("UV glue", args.tau_glue)):
        de_a, de_b = rate * tau, rate * tau * local
        out["cases"][name] = {"tau": tau, "De_grain": de_a, "De_band": de_b}
        print("%-8s tau = %8.4g s: (a) tau_eq = tau: De = %.4g; (b) tau = W^2/D_f (tau_eq = %.3g tau): De = %.4g"
              % (name, tau, de_a, local, de_b))
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(out, fh, indent=2)


def window_ratios(run_dir, summary):
    """Mean and standard deviation of the band/outside ratios over the snapshots of the
    last window (post/trend.csv)."""
    path = os.path.join(run_dir, "post", "trend.csv")
    if not os.path.exists(path):
        return {}
    t = read_csv(path)
    sel = np.ones(len(t["step"]), bool)
    if summary.get("windows"):
        lo, hi = summary["windows"][-1]["steps"]
        sel = (t["step"] >= lo) & (t["step"] <= hi)
        if not sel.any():
            sel = t["step"] == t["step"][-1]
    out = {}
    for q in ("liquid_ratio", "bridge_ratio"):
        v = t[q][sel]
        out[q] = float(np.mean(v))
        out[q + "_err"] = float(np.std(v, ddof=1)) if len(v) > 1 else math.nan
    return out


#: Kinds of the table's rows: a film-flow run, the two limits.
KINDS = {"film": 0, "m2": 1, "m1": 2}


def use_reference_band(args):
    """--reference: one band width W for every run's De (with capillary_force off the grains
    move alike whatever mu), unless --band-width-mm gives it."""
    if args.reference and args.band_width_mm is None:
        w, _ = band_width_of_run(args.reference, read_run_settings(args.reference))
        if w is None:
            raise PostError("%s: no post/band.csv (post-process the reference run first)" % args.reference)
        args.band_width_mm = w * 1e3
        print("band width W = %.4g mm from the reference %s, for every run" % (args.band_width_mm, args.reference))


def cmd_table(args):
    args.no_stability = True  # De only; the stability of each run is `de`'s business
    use_reference_band(args)
    cols = {k: [] for k in ("kind", "mu", "speed", "De", "tau_eq", "depletion", "depletion_err", "liquid_ratio",
                            "liquid_ratio_err", "bridge_ratio", "bridge_ratio_err")}
    names = []
    for d in args.runs:
        settings = read_run_settings(d)
        summary = read_summary(d)
        if not settings or summary is None:
            raise PostError("%s: needs run.json and post/summary.json (run post/pipeline.py first)" % d)
        mu = settings_value(settings, "mu")
        kind = "m1" if settings.get("model") == "suction" else ("m2" if mu <= 0 else "film")
        de = tau = math.nan
        if kind == "film":
            res = analyse(args, d)
            de, tau = res["De"], res["tau_eq"]
        dep = summary.get("depletion") or {}
        per_z = [r for _, r in dep.get("per_height") or []]
        ratios = window_ratios(d, summary)
        speed = settings.get("speed", settings.get("slit_speed", math.nan))  # (circular: at the slit)
        row = {"kind": KINDS[kind], "mu": mu, "speed": float(speed), "De": de,
               "tau_eq": tau, "depletion": dep.get("value", math.nan),
               "depletion_err": float(np.std(per_z, ddof=1) / math.sqrt(len(per_z))) if len(per_z) > 1 else math.nan}
        for q in ("liquid_ratio", "bridge_ratio"):
            row[q], row[q + "_err"] = ratios.get(q, math.nan), ratios.get(q + "_err", math.nan)
        for k in cols:
            cols[k].append(row[k])
        names.append(os.path.basename(os.path.normpath(d)))
        print("%-24s %-4s mu = %-10.4g V = %-6g De = %-10.4g depletion = %5.1f %%  liquid ratio %.3f, bridge ratio %.3f"
              % (names[-1][:24], kind, mu, row["speed"], de, 100 * row["depletion"], row["liquid_ratio"],
                 row["bridge_ratio"]))
    write_csv(args.csv, {k: np.array(v, float) for k, v in cols.items()})
    print("table -> %s" % args.csv)


# ------------------------------------------------------------ predict ---

def film_diffusivity(z, radius, tau):
    """D_f = (z - 1) R^2 / (3 z tau_eq) [m^2/s], the film flow's diffusivity between grains
    (doc/physics.md section 3, "Rate dependence"); 0 for tau_eq = inf (mu = 0)."""
    return 0.0 if not math.isfinite(tau) else (z - 1.0) * radius ** 2 / (3.0 * z * tau)


def band_fits(run_dir):
    """The last window's erf fits of a post-processed run (post/band.csv), as the heights and
    shear_band.BandFit objects pipeline.depletion measures with."""
    import shear_band
    path = os.path.join(run_dir, "post", "band.csv")
    if not os.path.isfile(path):
        raise PostError("%s: no post/band.csv (run post/pipeline.py first)" % run_dir)
    b = read_csv(path)
    fits = [shear_band.BandFit(a_c=float(a), width=float(w), ok=bool(ok))
            for a, w, ok in zip(b["a_c"], b["width"], b["ok"])]
    return [float(z) for z in b["z"]], fits


def film_rate_column(bins, d_f, c):
    """|gamma_dot| + D_f / C where the bins have a rate: C (|gamma_dot| + D_f / C) is the
    transport coefficient C |gamma_dot| + D_f of the equation with film flow."""
    rate = np.asarray(bins["gamma_dot"], float)
    return np.where(np.isfinite(rate), rate + d_f / c, rate)


def predict_run(args, run_dir, solver, c):
    """The continuum's band depletion per window for one run, with and without its D_f."""
    import continuum
    import pipeline
    settings, summary = read_run_settings(run_dir), read_summary(run_dir)
    bins_path = os.path.join(run_dir, "post", "bins.csv")
    if not settings or summary is None or not os.path.isfile(bins_path):
        raise PostError("%s: needs run.json, post/summary.json and post/bins.csv (run post/pipeline.py first)"
                        % run_dir)
    res = analyse(args, run_dir)
    z = res["network"]["bridges_per_grain"]
    d_f = film_diffusivity(z, res["radius"], res["tau_eq"])
    zs, fits = band_fits(run_dir)
    dep = summary.get("depletion") or {}
    z_min, ef = dep.get("z_min", 3e-3), dep.get("edge_factor", 2.0)
    geometry = summary.get("geometry", settings.get("geometry", "linear"))
    bins = read_csv(bins_path)
    out = {"run": os.path.basename(os.path.normpath(run_dir)), "De": res["De"], "D_f": d_f,
           "rate": res["rate"], "simulation": dep.get("value", math.nan)}
    tmp = os.path.join(args.work, out["run"])
    os.makedirs(tmp, exist_ok=True)
    bins["gamma_dot_film"] = film_rate_column(bins, d_f, c)
    write_csv(os.path.join(tmp, "bins_film.csv"), bins)
    for name, column in (("continuum", "gamma_dot"), ("continuum_film", "gamma_dot_film")):
        stem = os.path.join(tmp, name)
        continuum.run_solver(solver, [
            "--input", os.path.join(tmp, "bins_film.csv"), "--q-column", "bridge_volume_mean",
            "--rate-column", column, "--time-per-step", repr(summary["dt"]), "--targets", "all",
            "--z-min-mm", args.z_min_mm, "--steps", args.steps,
            "--rest-snapshot", "yes" if summary.get("first_snapshot_at_rest", True) else "no",
            "--C-mm2", repr(c * 1e6), "--output", stem + ".csv"], stem + ".json")
        sol = read_csv(stem + ".csv")
        last = int(max(sol["window"]))
        sel = {k: v[sol["window"] == last] for k, v in sol.items()}
        out[name] = pipeline._solution_depletion(sel, zs, fits, geometry, z_min, ef, "bridge_volume_mean")
    return out


def qb_fit_c(run_dir):
    """C [mm^2] of a post-processed run's continuum fit to Q_b (its summary); refused when the
    fit ran into the edge of its search range (no C then)."""
    fit = ((read_summary(run_dir) or {}).get("continuum_by_quantity") or {}).get("bridge_volume_mean")
    if not fit or not fit.get("C_mm2"):
        raise PostError("%s: no continuum fit to Q_b in post/summary.json (run post/pipeline.py first)" % run_dir)
    if fit.get("fit_at_range_edge"):
        raise PostError("%s: its fit to Q_b ran into the edge of the search range (C = %g mm^2): no C to use"
                        % (run_dir, fit["C_mm2"]))
    return float(fit["C_mm2"])


def cmd_predict(args):
    import continuum
    args.no_stability = True
    solver = continuum.find_solver(args.solver)
    args.c_source = "--c-mm2"
    if args.c_mm2 is None and args.c_from:
        args.c_mm2, args.c_source = qb_fit_c(args.c_from), "the fit to Q_b of %s" % args.c_from
    if args.c_mm2 is None or args.c_mm2 <= 0:
        raise PostError("predict needs --c-mm2 > 0 or --c-from RUN: the C of the M2 (mu = 0) run's fit to Q_b")
    c = args.c_mm2 * 1e-6
    print("C = %.4g mm^2 (%s)" % (args.c_mm2, args.c_source))
    use_reference_band(args)  # De as in `table`
    args.work = args.work or os.path.join(os.path.dirname(os.path.abspath(args.csv)), "predict_work")
    rows = []
    for d in args.runs:
        r = predict_run(args, d, solver, c)
        rows.append(r)
        print("%-24s De = %-8.3g D_f = %-9.3g mm^2/s (C |gamma_dot| = %.3g mm^2/s at the centre): band depletion "
              "%5.1f %% simulated, continuum %5.1f %% without D_f, %5.1f %% with it (ratio %.3f)"
              % (r["run"][:24], r["De"], r["D_f"] * 1e6, c * r["rate"] * 1e6, 100 * r["simulation"],
                 100 * r["continuum"], 100 * r["continuum_film"],
                 r["continuum_film"] / r["continuum"] if r["continuum"] else math.nan))
    cols = {k: np.array([r[k] for r in rows], float) for k in ("De", "D_f", "simulation", "continuum",
                                                                "continuum_film")}
    with np.errstate(divide="ignore", invalid="ignore"):  # (no depletion without D_f: no ratio)
        cols["ratio"] = cols["continuum_film"] / cols["continuum"]
    cols["C"] = np.full(len(rows), c)
    write_csv(args.csv, cols, ("De", "D_f", "C", "simulation", "continuum", "continuum_film", "ratio"))
    print("prediction (C = %.4g mm^2) -> %s" % (args.c_mm2, args.csv))


# ------------------------------------------------------------ main ---

def add_settings_options(p):
    p.add_argument("--calc", default=default_calculator(), help="the liquid-bridge-calc program")
    p.add_argument("--speed", type=float, help="relative wall speed V [m/s] (default: run.json)")
    p.add_argument("--band-width-mm", type=float,
                   help="erf width W of the band [mm] (default: the run's post/band.csv, heights of the depletion)")
    p.add_argument("--bridges-per-grain", type=float, help="z = 2 bridges / grains (default: the run's liquid.txt)")
    p.add_argument("--bridge-volume", type=float, help="mean bridge volume V0 [m^3] (default: the run's liquid.txt)")
    p.add_argument("--rmin-mm", type=float, help="smallest grain radius [mm] (default: run.json)")
    p.add_argument("--rmax-mm", type=float, help="largest grain radius [mm] (default: run.json)")
    p.add_argument("--tension", type=float, help="surface tension [N/m] (default: run.json, else 0.05)")
    p.add_argument("--contact-angle", type=float, help="contact angle [deg] (default: run.json, else 0)")
    p.add_argument("--dt", type=float, help="timestep [s] for the stability limit (default: run.json)")
    p.add_argument("--stiffness-factor", type=float,
                   help="S of the stability check when the run has no bridges dump (see `de`)")
    p.add_argument("--no-stability", action="store_true", help="skip the stability analysis of the bridges dump")
    p.add_argument("--c-mm2", type=float, help="C of the continuum equation [mm^2] for De_c (default: the summary)")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=HelpFormatter)
    sub = p.add_subparsers(dest="command", required=True)
    q = sub.add_parser("de", help="tau_eq, |gamma_dot| and De of a run", formatter_class=HelpFormatter)
    q.add_argument("run_dir")
    q.add_argument("--mu", type=float, help="film-flow coefficient [m^3/(Pa s)] (default: run.json)")
    q.add_argument("--json", help="write the numbers to this JSON file")
    add_settings_options(q)
    q.set_defaults(func=cmd_de)
    q = sub.add_parser("mu", help="the mu of target De values", formatter_class=HelpFormatter)
    q.add_argument("run_dir", nargs="?", help="reference run (network, band, timestep)")
    q.add_argument("--de", required=True, help="target De values, comma list")
    q.add_argument("--dt-frac", type=float, default=DECK_DEFAULTS["dt_frac"],
                   help="the reference run's dt_frac (the deck's default)")
    q.add_argument("--margin", type=float, default=0.5,
                   help="use at most this fraction of the stable mu at the reference network (else a smaller "
                        "dt_frac is printed)")
    q.add_argument("--plain", action="store_true", help="print only 'De mu dt_frac' lines")
    add_settings_options(q)
    q.set_defaults(func=cmd_mu)
    q = sub.add_parser("paper", help="the paper's two cases on the De axis", formatter_class=HelpFormatter)
    q.add_argument("--period", type=float, default=PAPER["period"], help="seconds per turn")
    q.add_argument("--r-slit-mm", type=float, default=PAPER["r_slit_mm"], help="slit radius R_s [mm]")
    q.add_argument("--band-width-mm", type=float, default=6.0, help="erf width W of the band [mm] (an estimate)")
    q.add_argument("--tau-water", type=float, default=PAPER["tau_water"], help="water's equilibration time [s]")
    q.add_argument("--tau-glue", type=float, default=PAPER["tau_glue"], help="the UV glue's equilibration time [s]")
    q.add_argument("--radius-mm", type=float, default=0.85, help="grain radius [mm] (reading b)")
    q.add_argument("--bridges-per-grain", type=float, default=6.0, help="z (reading b)")
    q.add_argument("--json", help="write the numbers to this JSON file")
    q.set_defaults(func=cmd_paper)
    q = sub.add_parser("table", help="De, depletion and ratios of runs, for figures.py rate",
                       formatter_class=HelpFormatter)
    q.add_argument("runs", nargs="+", help="run folders (run.json, post/summary.json, post/trend.csv)")
    q.add_argument("--csv", required=True, help="output table")
    q.add_argument("--reference", help="run folder whose band width W is used for every run (the M2, mu = 0 "
                                       "run: W then does not scatter with each run's fit; default: each run's own)")
    q.set_defaults(func=cmd_table, mu=None)
    add_settings_options(q)
    q = sub.add_parser("predict", help="the continuum equation with the film flow's D_f, for film-flow runs",
                       formatter_class=HelpFormatter)
    q.add_argument("runs", nargs="+", help="post-processed film-flow run folders (post/bins.csv, band.csv)")
    q.add_argument("--csv", required=True, help="output table (De, D_f, C, simulation, continuum, "
                                                "continuum_film, ratio)")
    q.add_argument("--reference", help="run folder whose band width gives every run's De (as `table`)")
    q.add_argument("--c-from", help="take C from this run's fit to Q_b (post/summary.json; the M2, mu = 0 run)")
    q.add_argument("--solver", help="liquid-continuum binary (default: $LIQUID_CONTINUUM, build*/, PATH)")
    q.add_argument("--z-min-mm", type=float, default=0.625, help="continuum domain z > this [mm] (pipeline's)")
    q.add_argument("--steps", type=int, default=400, help="time steps of each solve (pipeline's)")
    q.add_argument("--work", help="folder for the solver's files (default: next to --csv, predict_work)")
    q.set_defaults(func=cmd_predict, mu=None)
    add_settings_options(q)
    args = p.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(run_main(main, prog="deborah.py"))
