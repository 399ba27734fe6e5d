#!/usr/bin/env bash
# Side-by-side comparison of pgcd-mc and SPIN 6.5.2 on the scalable families of
# bench/families/generate_family.py.  For each family, N grows along a ladder until SPIN (with POR)
# needs >= SPIN_STOP_S seconds end to end, fails (timeout, memory) or the ladder ends.
#
# usage: bench/spin_comparison/run.sh [PGCD_MC] [OUT_CSV]
#   PGCD_MC  the pgcd-mc binary (default: build/cli/pgcd-mc under the source root)
#   OUT_CSV  default bench/results/spin-comparison.csv; bench/spin_comparison/report.py turns it
#            into bench/results/spin-comparison.md and .png (run.sh calls it at the end).
# Environment: FAMILIES (space-separated subset), TIMEOUT_S (per run, default 120), SPIN_STOP_S (30),
#   MEM_MB (8192: pgcd-mc --max-memory and pan -DMEMLIM), WORK (scratch dir, default a mktemp dir).
set -u
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
PGCD="${1:-$ROOT/build/cli/pgcd-mc}"
CSV="${2:-$ROOT/bench/results/spin-comparison.csv}"
GEN="$ROOT/bench/families/generate_family.py"
TIMEOUT_S="${TIMEOUT_S:-120}"
SPIN_STOP_S="${SPIN_STOP_S:-30}"
MEM_MB="${MEM_MB:-8192}"
export TIMEOUT_S SPIN_STOP_S MEM_MB  # report.py states them
WORK="${WORK:-$(mktemp -d /tmp/spin-comparison.XXXXXX)}"
FAMILIES="${FAMILIES:-relay turntable fetch docking docking-repaired patrol patrol-deadlock collect collect-deadlock pipeline pipeline-deadlock}"
TIME=/usr/bin/time

for tool in "$PGCD" spin gcc python3 "$TIME"; do
  command -v "$tool" >/dev/null 2>&1 || { echo "run.sh: missing $tool" >&2; exit 2; }
done
mkdir -p "$(dirname "$CSV")" "$WORK"

ladder() {
  case "$1" in
    relay) echo "2 4 6 8 10 12 14 16" ;;
    turntable) echo "2 4 6 8 10 12" ;;
    fetch) echo "2 8 32 64" ;;
    docking) echo "2 4 6 8 10 12" ;;
    docking-repaired) echo "2 4 5 6 7 8" ;;
    patrol|patrol-deadlock|collect|collect-deadlock) echo "2 3 4 5 6 7" ;;
    pipeline|pipeline-deadlock) echo "2 4 6 8 10 12 14 16" ;;
  esac
}

echo "family,n,tool,config,verdict,states,transitions,wall_s,spin_a_s,gcc_s,search_s,peak_rss_kb,bytes_per_state,exit,note" > "$CSV"
row() { echo "$*" >> "$CSV"; }

# /usr/bin/time -f '%e %M' -o FILE: wall seconds and peak RSS (KiB) of the command.
timed() { local out="$1"; shift; "$TIME" -f '%e %M' -o "$out" "$@"; }
wall_of() { awk 'END{print $1}' "$1"; }
rss_of() { awk 'END{print $2}' "$1"; }

pgcd_run() { # family n dir config args...
  local fam="$1" n="$2" dir="$3" cfg="$4"; shift 4
  local js="$dir/pgcd-$cfg.json" tf="$dir/pgcd-$cfg.time" rc
  timeout "$TIMEOUT_S" "$TIME" -f '%e %M' -o "$tf" "$PGCD" --deadlock $(cat "$dir/args.txt") --json --quiet \
    --time-limit $((TIMEOUT_S - 10)) --max-memory "$MEM_MB" --max-states 200000000 "$@" > "$js" 2> "$dir/pgcd-$cfg.err"
  rc=$?
  local fields
  fields=$(python3 - "$js" <<'EOF'
import json, sys
try:
    d = json.load(open(sys.argv[1]))
    s = d.get("stats", {})
    note = (d.get("reason") or "").replace(",", ";").replace("\n", " ")[:120]
    print("%s,%s,%s,%s,%s" % (d["verdict"], d["states"], d["transitions"], s.get("bytes_per_state", ""), note))
except Exception as e:
    print("unknown,,,,no JSON (%s)" % type(e).__name__)
EOF
)
  IFS=, read -r verdict states trans bps note <<< "$fields"
  [ "$rc" = 124 ] && { verdict=unknown; note="timeout ${TIMEOUT_S}s"; }
  local wall rss
  if [ -s "$tf" ] && [ "$rc" != 124 ]; then wall=$(wall_of "$tf"); rss=$(rss_of "$tf"); else wall="$TIMEOUT_S"; rss=""; fi
  row "$fam,$n,pgcd-mc,$cfg,$verdict,$states,$trans,$wall,,,$wall,$rss,$bps,$rc,$note"
  echo "  pgcd-mc $cfg: $verdict states=$states wall=${wall}s rss=${rss}KiB" >&2
  LAST_WALL="$wall"; LAST_VERDICT="$verdict"
}

spin_run() { # family n dir config(por|noreduce) w depth
  local fam="$1" n="$2" dir="$3" cfg="$4" w="$5" m="$6"
  local sd="$dir/spin-$cfg"; mkdir -p "$sd"; cp "$dir/model.pml" "$sd/"
  local flags="-O2 -DSAFETY -DMEMLIM=$MEM_MB"; [ "$cfg" = noreduce ] && flags="$flags -DNOREDUCE"
  ( cd "$sd" && timed spin_a.time timeout "$TIMEOUT_S" spin -a model.pml > spin_a.out 2>&1 )
  ( cd "$sd" && timed gcc.time timeout "$TIMEOUT_S" gcc $flags -o pan pan.c > gcc.out 2>&1 )
  local ta tg; ta=$(wall_of "$sd/spin_a.time"); tg=$(wall_of "$sd/gcc.time")
  if [ ! -x "$sd/pan" ]; then
    row "$fam,$n,spin,$cfg,unknown,,,,$ta,$tg,,,,2,spin -a or gcc failed"; LAST_WALL=""; LAST_VERDICT=unknown; return
  fi
  # pan allocates its depth stack up front (-m): start from the expected depth, and run again with
  # 10x the depth while pan says "max search depth too small" (the time of the last run counts).
  local rc
  while :; do
    ( cd "$sd" && timeout "$TIMEOUT_S" "$TIME" -f '%e %M' -o pan.time ./pan -m"$m" -w"$w" -c0 > pan.out 2>&1 )
    rc=$?
    if [ "$rc" != 124 ] && grep -q "max search depth too small" "$sd/pan.out" && [ "$m" -lt 100000000 ]; then
      m=$((m * 10)); continue
    fi
    break
  done
  local ts rss
  if [ "$rc" = 124 ]; then ts="$TIMEOUT_S"; rss=""; else ts=$(wall_of "$sd/pan.time"); rss=$(rss_of "$sd/pan.time"); fi
  local fields
  fields=$(python3 "$ROOT/bench/spin_comparison/pan_result.py" "$sd/pan.out" "$rc")
  IFS=, read -r verdict states trans note <<< "$fields"
  local wall; wall=$(python3 -c "print(round($ta + $tg + $ts, 2))")
  row "$fam,$n,spin,$cfg,$verdict,$states,$trans,$wall,$ta,$tg,$ts,$rss,,$rc,-w$w -m$m $note"
  echo "  spin $cfg: $verdict states=$states wall=${wall}s (spin -a ${ta}s gcc ${tg}s pan ${ts}s) rss=${rss}KiB $note" >&2
  LAST_WALL="$wall"; LAST_VERDICT="$verdict"; LAST_STATES="$states"
}

START=$(date +%s)
for fam in $FAMILIES; do
  prev_states=1000; nopor_dead=0; noreduce_dead=0
  for n in $(ladder "$fam"); do
    dir="$WORK/$fam-$n"; rm -rf "$dir"
    python3 "$GEN" "$fam" "$n" "$dir" || { echo "generator failed: $fam $n" >&2; break; }
    "$PGCD" --emit-promela $(cat "$dir/args.txt") > "$dir/model.pml" 2> "$dir/emit.err" || { echo "emit-promela failed: $fam $n" >&2; break; }
    echo "== $fam N=$n (elapsed $(( $(date +%s) - START )) s)" >&2
    pgcd_run "$fam" "$n" "$dir" por
    pgcd_run "$fam" "$n" "$dir" j1 -j 1
    pgcd_run "$fam" "$n" "$dir" j2 -j 2
    if [ "$nopor_dead" = 0 ]; then
      pgcd_run "$fam" "$n" "$dir" nopor --no-por
      [ "$LAST_VERDICT" = unknown ] && nopor_dead=1
    else
      row "$fam,$n,pgcd-mc,nopor,skipped,,,,,,,,,,limit hit at a smaller N"
    fi
    # pan's hash table: 2^w slots, about 8 x the states expected (growth from the last N), 2^18..2^28.
    w=$(python3 -c "import math; print(max(18, min(28, math.ceil(math.log2(max(1, $prev_states) * 64)))))")
    # The depth stack costs about 53 bytes a level up front (5.3 GB at -m1e8, past MEM_MB=4096): start
    # at most at 1e7 and let the loop of spin_run grow it when pan says the depth is too small.
    m=$(python3 -c "print(max(100000, min(10000000, int($prev_states) * 64)))")
    LAST_STATES=""
    spin_run "$fam" "$n" "$dir" por "$w" "$m"
    spin_wall="$LAST_WALL"; spin_verdict="$LAST_VERDICT"; [ -n "$LAST_STATES" ] && prev_states="$LAST_STATES"
    if [ "$noreduce_dead" = 0 ]; then
      spin_run "$fam" "$n" "$dir" noreduce "$w" "$m"
      [ "$LAST_VERDICT" = unknown ] && noreduce_dead=1
    else
      row "$fam,$n,spin,noreduce,skipped,,,,,,,,,,limit hit at a smaller N"
    fi
    if [ "$spin_verdict" = unknown ] || python3 -c "import sys; sys.exit(0 if float('${spin_wall:-0}' or 0) >= $SPIN_STOP_S else 1)"; then
      echo "  SPIN needed ${spin_wall}s (verdict $spin_verdict): stop growing $fam" >&2
      break
    fi
  done
done
echo "total elapsed $(( $(date +%s) - START )) s; scratch files in $WORK" >&2
python3 "$ROOT/bench/spin_comparison/report.py" "$CSV" "$PGCD"
