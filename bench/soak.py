#!/usr/bin/env python3
"""Soak test of fix liquid/bridge (issue 13; not in CI): a wet packing
sheared fast between rough walls on 2 MPI ranks, many runs in a row, so that
bridges rupture and form all the time and the neighbour lists are rebuilt
every few steps. Checks and records:

- the liquid balance f_liquid[7] at every thermo row (must stay within 1e-12);
- bridges lost to neighbour-list rebuilds: f_liquid[N] if the fix has that
  vector entry (--lost-index), otherwise the balance shows any loss (a lost
  bridge history takes its liquid with it);
- memory: LIGGGHTS' "Memory usage per processor" at each run (includes the
  fix's memory_usage()) and the resident set size (VmRSS) of both ranks,
  sampled once a second from /proc.

Usage: bench/soak.py --exe build/liggghts-liquid [--runs 12 --steps 1000
       --lx 12 --ly 12] > result.txt  (run it niced; about 5-10 min on 2 cores)
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "tests" / "liggghts"))
from harness import oversubscribe_flags, parse_thermo  # noqa: E402


def rss_of_children(pid):
    """VmRSS [MB] of every liggghts-liquid process below pid."""
    out = {}
    for status in Path("/proc").glob("[0-9]*/status"):
        try:
            text = status.read_text()
        except OSError:
            continue
        if "liggghts-liquid" not in text.split("\n", 1)[0]:
            continue
        m = re.search(r"VmRSS:\s+(\d+) kB", text)
        if m:
            out[status.parent.name] = int(m.group(1)) / 1024.0
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", required=True)
    ap.add_argument("--np", type=int, default=2)
    ap.add_argument("--runs", type=int, default=12)
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--lx", type=int, default=12)
    ap.add_argument("--ly", type=int, default=12)
    ap.add_argument("--skin", type=float, default=2e-5, help="neighbor skin [m] (deck: 2e-4)")
    ap.add_argument("--lost-index", type=int, default=0,
                    help="vector entry of the fix counting bridges lost to rebuilds (0: none)")
    args = ap.parse_args()
    deck = (REPO / "tests/liggghts/decks/wet_shear.in").read_text()
    columns = "f_liquid[1] f_liquid[4] f_liquid[5] f_liquid[6] f_liquid[7]"
    if args.lost_index:
        columns += f" f_liquid[{args.lost_index}]"
    deck = re.sub(r"thermo_style.*\n", f"thermo_style custom step atoms {columns}\n", deck)
    # a thin skin: the lists are rebuilt every few steps (--skin)
    assert "neighbor        0.0002 bin" in deck
    deck = deck.replace("neighbor        0.0002 bin", f"neighbor        {args.skin} bin")
    deck = deck.replace("run             ${nsteps}",
                        f"variable k loop {args.runs}\nlabel soak\nrun ${{nsteps}}\n"
                        "next k\njump SELF soak")
    work = Path(tempfile.mkdtemp(prefix="liquid-soak-"))
    (work / "soak.in").write_text(deck)
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_btl_vader_single_copy_mechanism="none")
    cmd = ["mpirun", *oversubscribe_flags("mpirun"), "-np", str(args.np), str(Path(args.exe).resolve()), "-in", "soak.in",
           "-log", "none", "-echo", "none", "-var", "dumpdir", str(work),
           "-var", "nsteps", str(args.steps), "-var", "wall_speed", "1.0",
           "-var", "content", "0.002", "-var", "thermo_every", "100",
           "-var", "lx", str(args.lx), "-var", "ly", str(args.ly)]
    start = time.time()
    proc = subprocess.Popen(cmd, cwd=work, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True, env=env)
    samples, done = [], threading.Event()

    def sample():
        while not done.is_set():
            rss = rss_of_children(proc.pid)
            if rss:
                samples.append((time.time() - start, sum(rss.values()), len(rss)))
            time.sleep(1.0)
    threading.Thread(target=sample, daemon=True).start()
    output = proc.communicate()[0]
    done.set()
    wall = time.time() - start
    (work / "output.txt").write_text(output)
    if proc.returncode != 0:
        print(output[-3000:])
        print(f"FAIL: exit {proc.returncode}")
        return 1
    rows = parse_thermo(output)
    atoms = rows[0]["Atoms"]
    memory = [float(m) for m in re.findall(r"Memory usage per processor = ([0-9.]+) Mbytes", output)]
    builds = sum(int(m) for m in re.findall(r"Neighbor list builds = (\d+)", output))
    worst = max(abs(r["f_liquid[7]"]) for r in rows)
    particle_steps = atoms * args.runs * args.steps
    print(f"soak: {args.np} ranks, {int(atoms)} grains, {args.runs} runs x {args.steps} steps = "
          f"{particle_steps:.3g} particle-steps in {wall:.0f} s wall")
    print(f"neighbour-list builds: {builds} (one every {args.runs * args.steps / builds:.1f} steps)")
    print(f"ruptures: {rows[-1]['f_liquid[5]']:.0f}, formations: {rows[-1]['f_liquid[6]']:.0f}, "
          f"bridges at the end: {rows[-1]['f_liquid[4]']:.0f}")
    print(f"liquid balance |f_liquid[7]|: worst {worst:.3g} over {len(rows)} thermo rows "
          f"(bound 1e-12: {'ok' if worst < 1e-12 else 'FAIL'})")
    if args.lost_index:
        lost = rows[-1][f"f_liquid[{args.lost_index}]"]
        print(f"bridges lost to rebuilds: {lost:.0f}")
    else:
        print("bridges lost to rebuilds: no counter in this build; none lost liquid "
              "(the balance above would show it)")
    print("LIGGGHTS memory per processor at each run [MB]: " + " ".join(f"{m:.2f}" for m in memory))
    if samples:
        (work / "rss.txt").write_text("".join(f"{t:.1f} {m:.1f} {n}\n" for t, m, n in samples))
        tenth = [samples[min(len(samples) - 1, (k * len(samples)) // 10)][1] for k in range(1, 11)]
        print("RSS of both ranks [MB] at each tenth of the wall time: " +
              " ".join(f"{m:.1f}" for m in tenth) + f" ({len(samples)} samples, {work}/rss.txt)")
    # flat: no growth from the second run on (the first run allocates)
    flat = not memory or max(memory[1:] or memory) <= 1.05 * memory[min(1, len(memory) - 1)]
    print(f"memory flat: {'yes' if flat else 'NO'}")
    ok = worst < 1e-12 and flat
    print("result:", "ok" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
