# Restart chaining for the SLURM job scripts in tools/cluster/ (sourced, not
# run). A long shear run is a chain of jobs, each up to the wall-time limit:
#
#   1. the first job starts the deck from scratch (-var from fill);
#   2. every job first submits its successor (sbatch --dependency=afterany),
#      so the chain goes on however the job ends (finished, killed at the
#      wall-time limit, node failure);
#   3. a job finding the run unfinished continues it from the newest complete
#      restart file of the shear (the decks write ${outdir}/shear.restart.1
#      and .2 alternately, -var nrestart times over the shear; -var from
#      continue -var restart_file ...); if LIGGGHTS cannot read the newest
#      (a job killed while writing it), the other one;
#   4. a job finding the run finished (the deck's final restart file exists)
#      exits at once and submits nothing, which ends the chain.
#
# At most CHAIN_MAX jobs (default 20) are chained, counted in
# ${RUN_DIR}/chain.count, so that a deck failing at every start cannot loop.
#
# Why not a signal before the limit: LIGGGHTS 3.8 writes a restart on
# SIGTERM, but each rank decides at its own next neighbour-list check,
# without a collective: ranks that see the signal a step apart can hang a
# multi-node job. The periodic restart files lose at most one restart
# interval per job instead (the scripts set it to a few percent of a job).
#
# Needs: RUN_DIR, DECK, FINAL_RESTART, LIGGGHTS_EXE, DECK_VARS (array of
# "-var name value" words, the same in every job), MPI_LAUNCH (array, e.g.
# (srun) or (mpirun -np 64)).

chain_log() { printf '[%s] chain: %s\n' "$(date '+%F %T')" "$*"; }

chain_count_and_check() {
  local n=0
  [ -f "$RUN_DIR/chain.count" ] && n=$(cat "$RUN_DIR/chain.count")
  n=$((n + 1))
  echo "$n" > "$RUN_DIR/chain.count"
  if [ "$n" -gt "${CHAIN_MAX:-20}" ]; then
    chain_log "job $n of the chain, more than CHAIN_MAX=${CHAIN_MAX:-20}: stopping (remove $RUN_DIR/chain.count to go on)"
    exit 1
  fi
  chain_log "job $n of the chain (CHAIN_MAX ${CHAIN_MAX:-20}), run folder $RUN_DIR"
}

chain_submit_successor() {
  # the same script with the same options, after this job, whatever its end
  if [ -n "${SLURM_JOB_ID:-}" ] && [ "${CHAIN_SUBMIT:-yes}" = yes ]; then
    local next
    next=$(sbatch --parsable --dependency=afterany:"$SLURM_JOB_ID" "$CHAIN_SCRIPT") || {
      chain_log "could not submit the next job (sbatch failed); submit $CHAIN_SCRIPT by hand to go on"
      return 0
    }
    chain_log "submitted the next job of the chain: $next (starts when $SLURM_JOB_ID ends)"
    echo "$next" > "$RUN_DIR/chain.next"
  fi
}

# Newest first: the shear's two restart files that exist.
chain_restart_candidates() {
  ls -t "$RUN_DIR"/shear.restart.1 "$RUN_DIR"/shear.restart.2 2>/dev/null || true
}

chain_run_deck() {  # extra -var words...
  # the deck's `log` command truncates log.liggghts: keep the previous job's
  if [ -f "$RUN_DIR/log.liggghts" ]; then
    mv "$RUN_DIR/log.liggghts" "$RUN_DIR/log.liggghts.$(date -r "$RUN_DIR/log.liggghts" +%Y%m%d-%H%M%S)"
  fi
  "${MPI_LAUNCH[@]}" "$LIGGGHTS_EXE" -in "$DECK" -log none -echo log \
    -var outdir "$RUN_DIR" "${DECK_VARS[@]}" "$@"
}

chain_main() {
  mkdir -p "$RUN_DIR"
  if [ -f "$FINAL_RESTART" ]; then
    chain_log "the run is finished ($FINAL_RESTART exists): nothing to do, the chain ends"
    exit 0
  fi
  chain_count_and_check
  chain_submit_successor
  local candidates status=0
  candidates=$(chain_restart_candidates)
  if [ -z "$candidates" ]; then
    chain_log "no restart of the shear yet: starting the deck from scratch (fill, then shear)"
    chain_run_deck -var from fill || status=$?
  else
    for restart in $candidates; do
      chain_log "continuing from $restart ($(date -r "$restart" '+%F %T'))"
      status=0
      chain_run_deck -var from continue -var restart_file "$restart" || status=$?
      # a restart file cut short by a killed job: LIGGGHTS stops in read_restart
      if [ "$status" -ne 0 ] && ! grep -q "^Step" "$RUN_DIR/log.liggghts" 2>/dev/null; then
        chain_log "LIGGGHTS could not start from $restart (status $status): trying the other restart file"
        continue
      fi
      break
    done
  fi
  if [ -f "$FINAL_RESTART" ]; then
    chain_log "run finished: $FINAL_RESTART written"
    [ -f "$RUN_DIR/chain.next" ] && scancel "$(cat "$RUN_DIR/chain.next")" 2>/dev/null || true
  else
    chain_log "LIGGGHTS ended with status $status before the end of the shear (wall-time limit?); the next job continues"
  fi
  exit "$status"
}
