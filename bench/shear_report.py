#!/usr/bin/env python3
"""Parse the LIGGGHTS logs of the sheared benchmark (bench/bench_shear.in) and
report them: tools/bench.sh runs the cases, this script reads their logs.

    shear_report.py LOGDIR [--results FILE] [--label TEXT] [--load-start "..."]
                    [--exe-note TEXT] [--json FILE]

LOGDIR holds one log per case, named <deck>_n<N>_<model>_np<ranks>_r<rep>.log
(deck: the deck's `-var packing`, dense or loose; a name without it, as
tools/bench.sh wrote them before the loose deck, is the dense deck). A log is
the screen output of one LIGGGHTS run, with the "BENCH_RSS_KB <kB>" lines
that /usr/bin/time -f prints per rank. Only the last run of a log counts (the
sheared phase; a settle run before it is ignored). The report gives, per
deck, medians over the repetitions: particle-steps per second, the ratio of
the time per particle-step to dry's (paired by repetition, same deck, size
and rank count), the 2-rank speedup (paired by repetition), memory per
grain, neighbour pairs and bridges per grain. It prints one table per deck
and, with --results, appends them as a section to that markdown file
together with the machine and the date.
"""
import argparse
import datetime
import json
import os
import re
import statistics
import subprocess
import sys

MODELS = ["dry", "easo", "m2", "m2laplace", "m1"]
DECKS = ["dense", "loose"]
DECK_NAMES = {
    "dense": "Dense deck (`-var packing dense`): the lattice collapsed into a random packing under 1 kPa",
    "loose": "Loose deck (`-var packing loose`): the simple-cubic lattice settled by gravity (no top pressure) into "
             "upright columns, lateral gaps open",
}
MODEL_NAMES = {
    "dry": "dry Hertz (system `liggghts`)",
    "easo": "LIGGGHTS' `cohesion easo/capillary/viscous`",
    "m2": "M2, `capillary_force willett`",
    "m2laplace": "M2, `capillary_force laplace`",
    "m1": "M1 (`model suction`, `every 10`)",
}

_LOOP = re.compile(r"^Loop time of\s+(\S+)\s+on\s+(\d+)\s+procs\s+for\s+(\d+)\s+steps\s+with\s+(\d+)\s+atoms",
                   re.M)
_MEM = re.compile(r"^Memory usage per processor\s*=\s*(\S+)\s*Mbytes", re.M)
_NEIGH = re.compile(r"^Total # of neighbors\s*=\s*(\d+)", re.M)
_AVE = re.compile(r"^Ave neighs/atom\s*=\s*(\S+)", re.M)
_RSS = re.compile(r"^BENCH_RSS_KB\s+(\d+)", re.M)
_NAME = re.compile(r"^(?:([a-z]+)_)?n(\d+)_([A-Za-z0-9]+)_np(\d+)_r(\d+)\.log$")


class LogError(ValueError):
    """A log without a completed run (the message quotes its ERROR line)."""


def _last_before(pattern, text, end):
    found = [m for m in pattern.finditer(text, 0, end)]
    return found[-1] if found else None


def _thermo_last_row(block):
    """Header and last numeric row of the thermo output in a block of lines."""
    header, row = None, None
    for line in block.splitlines():
        words = line.split()
        if not words:
            continue
        if words[0] == "Step":
            header, row = words, None
            continue
        if header and len(words) == len(header):
            try:
                row = [float(w) for w in words]
            except ValueError:
                continue
    return header, row


def parse_log(text):
    """The numbers of the last run in one LIGGGHTS screen output.

    Returns a dict: loop_time [s], procs, steps, atoms, pss (particle-steps per
    second = atoms x steps / loop time), memory_mb (LIGGGHTS' "Memory usage
    per processor" of that run), neighbors ("Total # of neighbors"),
    neighs_per_atom, bridges (last value of the thermo column "bridges", or
    None), rss_kb (the largest "BENCH_RSS_KB" line, or None).
    """
    loops = list(_LOOP.finditer(text))
    if not loops:
        err = [l for l in text.splitlines() if "ERROR" in l]
        raise LogError(err[-1].strip() if err else "no 'Loop time' line (run did not finish)")
    last = loops[-1]
    start = loops[-2].end() if len(loops) > 1 else 0
    loop_time, procs, steps, atoms = float(last.group(1)), int(last.group(2)), int(last.group(3)), int(last.group(4))
    mem = _last_before(_MEM, text, last.start())
    after = text[last.end():]
    nb = _NEIGH.search(after)
    ave = _AVE.search(after)
    header, row = _thermo_last_row(text[start:last.start()])
    bridges = None
    if header and row:
        for name, value in zip(header, row):
            if name.startswith("bridges") or name.startswith("v_bridg"):
                bridges = value
    rss = [int(m.group(1)) for m in _RSS.finditer(text)]
    return {
        "loop_time": loop_time,
        "procs": procs,
        "steps": steps,
        "atoms": atoms,
        "pss": atoms * steps / loop_time if loop_time > 0 else float("nan"),
        "memory_mb": float(mem.group(1)) if mem else None,
        "neighbors": int(nb.group(1)) if nb else None,
        "neighs_per_atom": float(ave.group(1)) if ave else None,
        "bridges": bridges,
        "rss_kb": max(rss) if rss else None,
    }


def read_logs(logdir):
    """Records of every case log in logdir (failed runs have an 'error' entry)."""
    records = []
    for name in sorted(os.listdir(logdir)):
        m = _NAME.match(name)
        if not m:
            continue
        rec = {"deck": m.group(1) or "dense", "n": int(m.group(2)), "model": m.group(3),
               "np": int(m.group(4)), "rep": int(m.group(5))}
        with open(os.path.join(logdir, name), errors="replace") as f:
            text = f.read()
        try:
            rec.update(parse_log(text))
        except LogError as e:
            rec["error"] = str(e)
        records.append(rec)
    return records


def _median(values):
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else None


def _deck_order(deck):
    return (DECKS.index(deck) if deck in DECKS else len(DECKS), deck)


def summarise(records):
    """One row per (deck, n, model, np): medians, and ratios to the dry run of
    the same deck, size, ranks and repetition, and 2-rank speedups."""
    ok = [r for r in records if "error" not in r]
    by = {(r["deck"], r["n"], r["model"], r["np"], r["rep"]): r for r in ok}
    rows = []
    keys = sorted({(r["deck"], r["n"], r["model"], r["np"]) for r in records},
                  key=lambda k: (_deck_order(k[0]), k[1], MODELS.index(k[2]) if k[2] in MODELS else 99, k[3]))
    for deck, n, model, np_ in keys:
        case = (deck, n, model, np_)
        reps = [r for r in ok if (r["deck"], r["n"], r["model"], r["np"]) == case]
        failed = [r for r in records if (r["deck"], r["n"], r["model"], r["np"]) == case and "error" in r]
        ratio, speedup = [], []
        for r in reps:
            dry = by.get((deck, n, "dry", np_, r["rep"]))
            if dry:
                ratio.append(dry["pss"] / r["pss"])
            one = by.get((deck, n, model, 1, r["rep"]))
            if np_ != 1 and one:
                speedup.append(r["pss"] / one["pss"])
        atoms = reps[0]["atoms"] if reps else None
        row = {
            "deck": deck, "n": n, "model": model, "np": np_, "runs": len(reps), "failed": len(failed),
            "errors": sorted({r["error"] for r in failed}),
            "atoms": atoms,
            "steps": _median([r["steps"] for r in reps]),
            "pss": _median([r["pss"] for r in reps]),
            "pss_min": min((r["pss"] for r in reps), default=None),
            "pss_max": max((r["pss"] for r in reps), default=None),
            "x_dry": _median(ratio),
            "speedup": _median(speedup),
            "memory_mb": _median([r["memory_mb"] for r in reps]),
            "rss_mb": _median([r["rss_kb"] / 1024.0 if r["rss_kb"] else None for r in reps]),
            "neighs_per_atom": _median([r["neighs_per_atom"] for r in reps]),
            "bridges_per_atom": _median([r["bridges"] / r["atoms"] if r["bridges"] is not None else None
                                         for r in reps]),
        }
        if row["memory_mb"] is not None and atoms:
            row["kb_per_grain"] = row["memory_mb"] * 1024.0 / (atoms / np_)
        else:
            row["kb_per_grain"] = None
        rows.append(row)
    dry = {(r["deck"], r["n"], r["np"]): r for r in rows if r["model"] == "dry"}
    for row in rows:
        base = dry.get((row["deck"], row["n"], row["np"]))
        row["extra_bytes_per_grain"] = None
        if base and base["memory_mb"] is not None and row["memory_mb"] is not None and row["atoms"]:
            row["extra_bytes_per_grain"] = ((row["memory_mb"] - base["memory_mb"]) * 1024.0 * 1024.0
                                            / (row["atoms"] / row["np"]))
    return rows


def _fmt(value, spec):
    return "-" if value is None else format(value, spec)


def table(rows):
    """The markdown table of summarise()'s rows."""
    out = ["| deck | grains | model | ranks | steps | particle-steps/s (median, min-max) | time / dry | "
           "2-rank speedup | LIGGGHTS MB/rank | kB/grain | bytes/grain over dry | RSS MB/rank | neighbours/grain | "
           "bridges/grain |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["runs"] == 0:
            out.append(f"| {r['deck']} | {r['n'] ** 3} | {r['model']} | {r['np']} | - | FAILED: {'; '.join(r['errors'])} "
                       "| - | - | - | - | - | - | - | - |")
            continue
        spread = (f"{r['pss']:.3g} ({r['pss_min']:.3g}-{r['pss_max']:.3g})" if r["runs"] > 1
                  else f"{r['pss']:.3g}")
        if r["failed"]:
            spread += f" ({r['failed']} failed)"
        out.append("| {deck} | {atoms} | {model} | {np} | {steps} | {spread} | {x} | {sp} | {mem} | {kb} | {extra} | {rss} | {nb} | {br} |"
                   .format(deck=r["deck"], atoms=r["atoms"], model=r["model"], np=r["np"], steps=int(r["steps"]), spread=spread,
                           x=_fmt(r["x_dry"], ".2f"), sp=_fmt(r["speedup"], ".2f"),
                           mem=_fmt(r["memory_mb"], ".2f"), kb=_fmt(r["kb_per_grain"], ".2f"), extra=_fmt(r["extra_bytes_per_grain"], ".0f"),
                           rss=_fmt(r["rss_mb"], ".0f"), nb=_fmt(r["neighs_per_atom"], ".2f"),
                           br=_fmt(r["bridges_per_atom"], ".2f")))
    return "\n".join(out)


def machine():
    """CPU model, core count and the load average now."""
    model = "unknown CPU"
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, check=False).stdout
        for line in out.splitlines():
            if line.startswith("Model name:"):
                model = line.split(":", 1)[1].strip()
    except OSError:
        pass
    try:
        with open("/proc/loadavg") as f:
            load = " ".join(f.read().split()[:3])
    except OSError:
        load = "unknown"
    return model, os.cpu_count(), load


def section(rows, label, load_start, exe_note, command):
    model, cores, load_end = machine()
    now = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")
    decks = sorted({r["deck"] for r in rows}, key=_deck_order)
    lines = [f"## Sheared deck (bench/bench_shear.in, {', '.join(decks)}): {label}", "",
             f"{now}; {model}, {cores} cores; load average (1, 5, 15 min) {load_start or '?'} at the start, "
             f"{load_end} at the end."]
    if exe_note:
        lines.append(f"Executables: {exe_note}.")
    if command:
        lines.append(f"Command: `{command}`.")
    lines += ["",
              "Medians over the repetitions (interleaved). Time / dry: time per particle-step over dry's, "
              "same deck, size, ranks and repetition. 2-rank speedup: particle-steps/s on 2 ranks over 1 rank, "
              "same repetition. kB/grain: LIGGGHTS' \"Memory usage per processor\" over the grains per rank; "
              "bytes/grain over dry: the same difference to dry's (what the model adds per grain). "
              "RSS: the largest resident set of a rank (/usr/bin/time). "
              "Neighbours/grain: LIGGGHTS' \"Ave neighs/atom\" at the end (with `newton off` a pair across "
              "ranks counts on both; with the package's pair loop, the pairs it kept in the list, not "
              "those LIGGGHTS built). Bridges/grain: liquid bridges at the end over all grains."]
    for deck in decks:
        lines += ["", f"### {DECK_NAMES.get(deck, deck + ' deck')}", "",
                  table([r for r in rows if r["deck"] == deck])]
    lines.append("")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("logdir")
    ap.add_argument("--results", help="markdown file to append the section to")
    ap.add_argument("--label", default="measurement")
    ap.add_argument("--load-start", default="")
    ap.add_argument("--exe-note", default="")
    ap.add_argument("--command", default="")
    ap.add_argument("--json", help="write the records and rows as JSON")
    args = ap.parse_args(argv)
    records = read_logs(args.logdir)
    if not records:
        print(f"no case logs in {args.logdir}", file=sys.stderr)
        return 1
    rows = summarise(records)
    text = section(rows, args.label, args.load_start, args.exe_note, args.command)
    print(text)
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"records": records, "rows": rows}, f, indent=1)
    if args.results:
        with open(args.results, "a") as f:
            f.write("\n" + text)
    return 0 if all("error" not in r for r in records) else 2


if __name__ == "__main__":
    sys.exit(main())
