#!/bin/bash
# Packs a run that must span sittings into runs/NAME (runs/README.md), for runs/continue.sh
# or for the tools/paper_runs.sh mode that made it (unpacked into its OUT, the mode goes on
# from the restart file): the newer restart file of its shear that LIGGGHTS can read back
# (its step is checked and printed; a file still being written is skipped), the fix's
# liquid.txt, run.json, shear_start.in, packed.restart, the log, the screen's tail, the dumps
# (gzipped; every EVERY-th, 1 = all) and continue.vars (DECK and VARS for runs/continue.sh).
# usage: runs/pack.sh RUN_DIR NAME DECK "VARS" [EVERY]
#   e.g. runs/pack.sh /tmp/seeds/seed3 linear_seed3 split_bottom_linear.in \
#          "-var disp 8 -var seed 160481183 -var ins_seed 179424673 -var pressure 900 ..."
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
src="${1:?usage: runs/pack.sh RUN_DIR NAME DECK VARS [EVERY]}"
name="${2:?NAME}" deck="${3:?DECK}" vars="${4?VARS}" every="${5:-1}"
bin="$repo/build/liggghts-liquid"
[ -x "$bin" ] || { echo "runs/pack.sh: build first ($bin)" >&2; exit 2; }
restart_step() {  # file: its step, empty if LIGGGHTS cannot read it
  local d; d="$(mktemp -d)"
  printf 'read_restart %s\nprint "STEP $(step)"\n' "$1" > "$d/chk.in"
  (cd "$d" && "$bin" -in chk.in -log none 2>/dev/null | awk '/^STEP / {print $2}') || true
  rm -rf "$d"
}
restart="" step=""
for r in $(ls -t "$src"/shear.restart.[12] 2>/dev/null); do
  cp "$r" "/tmp/pack.$$.restart"  # a copy: the run may write the file again meanwhile
  step="$(restart_step "/tmp/pack.$$.restart")"
  if [ -n "$step" ]; then restart="$r"; break; fi
  echo "runs/pack.sh: $r cannot be read back (being written?), trying the other" >&2
done
[ -n "$restart" ] || { rm -f "/tmp/pack.$$.restart"; echo "runs/pack.sh: no readable restart in $src" >&2; exit 1; }
dst="$repo/runs/$name"
rm -rf "$dst"; mkdir -p "$dst"
gzip -c "/tmp/pack.$$.restart" > "$dst/shear.restart.gz"; rm -f "/tmp/pack.$$.restart"
for f in run.json liquid.txt shear_start.in log.liggghts; do [ -f "$src/$f" ] && cp "$src/$f" "$dst/"; done
[ -f "$src/packed.restart" ] && gzip -c "$src/packed.restart" > "$dst/packed.restart.gz"
[ -f "$src.screen" ] && tail -n 40 "$src.screen" > "$dst/screen_tail.txt"
k=0
for f in $(ls "$src" | grep -E '^atoms\.[0-9]+\.dump(\.gz)?$' | sort -t. -k2,2n); do
  s="${f#atoms.}"; s="${s%%.dump*}"
  # (dumps after the restart's step are written again when the run goes on)
  if [ "$s" -le "$step" ] && [ $((k % every)) -eq 0 ]; then
    for kind in atoms bridges; do
      g="$src/$kind.$s.dump"
      if [ -f "$g" ]; then gzip -c "$g" > "$dst/$kind.$s.dump.gz"
      elif [ -f "$g.gz" ]; then cp "$g.gz" "$dst/"; fi
    done
  fi
  k=$((k + 1))
done
printf 'DECK=%s\nVARS="%s"\n' "$deck" "$vars" > "$dst/continue.vars"
echo "$step" > "$dst/RESTART_STEP"
echo "runs/pack.sh: $src -> runs/$name: restart at step $step ($(du -sh "$dst" | cut -f1))"
