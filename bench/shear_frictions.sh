#!/bin/sh
# Four-friction simple shear at 720 discs (0.3 x 0.1 m), dt_frac 0.05, 25 %
# strain, 3 packings each (the calibration at a larger specimen; doc/results.md, doc/results/calibration/shear720/).
# About 12 runs x 1-3 min on one core.
set -e
cd "$(dirname "$0")/.."
OUT=${1:-runs/shear4}
for mu in 0.5 0.3 0.1 0; do
  /usr/bin/python3 bench/error_vs_time.py --scene shear --lever dt_frac --values 0.05 --seeds 3 \
    --set width=0.3,height=0.1,shear_strain=0.25,mu_soil=$mu --out "$OUT/mu$mu"
done
/usr/bin/python3 post/shear_results.py "$OUT"/mu*/shear_dt_frac_0.05_*_seed1 --out "$OUT/plots"
