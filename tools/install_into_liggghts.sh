#!/usr/bin/env bash
# Install the liquid-bridge package into a LIGGGHTS-PUBLIC 3.8 source tree, so
# that LIGGGHTS' own build (`make auto` in LIGGGHTS-PUBLIC/src) compiles it
# into its executable: the style generation (Make.sh) picks up
# FixStyle(liquid/bridge,...), ComputeStyle(liquid/atom,...),
# ComputeStyle(liquid/bridge/local,...) and COHESION_MODEL(...,liquid/bridge,42)
# from the headers; the pair_style gran combinations of the cohesion model are
# registered, with the package's pair loop, by the installed
# source_tree_registration.cpp (and must therefore stay out of LIGGGHTS'
# whitelists: the script removes them from src/style_contact_model_user.whitelist,
# where earlier versions of it put them).
#
# Usage: tools/install_into_liggghts.sh [options] LIGGGHTS_DIR
#   LIGGGHTS_DIR        LIGGGHTS-PUBLIC (or its src/ folder)
#   --link              symbolic links to this repository instead of copies
#                       (edits here are seen by the next `make auto`)
#   --eigen DIR         Eigen 3 headers (default: pkg-config eigen3, else
#                       /usr/include/eigen3)
#   --no-makefile-user  do not add the include paths to src/MAKE/Makefile.user
#                       (add -iquote.. -I<eigen> to LMP_INC, or to CCFLAGS of
#                       src/MAKE/Makefile.<machine>, yourself)
#   --force             install into a LIGGGHTS other than 3.8.x
#   --uninstall         remove what an earlier run installed
#   --dry-run           print what would be done
#
# Nothing of LIGGGHTS is modified except: the package's files are added to
# src/ (listed in src/.liggghts-liquid-files, refused if a LIGGGHTS file of
# the same name exists), and a marked block is added to src/MAKE/Makefile.user.
# --uninstall undoes both (and, as every install does first, removes the
# COHESION_LIQUID_BRIDGE lines an earlier version of this script added to
# src/style_contact_model_user.whitelist). See doc/source_tree_build.md.
set -euo pipefail

REPO_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SRC_OURS="$REPO_ROOT/src"
MODE=copy EIGEN="" MAKEFILE_USER=yes FORCE=no UNINSTALL=no DRY=no TARGET=""

usage() { awk 'NR > 1 && /^#/ {sub(/^# ?/, ""); print; next} NR > 1 {exit}' "${BASH_SOURCE[0]}"; }
die() { echo "install_into_liggghts.sh: error: $*" >&2; exit 1; }
say() { echo "install_into_liggghts.sh: $*"; }
run() { if [ "$DRY" = yes ]; then echo "  $*"; else "$@"; fi; }

while [ $# -gt 0 ]; do
  case "$1" in
    --link) MODE=link ;;
    --eigen) [ $# -ge 2 ] || die "--eigen needs a folder"; EIGEN="$2"; shift ;;
    --no-makefile-user) MAKEFILE_USER=no ;;
    --force) FORCE=yes ;;
    --uninstall) UNINSTALL=yes ;;
    --dry-run) DRY=yes ;;
    -h|--help) usage; exit 0 ;;
    -*) die "unknown option $1 (see --help)" ;;
    *) [ -z "$TARGET" ] || die "one LIGGGHTS folder only"; TARGET="$1" ;;
  esac
  shift
done
[ -n "$TARGET" ] || { usage >&2; exit 2; }

# --- the LIGGGHTS src folder and its version ---------------------------------
if [ -f "$TARGET/src/lammps.h" ]; then LSRC="$(cd "$TARGET/src" && pwd)"
elif [ -f "$TARGET/lammps.h" ]; then LSRC="$(cd "$TARGET" && pwd)"
else die "$TARGET is not a LIGGGHTS source tree (no src/lammps.h)"; fi
[ -f "$LSRC/Make.sh" ] && [ -f "$LSRC/granular_styles.h" ] ||
  die "$LSRC has no Make.sh / granular_styles.h: not a LIGGGHTS 3.x source tree"
VERSION="$(head -n 1 "$LSRC/version_liggghts.txt" 2>/dev/null || echo unknown)"
case "$VERSION" in
  3.8|3.8.*) ;;
  *) if [ "$FORCE" = yes ]; then say "warning: LIGGGHTS $VERSION, not 3.8.x (--force)"
     else die "LIGGGHTS $VERSION in $LSRC; the package is written for 3.8.x (--force to try anyway)"; fi ;;
esac

MANIFEST="$LSRC/.liggghts-liquid-files"
WHITELIST="$LSRC/style_contact_model_user.whitelist"
MAKEUSER="$LSRC/MAKE/Makefile.user"
BEGIN_MARK="# >>> liggghts-liquid (tools/install_into_liggghts.sh) >>>"
END_MARK="# <<< liggghts-liquid <<<"

# The pair_style gran combinations of cohesion liquid/bridge are registered
# by source_tree_registration.cpp (the list: src/granular_styles_liquid.h, shared
# with the CMake route) with the package's own pair loop. LIGGGHTS registers
# the combinations of its whitelists in every LAMMPS constructor, over any
# entry of the same hash code, so ours must not be in any whitelist (Make.sh
# leaves them out by itself: 3888 combinations > its limit of 1200, and only
# small model IDs are kept). Earlier versions of this script whitelisted
# them in the user whitelist: such lines are removed.
OUR_WHITELIST_MARK="COHESION_LIQUID_BRIDGE"

remove_block() {  # file: drop the lines between the markers (inclusive)
  [ -f "$1" ] || return 0
  if grep -qF "$BEGIN_MARK" "$1"; then
    run sed -i "\\|^$BEGIN_MARK\$|,\\|^$END_MARK\$|d" "$1"
  fi
}

uninstall() {
  if [ -f "$MANIFEST" ]; then
    while read -r f; do
      [ -n "$f" ] && run rm -f "$LSRC/$f"
    done < "$MANIFEST"
    [ -d "$LSRC/capillary" ] && run rmdir --ignore-fail-on-non-empty "$LSRC/capillary"
    run rm -f "$MANIFEST"
  fi
  if [ -f "$WHITELIST" ] && grep -q "$OUR_WHITELIST_MARK" "$WHITELIST"; then
    run sed -i "/$OUR_WHITELIST_MARK/d" "$WHITELIST"
  fi
  remove_block "$MAKEUSER"
  # (the style_*.h files are regenerated by every make auto from the headers
  # and whitelists present)
}

if [ "$UNINSTALL" = yes ]; then
  uninstall
  say "removed the liquid-bridge package from $LSRC; run make auto again"
  exit 0
fi

# --- the files -----------------------------------------------------------------
# Styles and their helpers, flat in src/ as LIGGGHTS keeps its own; not
# main.cpp (LIGGGHTS has its own) nor package_styles.* (the CMake route's
# start-up registration; here Make.sh's style headers do that, and
# source_tree_registration.cpp for the pair_style gran combinations).
# src/capillary/ (the LIGGGHTS-free physics) keeps its folder for its
# headers, because the sources include "capillary/..."; LIGGGHTS' Makefile
# compiles src/*.cpp only, so each capillary/*.cpp goes to src/ as
# liquid_capillary_*.cpp (the same file: its includes name "capillary/...").
declare -a FILES=()
for f in "$SRC_OURS"/*.h "$SRC_OURS"/*.cpp; do
  case "$(basename "$f")" in main.cpp|package_styles.cpp|package_styles.h) continue ;; esac
  FILES+=("$(basename "$f")")
done
for f in "$SRC_OURS"/capillary/*.h; do
  FILES+=("capillary/$(basename "$f")")
done
declare -a CAPILLARY_SOURCES=()
for f in "$SRC_OURS"/capillary/*.cpp; do
  CAPILLARY_SOURCES+=("$(basename "$f")")
done

# A file of that name that we did not install is LIGGGHTS': never overwrite it.
declare -A OURS=()
if [ -f "$MANIFEST" ]; then while read -r f; do OURS["$f"]=1; done < "$MANIFEST"; fi
for f in "${FILES[@]}" "${CAPILLARY_SOURCES[@]/#/liquid_capillary_}"; do
  if [ -e "$LSRC/$f" ] || [ -L "$LSRC/$f" ]; then
    [ -n "${OURS[$f]:-}" ] || die "$LSRC/$f exists and is not from an earlier install: not overwriting it"
  fi
done

if [ -z "$EIGEN" ]; then
  EIGEN="$(pkg-config --cflags-only-I eigen3 2>/dev/null | sed 's/^-I//; s/ .*//' || true)"
  [ -n "$EIGEN" ] || EIGEN=/usr/include/eigen3
fi
[ -f "$EIGEN/Eigen/Dense" ] || die "no Eigen 3 headers in '$EIGEN' (apt-get install libeigen3-dev, or --eigen DIR)"

say "installing into $LSRC (LIGGGHTS $VERSION), ${MODE}ing ${#FILES[@]} files"
uninstall >/dev/null  # a clean slate: files of an earlier install, whitelist lines, Makefile block
run mkdir -p "$LSRC/capillary"
: > "$MANIFEST.tmp"
for f in "${FILES[@]}"; do
  if [ "$MODE" = link ]; then run ln -s "$SRC_OURS/$f" "$LSRC/$f"
  else run cp "$SRC_OURS/$f" "$LSRC/$f"; fi
  echo "$f" >> "$MANIFEST.tmp"
done
for f in "${CAPILLARY_SOURCES[@]}"; do
  if [ "$MODE" = link ]; then run ln -s "$SRC_OURS/capillary/$f" "$LSRC/liquid_capillary_$f"
  else run cp "$SRC_OURS/capillary/$f" "$LSRC/liquid_capillary_$f"; fi
  echo "liquid_capillary_$f" >> "$MANIFEST.tmp"
done
if [ "$DRY" = yes ]; then rm -f "$MANIFEST.tmp"; else mv "$MANIFEST.tmp" "$MANIFEST"; fi

# LIGGGHTS' other whitelists are not ours to edit: a combination of this
# cohesion model in one of them would stop the build of
# source_tree_registration.cpp (its static_assert), so say so now.
for wl in "$LSRC/style_contact_model.whitelist" "$LSRC/style_contact_model_autoExamples.whitelist"; do
  if [ -f "$wl" ] && grep -q "$OUR_WHITELIST_MARK" "$wl"; then
    say "warning: $wl lists combinations with $OUR_WHITELIST_MARK; remove those lines" \
        "(LIGGGHTS would register its own pair loop over the package's; the build stops at" \
        "source_tree_registration.cpp until they are gone)"
  fi
done

# Makefile.auto compiles in src/Obj_auto/ (sources found as ../*.cpp):
# -iquote.. lets the capillary headers' own includes ("capillary/bridge.h")
# resolve in src/, and Eigen is for src/capillary/young_laplace.cpp. LMP_INC
# goes into every compile line. Makefile.user is made by the first
# `make auto` from Makefile.user_default (without its 10-line header); do
# the same if it is missing.
if [ "$MAKEFILE_USER" = yes ]; then
  if [ ! -f "$MAKEUSER" ]; then
    run sh -c "tail -n +11 '$LSRC/MAKE/Makefile.user_default' > '$MAKEUSER'"
  fi
  if [ "$DRY" = yes ]; then echo "  append to $MAKEUSER: LMP_INC += -iquote.. -I$EIGEN"
  else
    printf '%s\n# the liquid-bridge package: its capillary/ headers, Eigen 3\nLMP_INC += -iquote.. -I%s\n%s\n' \
      "$BEGIN_MARK" "$EIGEN" "$END_MARK" >> "$MAKEUSER"
  fi
fi

cat <<EOF
install_into_liggghts.sh: done. Next:
    cd $LSRC && make auto          # LIGGGHTS' build; needs a C++17 compiler (Makefile.auto picks -std=c++17)
                                   # without VTK headers: USE_VTK = "OFF" in MAKE/Makefile.user first
    ./lmp_auto -h | grep -A3 'Cohesion models\\|Fix styles\\|Compute styles'   # lists liquid/bridge ...
The executable is LIGGGHTS itself (lmp_auto) with the package's styles; use it
as liggghts-liquid. Undo with: $0 --uninstall $TARGET
EOF
