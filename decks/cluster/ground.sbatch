#!/usr/bin/env bash
# The ground of one realization (decks/ground/in.ground), in legs: a job
# cut short by its wall time resumes from the newest layer restart.
#   sbatch -n RANKS decks/cluster/ground.sbatch SCENE SEED   (or run it with bash)
#SBATCH --job-name=epb-ground
#SBATCH --requeue
source "$(dirname "${BASH_SOURCE[0]}")/common.sh" 2>/dev/null || source "${EPB_ROOT:?set EPB_ROOT}/decks/cluster/common.sh"
scene="${1:?scene}"; seed="${2:-1}"
out="$(study_dir "$scene" "$seed")/ground"
mkdir -p "$out"
if [ -f "$out/ground.restart" ]; then echo "epb cluster: ground done: $out"; exit 0; fi
resume=()
last=$(ls "$out"/layer_*.restart 2>/dev/null | sed 's/.*layer_\([0-9]*\)\.restart/\1/' | sort -n | tail -1 || true)
if [ -n "$last" ]; then resume=(-var resume_layer "$last"); echo "epb cluster: ground resumes after layer $last"; fi
cd "$out"
EPB_LOGS="$out/log.ground*"
run_chained "${mpirun_cmd[@]}" -np "$EPB_NP" "$EPB_EXE" -in "$EPB_ROOT/decks/ground/in.ground" -var decks "$EPB_ROOT/decks" \
  -var scene "$scene" -var seed "$seed" -var out "$out" -var python "$PY" ${resume[@]+"${resume[@]}"} \
  -log "$out/log.ground${last:+_from_layer$last}"
