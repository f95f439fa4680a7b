"""tools/common.sh's helpers for running many runs from one tool: run_mpi, whose mpirun
must not read the caller's standard input (Open MPI forwards it to rank 0, so a run
started inside a `while read` loop swallowed the loop's remaining lines and the rate
sweep would have stopped after its first film-flow run), and in_pool, which runs at most
MAX jobs at a time."""

import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
COMMON = ROOT / "tools" / "common.sh"


def _bash(script, tmp_path):
    # a stand-in mpirun that reads its stdin to the end, as Open MPI's forwarding does
    fake = tmp_path / "bin"
    fake.mkdir(exist_ok=True)
    (fake / "mpirun").write_text("#!/bin/sh\ncat > /dev/null\n")
    (fake / "mpirun").chmod(0o755)
    return subprocess.run(["bash", "-c", "set -euo pipefail; source '%s'; %s" % (COMMON, script)],
                          capture_output=True, text=True, timeout=60, cwd=str(tmp_path),
                          env={"PATH": "%s:/usr/bin:/bin" % fake})


LOOP = "while read -r x; do echo \"got $x\"; %s -np 1 true; done < <(printf 'a\\nb\\nc\\n')"


def test_run_mpi_leaves_a_loops_input_alone(tmp_path):
    p = _bash(LOOP % "run_mpi", tmp_path)
    assert p.returncode == 0, p.stderr
    assert p.stdout.split("\n")[:3] == ["got a", "got b", "got c"], p.stdout
    # the control: a bare mpirun ends the loop after its first line
    p = _bash(LOOP % "mpirun", tmp_path)
    assert p.returncode == 0 and p.stdout.strip() == "got a", p.stdout


def test_in_pool_runs_at_most_max_jobs_and_all_of_them(tmp_path):
    job = ("job() { mkdir running/$1; ls running | wc -l >> counts; sleep 0.4; rmdir running/$1; "
           "echo $1 >> done; }; mkdir running; ")
    p = _bash(job + "for j in a b c d e; do in_pool 2 job $j; done; wait", tmp_path)
    assert p.returncode == 0, p.stderr
    counts = [int(c) for c in (tmp_path / "counts").read_text().split()]
    assert max(counts) == 2, counts
    assert sorted((tmp_path / "done").read_text().split()) == list("abcde")


def test_in_pool_jobs_do_not_read_the_callers_input(tmp_path):
    job = "job() { cat > /dev/null; echo \"ran $1\"; }; "
    p = _bash(job + "while read -r x; do in_pool 2 job $x; done < <(printf 'a\\nb\\nc\\n'); wait", tmp_path)
    assert p.returncode == 0, p.stderr
    assert sorted(p.stdout.split("\n")[:3]) == ["ran a", "ran b", "ran c"], p.stdout


def test_paper_runs_starts_every_run_through_run_mpi_or_with_limit():
    bare = [line for line in (ROOT / "tools" / "paper_runs.sh").read_text().split("\n")
            if re.match(r"\s*(nice\s+\S+\s+)?mpirun\b", line)]
    assert not bare, bare
