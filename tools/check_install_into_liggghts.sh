#!/usr/bin/env bash
# Non-CI check of the source-tree route (doc/source_tree_build.md) against a
# real LIGGGHTS-PUBLIC 3.8 tree: on a scratch copy of its src/ (the tree
# given is not modified), run tools/install_into_liggghts.sh, then the style
# generation `make auto` starts with (Make.sh style, Make.sh models), and
# check that LIGGGHTS' generated style headers name every style of the
# package, that LIGGGHTS' own list of pair_style gran combinations
# (style_contact_model.h) has none with cohesion liquid/bridge (the
# installed source_tree_registration.cpp registers those, with the package's
# pair loop), and that --uninstall removes every installed file. Nothing is
# compiled.
# Takes a few minutes (Make.sh models loops over 3888 model combinations in
# the shell).
#
# Usage: tools/check_install_into_liggghts.sh LIGGGHTS_DIR
#   LIGGGHTS_DIR   LIGGGHTS-PUBLIC (or its src/ folder), e.g. a clone of
#                  github.com/CFDEMproject/LIGGGHTS-PUBLIC
# Exit status 0 when every check passes.
set -euo pipefail

REPO_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
[ $# -eq 1 ] || { sed -n '2,16p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2; exit 2; }
if [ -f "$1/src/lammps.h" ]; then SRC="$1/src"; elif [ -f "$1/lammps.h" ]; then SRC="$1"
else echo "check_install_into_liggghts.sh: $1 has no src/lammps.h" >&2; exit 2; fi

SCRATCH="$(mktemp -d "${TMPDIR:-/tmp}/liggghts-install-check.XXXXXX")"
trap 'rm -rf "$SCRATCH"' EXIT
mkdir "$SCRATCH/src"
# the source files only (not Obj_* folders, executables or libraries of a build)
(cd "$SRC" && tar -cf - --exclude='./Obj_*' --exclude='./lmp_*' --exclude='*.so' \
     --exclude='*.a' .) | tar -xf - -C "$SCRATCH/src"
T="$SCRATCH/src"

FAILED=0
check() {  # description, command...
  local what="$1"; shift
  if "$@" >/dev/null 2>&1; then echo "  ok    $what"; else echo "  FAIL  $what"; FAILED=1; fi
}
has_line() { grep -qxF "$2" "$1"; }

echo "LIGGGHTS $(head -n 1 "$T/version_liggghts.txt" 2>/dev/null || echo '(no version file)') from $SRC"
"$REPO_ROOT/tools/install_into_liggghts.sh" "$T" >/dev/null
(cd "$T" && bash Make.sh style >/dev/null && bash Make.sh models >/dev/null)

for h in fix_liquid_bridge.h fix_wedge_periodic.h; do
  check "style_fix.h includes $h" has_line "$T/style_fix.h" "#include \"$h\""
done
for h in compute_liquid_atom.h compute_liquid_bridge_local.h; do
  check "style_compute.h includes $h" has_line "$T/style_compute.h" "#include \"$h\""
done
check "style_cohesion_model.h includes cohesion_model_liquid_bridge.h" \
  has_line "$T/style_cohesion_model.h" '#include "cohesion_model_liquid_bridge.h"'
# LIGGGHTS must not register the combinations itself (it would replace the
# package's loop at every start-up; source_tree_registration.cpp's
# static_assert stops the build then)
n=$(grep -c 'COHESION_LIQUID_BRIDGE' "$T/style_contact_model.h" || true)
check "style_contact_model.h has no combination with COHESION_LIQUID_BRIDGE (found $n)" \
  test "$n" -eq 0
for f in source_tree_registration.cpp granular_styles_liquid.h granular_pair_liquid.h; do
  check "$f installed (the pair loop's registration)" test -f "$T/$f"
done
check "Makefile.user adds the include paths" grep -q '^LMP_INC += -iquote\.\.' "$T/MAKE/Makefile.user"

# every style the CMake route registers (src/package_styles.cpp) is also in
# a style macro that Make.sh picks up
while read -r kind name; do
  case "$kind" in
    fix) check "FixStyle($name,...) in a header" grep -rqs "^FixStyle($name," "$T"/fix_*.h ;;
    compute) check "ComputeStyle($name,...) in a header" grep -rqs "^ComputeStyle($name," "$T"/compute_*.h ;;
  esac
done < <(sed -n '/kFixStyles\[\] = {/,/^};/s/.*{"\([^"]*\)", &create_fix.*/fix \1/p;
                 /kComputeStyles\[\] = {/,/^};/s/.*{"\([^"]*\)", &create_compute.*/compute \1/p' \
           "$REPO_ROOT/src/package_styles.cpp")

manifest=$(cat "$T/.liggghts-liquid-files")
"$REPO_ROOT/tools/install_into_liggghts.sh" --uninstall "$T" >/dev/null
left=0
for f in $manifest; do [ -e "$T/$f" ] && left=1; done
check "--uninstall removes every installed file" test "$left" -eq 0
check "no whitelist line with COHESION_LIQUID_BRIDGE after --uninstall" \
  bash -c "! grep -qs COHESION_LIQUID_BRIDGE '$T/style_contact_model_user.whitelist'"

if [ "$FAILED" = 0 ]; then echo "check_install_into_liggghts.sh: all checks passed"
else echo "check_install_into_liggghts.sh: some checks FAILED"; fi
exit "$FAILED"
