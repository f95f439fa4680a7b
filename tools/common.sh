# Shared by tools/test.sh and tools/demo.sh: install what is missing, build.
# Sourced, not run. Works as root on a fresh Debian 12 (apt-get) and as a
# normal user on a prepared machine (it then only checks and builds).

REPO_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$REPO_ROOT/build}"
JOBS="${JOBS:-$(nproc 2>/dev/null || echo 2)}"

# Debian packages the package needs to build, test and post-process.
LIQUID_DEBS=(
  build-essential cmake pkg-config
  liggghts libliggghts-dev
  libopenmpi-dev openmpi-bin
  libeigen3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-numpy python3-matplotlib python3-scipy python3-pytest python3-tqdm
)
# Only for tools/test.sh --sanitize: libFuzzer (clang), valgrind memcheck.
LIQUID_SANITIZE_DEBS=(clang-14 libclang-rt-14-dev valgrind)

log() { printf '[%s] %s\n' "$(date +%H:%M:%S)" "$*"; }

install_missing_packages() {
  local missing=()
  for p in "${LIQUID_DEBS[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ "$(id -u)" -ne 0 ]; then
    log "missing Debian packages: ${missing[*]}"
    log "install them (as root: apt-get install ${missing[*]}) and run again"
    return 1
  fi
  log "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# The python3 with Debian's numpy/matplotlib: the first python3 on PATH may be
# a separate interpreter without them.
find_system_python() {
  for py in /usr/bin/python3 "$(command -v python3 2>/dev/null)"; do
    [ -x "$py" ] || continue
    if "$py" -c 'import numpy, matplotlib' >/dev/null 2>&1; then
      echo "$py"; return 0
    fi
  done
  echo /usr/bin/python3
}

# Open MPI refuses root without these; CI runs as root on 2 cores.
setup_mpi_env() {
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  export OMPI_MCA_rmaps_base_oversubscribe=1
  export OMPI_MCA_btl_vader_single_copy_mechanism=none
  # No binding of ranks to cores: Open MPI binds every mpirun's rank 0 to
  # core 0, so two single-rank runs started side by side (paper_runs.sh,
  # ctest -j, a run next to the tests) would share one core and leave the
  # other idle (seen: two sector runs at 47 % of a core each). The kernel
  # spreads unbound processes over the cores.
  export OMPI_MCA_hwloc_base_binding_policy="${OMPI_MCA_hwloc_base_binding_policy:-none}"
}

# mpirun that never reads the caller's standard input. Open MPI forwards its stdin
# to rank 0, so a run started inside a `while read` loop would swallow the loop's
# remaining lines and end the loop after its first run.
run_mpi() { mpirun "$@" < /dev/null; }

# Runs "$@" in the background once fewer than MAX jobs of this shell are running
# (waits for one to end first); the caller waits for the rest. A job's failure is
# the job's to report (log it); the pool goes on.
in_pool() {  # MAX command [args...]
  local max="$1"; shift
  while [ "$(jobs -rp | wc -l)" -ge "$max" ]; do wait -n || true; done
  "$@" < /dev/null &
}

configure_and_build() {
  log "configuring in $BUILD_DIR"
  cmake -S "$REPO_ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release \
        -DPython3_EXECUTABLE="$(find_system_python)" "$@" >"$BUILD_DIR/configure.log" 2>&1 \
    || { cat "$BUILD_DIR/configure.log"; return 1; }
  log "building with $JOBS jobs"
  cmake --build "$BUILD_DIR" -j "$JOBS"
}

# Run-time options of AddressSanitizer / UndefinedBehaviorSanitizer for the
# sanitizer build (tools/test.sh --sanitize; doc/testing.md): stop at the
# first report, and leave leak checking to LeakSanitizer with the
# suppressions of tools/sanitizer/lsan.supp (Open MPI and LIGGGHTS keep
# allocations alive until exit that are not ours).
setup_sanitizer_env() {
  local supp="$REPO_ROOT/tools/sanitizer"
  export ASAN_OPTIONS="abort_on_error=0:halt_on_error=1:detect_leaks=1:detect_odr_violation=0:exitcode=86${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
  export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$supp/ubsan.supp${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
}

# The set-up every tool starts with: packages, MPI environment, build
# (arguments: extra cmake options).
prepare_build() {
  install_missing_packages
  setup_mpi_env
  mkdir -p "$BUILD_DIR"
  configure_and_build "$@"
}
