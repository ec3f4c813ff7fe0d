#!/bin/sh
# Where a tunnel step's time goes, on the stock and the fast contact path:
# perf's CPU-time samples (cpu-clock: the process's own time, so a loaded
# machine moves the totals, not the shares) of one tunnel drive each, the
# hottest functions and their shares, and LIGGGHTS's own timer breakdown.
#   sh bench/profile_tunnel.sh EXE GROUND SCENE [ADVANCE] [OUT]
#   e.g. sh bench/profile_tunnel.sh build/liggghts-epb runs/small/ground small 0.02 runs/bench/profile
set -eu
exe=$(realpath "$1"); ground=$(realpath "$2"); scene=$3; advance=${4:-0.02}; out=${5:-runs/bench/profile}
here=$(cd "$(dirname "$0")/.." && pwd)
milestone=$(/usr/bin/python3 -c "print(0.3 + $advance)")
mkdir -p "$out"; out=$(realpath "$out")
for contact in stock fast; do
  d="$out/$contact"; mkdir -p "$d"
  (cd "$d" && perf record -q -e cpu-clock -F 1000 -o "$d/perf.data" "$exe" -echo none -log "$d/log.tunnel" \
     -in "$here/decks/tunnel/in.tunnel" -var decks "$here/decks" -var scene "$scene" -var ground "$ground" \
     -var out "$d" -var milestones "$milestone" -var contact "$contact" -var python /usr/bin/python3 \
     -var progress 100000 > "$d/console.txt" 2>&1)
  echo "== $contact path: $(perf report -i "$d/perf.data" --stdio 2>/dev/null | grep -m1 '^# Samples')"
  grep -E '^(Loop|Pair|Neigh|Comm|Output|Modify|Other) ' "$d/log.tunnel" | head -7
  perf report -i "$d/perf.data" --no-children --sort dso,symbol --stdio 2>/dev/null | grep -v '^#' | grep -v '^$' \
    | head -22 | cut -c1-140
done
