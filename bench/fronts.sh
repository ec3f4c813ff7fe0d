#!/bin/sh
# Every committed error-against-run-time front, the side-by-side throughput
# and the paper-scale projection, in one go:
#   sh bench/fronts.sh [OUT]          (default runs/bench; about 2.5 h on 2 cores)
# Needs build/liggghts-epb and the tiny test ground (ctest -R ground_tiny, or
# ./epb test, writes build/test_ground).  A lever without --values runs its
# ladder in bench/error_vs_time.py (LADDERS).  Copy OUT/*.md,csv,png to
# doc/results/bench/ to publish.  Two ladders run side by side, one rank each.
set -e
cd "$(dirname "$0")/.."
OUT=${1:-runs/bench}
mkdir -p "$OUT"
PY=/usr/bin/python3
test -f build/test_ground/ground.restart || { echo "bench/fronts.sh: no build/test_ground/ground.restart (run ctest -R ground_tiny first)"; exit 1; }
T="$PY bench/error_vs_time.py --scene tunnel --ground build/test_ground --seeds 1 --out $OUT"
S="$PY bench/error_vs_time.py --scene slump --seeds 3 --out $OUT"
(
  $T --lever dt_frac
  $T --lever rate
  $T --lever rho
  $T --lever kn
  $T --lever skin
  # the N g lever: one ground per particle size at the tiny model, then its drive
  $PY bench/error_vs_time.py --scene tunnel --lever size_scale --values 0.75,1,1.5 --milestone 0.9 \
      --seeds 1 --out $OUT
  $PY bench/error_vs_time.py --scene tunnel --ground build/test_ground --seeds 3 --milestone 0.9 \
      --lever dt_frac --values 0.1,0.2,0.3 --out $OUT/ensemble
) > "$OUT.tunnel.log" 2>&1 &
(
  $S --lever dt_frac
  $S --lever rate
  $S --lever rho
  $S --lever kn
  $PY bench/error_vs_time.py --scene ground --lever size_scale --values 0.75,1,1.5 --seeds 2 --out $OUT
  $PY bench/error_vs_time.py --scene shear --lever dt_frac --seeds 3 --out $OUT
  $PY bench/error_vs_time.py --scene shear --lever dt_frac --seeds 5 \
      --set width=0.3,height=0.1 --out $OUT
) > "$OUT.slump_shear.log" 2>&1 &
wait
# alone on the machine: rank scaling and the peers
$T --lever ranks
$PY bench/chamber_spread.py --ground build/test_ground --seeds 7 --out $OUT/chamber_spread --table $OUT/chamber_spread
$PY bench/peers/peers.py --rounds 2 --prep-steps 50000 --out $OUT/peers
$PY bench/project_paper.py --ladders $OUT --ranks $OUT/tunnel_ranks.csv \
    --settings "accurate:dt_frac=0.1,rate=1" "fast:dt_frac=0.2,rate=1" --cores 1,2,16
