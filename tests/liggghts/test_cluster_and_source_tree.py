"""Issue 10: the cluster routes, without a cluster or a LIGGGHTS source tree.

- tools/cluster/*.slurm + chain.sh: the restart chain, driven by stand-ins
  for sbatch, scancel and LIGGGHTS (shell scripts that record their calls and
  play a job killed at the wall-time limit, a restart file cut short, the
  end of the run).
- tools/install_into_liggghts.sh on a minimal tree with the files the script
  looks at: what is installed (among it source_tree_registration.cpp, which
  registers the pair_style gran combinations with the package's pair loop)
  and added to Makefile.user, that nothing is whitelisted (and an earlier
  install's whitelist lines are removed), that a LIGGGHTS file is never
  overwritten, that a version other than 3.8 is refused, and that
  --uninstall restores the tree exactly.
- src/source_tree_registration.cpp compiled (syntax only) against the
  LIGGGHTS headers of the CMake build: it builds with a style_contact_model.h
  without our combinations, and stops with its message when LIGGGHTS lists
  one (LIGGGHTS would then register its own loop over the package's).
- src/cmake/LIGGGHTS.cmake's version check on stand-in trees (3.8.0 accepted,
  3.7.0 refused with a clear message, the version found in the library
  string when there is no version file).
The real LIGGGHTS-PUBLIC 3.8 check (Make.sh's style generation, compiling
the package's sources against the tree) is described in the README.
"""
import filecmp
import os
import shutil
import stat
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
CIRCULAR = REPO / "tools" / "cluster" / "split_bottom_circular.slurm"
SECTOR = REPO / "tools" / "cluster" / "split_bottom_sector.slurm"
INSTALL = REPO / "tools" / "install_into_liggghts.sh"


def executable(path, text):
    path.write_text(text)
    path.chmod(path.stat().st_mode | stat.S_IXUSR)
    return path


FAKE_LIGGGHTS = r"""#!/bin/bash
# stand-in for LIGGGHTS: records its -var words, plays the job's scenario
out="" from="" restart=""
while [ $# -gt 0 ]; do
  if [ "$1" = -var ]; then
    case "$2" in outdir) out="$3" ;; from) from="$3" ;; restart_file) restart="$3" ;; esac
    shift 3
  else shift; fi
done
echo "from=$from restart=$(basename "$restart")" >> "$out/calls.txt"
job=$(wc -l < "$out/calls.txt")
scenario=$(sed -n "${job}p" "$out/scenario.txt")
log="$out/log.liggghts"
if [ -n "$restart" ] && grep -q corrupt "$restart"; then
  echo "ERROR: Invalid flag in header section of restart file" > "$log"; exit 1
fi
echo "Step Atoms" > "$log"
case "$scenario" in
  killed)   echo "state $job" > "$out/shear.restart.1"; sleep 1
            echo "state $job" > "$out/shear.restart.2"; exit 143 ;;
  cut)      echo "state $job" > "$out/shear.restart.1"; sleep 1
            echo "corrupt" > "$out/shear.restart.2"; exit 143 ;;
  finish)   echo done > "$out/split_bottom_circular.restart"; exit 0 ;;
esac
"""


@pytest.fixture
def slurm_env(tmp_path):
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    executable(bin_dir / "sbatch", '#!/bin/bash\necho "$@" >> "%s/sbatch.txt"\necho 4242\n' % tmp_path)
    executable(bin_dir / "scancel", '#!/bin/bash\necho "$@" >> "%s/scancel.txt"\n' % tmp_path)
    fake = executable(tmp_path / "fake_liggghts", FAKE_LIGGGHTS)
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    env = dict(os.environ, PATH="%s:%s" % (bin_dir, os.environ["PATH"]), REPO_ROOT=str(REPO),
               RUN_DIR=str(run_dir), LIGGGHTS_EXE=str(fake), MPI_LAUNCH="env",
               SLURM_JOB_ID="1000", SLURM_NTASKS="64")
    return env, run_dir, tmp_path


def job(env, script=CIRCULAR):
    return subprocess.run(["bash", str(script)], env=env, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, timeout=60)


def test_circular_chain_continues_from_the_newest_restart_and_ends(slurm_env):
    env, run_dir, tmp = slurm_env
    (run_dir / "scenario.txt").write_text("killed\nfinish\n")
    first = job(env)
    assert first.returncode == 143, first.stdout
    assert "starting the deck from scratch" in first.stdout
    assert (tmp / "sbatch.txt").read_text().split() == [
        "--parsable", "--dependency=afterany:1000", str(CIRCULAR)]
    second = job(env)
    assert second.returncode == 0, second.stdout
    calls = (run_dir / "calls.txt").read_text().splitlines()
    assert calls == ["from=fill restart=", "from=continue restart=shear.restart.2"]
    assert "run finished" in second.stdout
    assert (tmp / "scancel.txt").read_text().split() == ["4242"]  # the pending successor
    third = job(env)  # a successor that started anyway: ends the chain at once
    assert third.returncode == 0 and "nothing to do" in third.stdout
    assert len((run_dir / "calls.txt").read_text().splitlines()) == 2
    assert len((tmp / "sbatch.txt").read_text().splitlines()) == 2
    # the first job's log was kept when the second started
    assert len(list(run_dir.glob("log.liggghts.*"))) == 1


def test_chain_falls_back_to_the_older_restart_when_the_newest_is_cut(slurm_env):
    env, run_dir, _tmp = slurm_env
    (run_dir / "scenario.txt").write_text("cut\nunused\nfinish\n")
    assert job(env).returncode == 143
    second = job(env)
    assert second.returncode == 0, second.stdout
    assert "trying the other restart file" in second.stdout
    calls = (run_dir / "calls.txt").read_text().splitlines()
    assert calls[1:] == ["from=continue restart=shear.restart.2",
                         "from=continue restart=shear.restart.1"]


def test_chain_stops_after_chain_max_jobs(slurm_env):
    env, run_dir, _tmp = slurm_env
    (run_dir / "scenario.txt").write_text("killed\n" * 5)
    env = dict(env, CHAIN_MAX="2")
    assert job(env).returncode == 143
    assert job(env).returncode == 143
    third = job(env)
    assert third.returncode == 1 and "more than CHAIN_MAX=2" in third.stdout


def recording(env, run_dir, tmp, **extra):
    """env whose LIGGGHTS stand-in also records its command line in run_dir/argv.txt."""
    recorder = executable(tmp / "recorder", '#!/bin/bash\necho "$@" >> "%s/argv.txt"\nexec %s "$@"\n'
                          % (run_dir, tmp / "fake_liggghts"))
    return dict(env, LIGGGHTS_EXE=str(recorder), **extra)


def recorded_calls(run_dir, deck):
    """The -var pairs of each recorded call, after checking that it ran `deck`."""
    calls = []
    for line in (run_dir / "argv.txt").read_text().splitlines():
        words = line.split()
        assert words[:2] == ["-in", str(REPO / "input_scripts" / deck)]
        calls.append({words[k + 1]: words[k + 2] for k in range(len(words)) if words[k] == "-var"})
    return calls


def test_chain_passes_the_same_deck_variables_every_time(slurm_env):
    env, run_dir, tmp = slurm_env
    env = recording(env, run_dir, tmp, MODEL="suction", TURNS="3")
    (run_dir / "scenario.txt").write_text("killed\nfinish\n")
    job(env)
    job(env)
    calls = recorded_calls(run_dir, "split_bottom_circular.in")
    assert len(calls) == 2
    for pairs in calls:
        assert pairs["model"] == "suction" and pairs["turns"] == "3" and pairs["scale"] == "1"
        assert pairs["nrestart"] == "160" and pairs["outdir"] == str(run_dir)
    assert "--oversubscribe" not in (run_dir / "argv.txt").read_text()


def test_sector_script_refuses_a_missing_deck(slurm_env):
    env, run_dir, tmp = slurm_env
    env = dict(env, DECK=str(tmp / "no_such_deck.in"))
    run = job(env, SECTOR)
    assert run.returncode == 1
    assert "does not exist" in run.stdout
    assert not (tmp / "sbatch.txt").exists()


@pytest.mark.parametrize("setting, expect", [("fast", {"youngs": "1e6", "period": "37.5"}), ("paper", {})])
def test_sector_script_runs_the_sector_deck_with_its_setting_and_seeds(slurm_env, setting, expect):
    """The sector deck, the fast setting of the README's runs or the deck's defaults, the
    seeds of the environment, dumps every 0.5 turn; the same words in every job."""
    env, run_dir, tmp = slurm_env
    env = recording(env, run_dir, tmp, SETTING=setting, SEED="32452843", INS_SEED="86028121",
                    FINAL_RESTART=str(run_dir / "split_bottom_circular.restart"))
    (run_dir / "scenario.txt").write_text("killed\nfinish\n")
    assert job(env, SECTOR).returncode == 143
    assert job(env, SECTOR).returncode == 0
    calls = recorded_calls(run_dir, "split_bottom_sector.in")
    assert len(calls) == 2
    for pairs in calls:
        assert pairs["model"] == "migration" and pairs["turns"] == "8" and pairs["ndumps"] == "16"
        assert pairs["seed"] == "32452843" and pairs["ins_seed"] == "86028121" and pairs["nrestart"] == "80"
        for key in ("youngs", "period"):
            assert pairs.get(key) == expect.get(key)
    bad = job(dict(env, SETTING="slow"), SECTOR)
    assert bad.returncode == 1 and "fast or paper" in bad.stdout


@pytest.mark.parametrize("script", [CIRCULAR, SECTOR, REPO / "tools" / "cluster" / "chain.sh",
                                    INSTALL, REPO / "tools" / "demo.sh"])
def test_scripts_parse(script):
    assert subprocess.run(["bash", "-n", str(script)]).returncode == 0


# --- tools/install_into_liggghts.sh ---------------------------------------------

def stand_in_tree(root, version="3.8.0"):
    src = root / "src"
    (src / "MAKE").mkdir(parents=True)
    for name in ("lammps.h", "Make.sh", "granular_styles.h", "main.cpp", "fix_nve.h"):
        (src / name).write_text("// LIGGGHTS file %s\n" % name)
    (src / "version_liggghts.txt").write_text(version + "\n")
    (src / "MAKE" / "Makefile.user_default").write_text(
        "".join("# header line %d\n" % k for k in range(1, 11)) + "USE_MPI = \"ON\"\n")
    (src / "style_contact_model_user.whitelist").write_text(
        "GRAN_MODEL(HERTZ, TANGENTIAL_HISTORY, COHESION_SJKR, ROLLING_OFF, SURFACE_DEFAULT)\n")
    return src


def snapshot(src):
    return {str(p.relative_to(src)): p.read_bytes() for p in sorted(src.rglob("*")) if p.is_file()}


def install(*args):
    return subprocess.run(["bash", str(INSTALL), *map(str, args)], stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, timeout=60)


@pytest.mark.parametrize("mode", ["copy", "link"])
def test_install_and_uninstall(tmp_path, mode):
    src = stand_in_tree(tmp_path / "LIGGGHTS-PUBLIC")
    before = snapshot(src)
    args = ["--link"] if mode == "link" else []
    run = install(*args, tmp_path / "LIGGGHTS-PUBLIC")
    assert run.returncode == 0, run.stdout
    # the styles and their helpers, flat; not our main.cpp nor the CMake route's registration
    assert (src / "main.cpp").read_text() == "// LIGGGHTS file main.cpp\n"
    assert not (src / "package_styles.cpp").exists()
    for name in ("fix_liquid_bridge.cpp", "fix_liquid_bridge.h", "compute_liquid_atom.h",
                 "compute_liquid_bridge_local.cpp", "cohesion_model_liquid_bridge.h",
                 "liquid_bridge_contact.cpp", "capillary/willett.h", "capillary/bridge.h",
                 # the pair loop and its registration for the source tree (static initialiser)
                 "granular_pair_liquid.h", "granular_styles_liquid.h", "source_tree_registration.cpp"):
        assert filecmp.cmp(src / name, REPO / "src" / name, shallow=False), name
        assert (src / name).is_symlink() == (mode == "link")
    # each capillary source flat in src/ (LIGGGHTS compiles src/*.cpp), the headers in capillary/
    flat = sorted(p.name for p in src.glob("liquid_capillary_*.cpp"))
    sources = sorted((REPO / "src" / "capillary").glob("*.cpp"))
    assert flat == ["liquid_capillary_" + p.name for p in sources]
    for p in sources:
        assert filecmp.cmp(src / ("liquid_capillary_" + p.name), p, shallow=False)
    assert not list((src / "capillary").glob("*.cpp"))
    # the style macros LIGGGHTS' Make.sh greps for
    assert "FixStyle(liquid/bridge,FixLiquidBridge)" in (src / "fix_liquid_bridge.h").read_text()
    assert "ComputeStyle(liquid/atom,ComputeLiquidAtom)" in (src / "compute_liquid_atom.h").read_text()
    assert "ComputeStyle(liquid/bridge/local,ComputeLiquidBridgeLocal)" in \
        (src / "compute_liquid_bridge_local.h").read_text()
    assert any(l.startswith("COHESION_MODEL(COHESION_LIQUID_BRIDGE,liquid/bridge,")
               for l in (src / "cohesion_model_liquid_bridge.h").read_text().splitlines())
    # nothing whitelisted (source_tree_registration.cpp registers the combinations;
    # a whitelisted one would be registered again by LIGGGHTS, with its own loop)
    manifest = (src / ".liggghts-liquid-files").read_text().splitlines()
    assert "source_tree_registration.cpp" in manifest and "granular_styles_liquid.h" in manifest
    assert (src / "style_contact_model_user.whitelist").read_text() == \
        "GRAN_MODEL(HERTZ, TANGENTIAL_HISTORY, COHESION_SJKR, ROLLING_OFF, SURFACE_DEFAULT)\n"
    # Eigen for the capillary library, in a Makefile.user made as make auto makes it
    user = (src / "MAKE" / "Makefile.user").read_text()
    assert user.startswith('USE_MPI = "ON"\n') and "LMP_INC += -iquote.. -I" in user
    # installing again replaces, never duplicates
    assert install(*args, tmp_path / "LIGGGHTS-PUBLIC").returncode == 0
    assert "COHESION_LIQUID_BRIDGE" not in (src / "style_contact_model_user.whitelist").read_text()
    assert (src / "MAKE" / "Makefile.user").read_text().count("liggghts-liquid (tools") == 1
    assert (src / ".liggghts-liquid-files").read_text().splitlines() == manifest
    # uninstall: the tree as before (Makefile.user stays, without our block)
    run = install("--uninstall", tmp_path / "LIGGGHTS-PUBLIC")
    assert run.returncode == 0, run.stdout
    after = snapshot(src)
    assert after.pop("MAKE/Makefile.user") == b'USE_MPI = "ON"\n'
    assert after == before
    assert not (src / "capillary").exists()


EARLIER_INSTALL_LINES = "".join(
    "GRAN_MODEL(%s, %s, COHESION_LIQUID_BRIDGE, %s, SURFACE_DEFAULT)\n" % (n, t, r)
    for n in ("HOOKE", "HERTZ") for t in ("TANGENTIAL_HISTORY", "TANGENTIAL_NO_HISTORY")
    for r in ("ROLLING_OFF", "ROLLING_EPSD2", "ROLLING_CDT"))


@pytest.mark.parametrize("action", [[], ["--uninstall"]])
def test_install_removes_the_whitelist_lines_of_an_earlier_install(tmp_path, action):
    """Earlier versions of the script whitelisted the 12 combinations: with them LIGGGHTS
    registers its own loop over the package's at every start-up. An install (or an
    uninstall) removes exactly those lines; the user's own line stays."""
    src = stand_in_tree(tmp_path / "L")
    whitelist = src / "style_contact_model_user.whitelist"
    user_line = whitelist.read_text()
    whitelist.write_text(user_line + EARLIER_INSTALL_LINES)
    run = install(*action, tmp_path / "L")
    assert run.returncode == 0, run.stdout
    assert whitelist.read_text() == user_line


def test_install_warns_about_our_combinations_in_liggghts_whitelists(tmp_path):
    """A combination of ours in LIGGGHTS' generated or examples whitelist (not the script's
    to edit) is named at install time; the build would stop at the static_assert."""
    src = stand_in_tree(tmp_path / "L")
    (src / "style_contact_model_autoExamples.whitelist").write_text(EARLIER_INSTALL_LINES[:90] + "\n")
    run = install(tmp_path / "L")
    assert run.returncode == 0, run.stdout
    assert "warning: %s lists combinations with COHESION_LIQUID_BRIDGE" % (
        src / "style_contact_model_autoExamples.whitelist") in run.stdout
    (src / "style_contact_model_autoExamples.whitelist").unlink()
    assert "warning" not in install(tmp_path / "L").stdout


def cmake_build_flags():
    """The compile flags of the CMake build's style library (its LIGGGHTS headers and
    generated model headers), or None without a build."""
    exe = os.environ.get("LIQUID_EXE")
    flags = Path(exe).parent / "src" / "CMakeFiles" / "liquid_styles.dir" / "flags.make" if exe else None
    if not flags or not flags.is_file():
        return None
    words = {}
    for line in flags.read_text().splitlines():
        if " = " in line and not line.startswith("#"):
            key, value = line.split(" = ", 1)
            words[key.strip()] = value.split()
    return words.get("CXX_DEFINES", []) + words.get("CXX_INCLUDES", []) + words.get("CXX_FLAGS", [])


@pytest.mark.skipif(cmake_build_flags() is None or shutil.which("g++") is None,
                    reason="needs the CMake build (LIQUID_EXE) and g++")
@pytest.mark.parametrize("listed", [False, True])
def test_source_tree_registration_compiles_and_refuses_listed_combinations(tmp_path, listed):
    """source_tree_registration.cpp against LIGGGHTS' headers, with a stand-in for the
    style_contact_model.h that Make.sh generates: LIGGGHTS' own combinations only, or one
    of ours among them."""
    style = tmp_path / "style_contact_model.h"
    lines = "GRAN_MODEL(HERTZ, TANGENTIAL_HISTORY, COHESION_OFF, ROLLING_OFF, SURFACE_DEFAULT)\n"
    if listed:
        lines += "GRAN_MODEL(HOOKE, TANGENTIAL_HISTORY, COHESION_LIQUID_BRIDGE, ROLLING_CDT, SURFACE_DEFAULT)\n"
    style.write_text(lines)
    run = subprocess.run(["g++", "-fsyntax-only", "-isystem", str(tmp_path), *cmake_build_flags(),
                          "-Werror", str(REPO / "src" / "source_tree_registration.cpp")],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)
    if listed:
        assert run.returncode != 0
        assert "style_contact_model.h lists combinations with COHESION_LIQUID_BRIDGE" in run.stdout
    else:
        assert run.returncode == 0, run.stdout


def test_install_never_overwrites_a_liggghts_file(tmp_path):
    src = stand_in_tree(tmp_path / "L")
    (src / "fix_liquid_bridge.h").write_text("// a LIGGGHTS file of that name\n")
    run = install(tmp_path / "L")
    assert run.returncode == 1
    assert "exists and is not from an earlier install" in run.stdout
    assert (src / "fix_liquid_bridge.h").read_text() == "// a LIGGGHTS file of that name\n"
    assert not (src / "fix_liquid_bridge.cpp").exists()


def test_install_checks_the_version(tmp_path):
    stand_in_tree(tmp_path / "L", version="3.7.1")
    run = install(tmp_path / "L")
    assert run.returncode == 1 and "LIGGGHTS 3.7.1" in run.stdout and "3.8.x" in run.stdout
    assert install("--force", tmp_path / "L").returncode == 0
    run = install(tmp_path / "nothing_here")
    assert run.returncode == 1 and "not a LIGGGHTS source tree" in run.stdout


# --- src/cmake/LIGGGHTS.cmake version check -------------------------------------------

def configure(tmp_path, root, *extra):
    project = tmp_path / "project"
    project.mkdir(exist_ok=True)
    (project / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.18)\nproject(t CXX)\n"
        "list(APPEND CMAKE_MODULE_PATH %s)\ninclude(LIGGGHTS)\n" % (REPO / "src" / "cmake"))
    build = tmp_path / ("build_%d" % len(list(tmp_path.glob("build_*"))))
    return subprocess.run(["cmake", "-S", str(project), "-B", str(build), "-DLIGGGHTS_ROOT=%s" % root,
                           *extra], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=300)


def fake_build(root, version=None, library_string=None):
    src = root / "src"
    src.mkdir(parents=True)
    (src / "lammps.h").write_text("")
    (src / "granular_styles.h").write_text("")
    (src / "liblmp_auto.so").write_bytes(b"\0" + (library_string or "").encode() + b"\0")
    if version:
        (src / "version_liggghts.txt").write_text(version + "\n")


@pytest.mark.skipif(shutil.which("cmake") is None, reason="no cmake")
def test_cmake_version_check(tmp_path):
    fake_build(tmp_path / "good", version="3.8.0")
    run = configure(tmp_path, tmp_path / "good")
    assert run.returncode == 0, run.stdout
    assert "LIGGGHTS version: 3.8.0" in run.stdout
    assert "liblmp_auto.so" in run.stdout  # the tree's library, not the system's
    fake_build(tmp_path / "old", version="3.7.0")
    run = configure(tmp_path, tmp_path / "old")
    assert run.returncode != 0
    text = " ".join(run.stdout.split())
    assert "LIGGGHTS 3.7.0 found" in text and "needs LIGGGHTS 3.8.x" in text
    assert "LIGGGHTS_SKIP_VERSION_CHECK" in text
    run = configure(tmp_path, tmp_path / "old", "-DLIGGGHTS_SKIP_VERSION_CHECK=ON")
    assert run.returncode == 0, run.stdout
    fake_build(tmp_path / "lib", library_string="LIGGGHTS-PUBLIC 3.9.1, compiled today")
    run = configure(tmp_path, tmp_path / "lib")
    assert run.returncode != 0 and "LIGGGHTS 3.9.1 found" in " ".join(run.stdout.split())
