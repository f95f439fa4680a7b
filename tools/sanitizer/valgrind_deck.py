#!/usr/bin/env python3
"""Runs one LIGGGHTS deck under valgrind memcheck and judges the report.

Fails (exit 1) on any memory error (invalid read/write/free, use of
uninitialised values, overlapping copies, ...) not covered by Open MPI's own
suppression file, and on any leak allocated by our code: a leak whose first
frame outside the allocators (malloc/new, strdup, LIGGGHTS' Memory::smalloc
and friends) lies in the liggghts-liquid executable, i.e. in our styles or
in the LIGGGHTS templates they instantiate. Leaks allocated inside Open MPI,
hwloc, libevent or the system LIGGGHTS library are listed, not failed: they
are one-time allocations those libraries keep until exit.

Usage: valgrind_deck.py --exe build/liggghts-liquid --deck D.in --workdir W
                        [--supp F.supp ...] [--var name value ...]
"""
import argparse
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

ALLOCATORS = ("malloc", "calloc", "realloc", "strdup", "operator new", "__vasprintf",
              "__asprintf", "LAMMPS_NS::Memory::", "__gnu_cxx::new_allocator",
              "std::allocator", "std::__new_allocator", "aligned_alloc", "posix_memalign")


def frames(error):
    stack = error.find("stack")
    return [] if stack is None else [
        (f.findtext("fn") or "?", Path(f.findtext("obj") or "").name) for f in stack.iter("frame")]


def allocating_frame(stack):
    for fn, obj in stack:
        if obj.startswith("vgpreload") or any(fn.startswith(a) for a in ALLOCATORS):
            continue
        return fn, obj
    return "?", ""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", required=True)
    ap.add_argument("--deck", required=True)
    ap.add_argument("--workdir", required=True)
    ap.add_argument("--supp", action="append", default=[])
    ap.add_argument("--var", nargs=2, action="append", default=[])
    ap.add_argument("--timeout", type=float, default=1200)
    args = ap.parse_args()
    work = Path(args.workdir)
    work.mkdir(parents=True, exist_ok=True)
    xml = work / "memcheck.xml"
    exe_name = Path(args.exe).name
    cmd = ["valgrind", "--tool=memcheck", "--xml=yes", f"--xml-file={xml}", "--leak-check=full",
           "--show-leak-kinds=definite,indirect", "--track-origins=yes", "--num-callers=30"]
    cmd += [f"--suppressions={s}" for s in args.supp if Path(s).exists()]
    cmd += [args.exe, "-in", args.deck, "-log", "none", "-echo", "none", "-var", "dumpdir", str(work)]
    for name, value in args.var:
        cmd += ["-var", name, value]
    run = subprocess.run(cmd, cwd=work, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         text=True, errors="replace", timeout=args.timeout)
    (work / "output.txt").write_text(run.stdout)
    if run.returncode != 0:
        print(run.stdout[-3000:])
        print(f"FAIL: the deck exited with {run.returncode} under valgrind")
        return 1
    bad, foreign = [], []
    for error in ET.parse(xml).getroot().iter("error"):
        kind = error.findtext("kind")
        stack = frames(error)
        if kind.startswith("Leak_"):
            fn, obj = allocating_frame(stack)
            (bad if obj == exe_name else foreign).append((kind, error.findtext("xwhat/leakedbytes"),
                                                          fn, obj, stack))
        else:
            bad.append((kind, error.findtext("what") or "", *allocating_frame(stack), stack))
    for kind, what, fn, obj, _ in foreign:
        print(f"not ours: {kind} {what} bytes from {fn} ({obj or 'unloaded plugin'})")
    for kind, what, fn, obj, stack in bad:
        print(f"OURS: {kind} {what} at {fn} ({obj})")
        for f in stack[:12]:
            print("      ", *f)
    print(f"{len(bad)} memory errors or leaks of our code, {len(foreign)} leaks of the libraries "
          f"(report: {xml})")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
