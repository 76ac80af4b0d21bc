#!/usr/bin/env bash
# Every figure of issue 19's lines (docs/GRID.md, "Issue 19's lines with session 18's
# defaults", and the walkers' table), measured again by the built `lookout`:
#   1. moving objects per scan, runtime options, on every shared moving-robot log; on the
#      CMU logs also the objects away from a person walking ahead (scripts/person_ahead.py);
#      and how much csail's and robotdata1's figures move under a 0.1 mm pose jitter;
#   2. the leg-labelled logs with leave-one-log-out leg models (recall @0.3 m, precision;
#      then people @0.5 m, every one and only those moving at 0.3 m/s or more);
#   3. the four simulated scenarios, seed 1 and seeds 9-16 (precision, recall @0.5 m);
#   4. walkers added to robotdata2-5, exp1 and exp2 (seeds 2-4 pooled, people @0.5 m);
#   5. `lookout bench grid --resolution 0.03` (scans/s and the ratio to a bare ray-casting
#      loop; run it on an otherwise idle machine).
# About 4 minutes on 2 cores; not part of the tests (tests/tools/track_goals_test.cc
# keeps the goals that hold as tests). Prints a Markdown report; the JSON documents stay in
# OUT_DIR.
#   bash scripts/laser_figures.sh [BUILD_DIR] [OUT_DIR]
# LOOKOUT_DATA: the shared datasets (default ../shared/datasets); parts whose data is
# missing are skipped, each in one line.
set -euo pipefail
cd "$(dirname "$0")/.."
b="$(cd "${1:-build}" && pwd)/tools/lookout"
out="${2:-$(mktemp -d /tmp/lookout-laser-figures.XXXXXX)}"
data="${LOOKOUT_DATA:-../shared/datasets}"
L="$data/laser"
[ -x "$b" ] || { echo "laser_figures: no lookout program at $b (build first: bash scripts/setup.sh --build)" >&2; exit 2; }
mkdir -p "$out"
RT=(--max-range 15 --resolution 0.03 --neighbour-radius 1 --track-gate 0.25)
# Scores each object with the shipped leg model (person_score in --jsonl) and reports the
# detector's objects unchanged (--no-legs).
SCORED=(--leg-model models/legs_v1.lkleg --no-legs)

# Progress on stderr: step k of n, elapsed and an estimate of what is left.
steps_total=0 steps_done=0 t0=$(date +%s)
progress() {
  steps_done=$((steps_done + 1))
  local now el left=""; now=$(date +%s); el=$((now - t0))
  [ "$steps_done" -gt 0 ] && left=$(( el * (steps_total - steps_done) / steps_done ))
  printf '[%d/%d] %s (%d s, about %s s left)\n' "$steps_done" "$steps_total" "$1" "$el" "$left" >&2
}
# A JSON document's keys, printed with a format: field FILE FORMAT KEY...
field() { python3 - "$@" <<'PY'
import json, sys
doc = json.load(open(sys.argv[1]))
print(sys.argv[2] % tuple("-" if doc.get(k, 0) is None else doc.get(k, float("nan")) for k in sys.argv[3:]))
PY
}

# A report section: its title, then a Markdown table's header row and rule.
section() { printf '\n## %s\n\n%s\n%s\n' "$1" "$2" "$(sed 's/[^|]\+/---/g' <<<"$2")"; }

logs=()
for f in "$L"/freiburg_robotmapping_csail/csail.log "$L"/cmu_wean_hall/robotdata*.log \
         "$L"/radish_corrected_ple/*.log.gz "$L"/breezyslam_exp/exp*.dat; do
  [ -f "$f" ] && logs+=("$f")
done
legs="$L/leg_tracker_bags"
have_legs=0; [ -f "$legs/training/negative_2.bag" ] && [ -d "$legs/carmen_export" ] && have_legs=1
walker_logs=()
for f in "$L"/cmu_wean_hall/robotdata{2,3,4,5}.log "$L"/breezyslam_exp/exp{1,2}.dat; do [ -f "$f" ] && walker_logs+=("$f"); done
scenarios=(static moving loop crowded)
seeds=(1 9 10 11 12 13 14 15 16)
walker_seeds=(2 3 4)
jitter_seeds=(1 2 3 4 5 6 7 8)
csail="$L/freiburg_robotmapping_csail/csail.log" rd1="$L/cmu_wean_hall/robotdata1.log"
have_jitter=0; [ -f "$csail" ] && [ -f "$rd1" ] && have_jitter=1
steps_total=$(( ${#logs[@]} + have_jitter * ${#jitter_seeds[@]} + have_legs * 13 + ${#scenarios[@]} * ${#seeds[@]} + ${#walker_logs[@]} * ${#walker_seeds[@]} + 1 ))

echo "# Issue 19's figures, $(date -u +%F), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //') x $(nproc) cores"
echo
echo "Runtime options: \`${RT[*]}\`. JSON documents: $out."

section "1. Moving objects per scan (goal: csail.log and robotdata1.log at most 0.3)" "| log | scans | objects / scan |"
[ ${#logs[@]} -gt 0 ] || echo "(skipped: no moving-robot logs under $L)"
cmu=()
for f in "${logs[@]}"; do
  n=$(basename "$f"); j="$out/log_$n.json"
  extra=()
  # The CMU logs' objects are also scored by the leg model; --no-legs leaves them as they are.
  case "$f" in */cmu_wean_hall/*) extra=(--jsonl "$out/log_$n.jsonl" "${SCORED[@]}"); cmu+=("$f") ;; esac
  "$b" track --log "$f" "${RT[@]}" --json "$j" "${extra[@]}" >/dev/null 2>"$out/log_$n.err"
  field "$j" "| $n | %d | %.3f |" scans objects_per_scan
  progress "track $n"
done
if [ ${#cmu[@]} -gt 0 ]; then
  section "1b. The CMU logs: the person ahead, found in the raw ranges (scripts/person_ahead.py; docs/GRID.md)" \
    "| log | scans with a leg pair ahead | objects on the person / the rest, on those scans | with the person interpolated: scans, objects farther than 0.7 m a scan | of those, person-like (leg model) |"
  for f in "${cmu[@]}"; do
    n=$(basename "$f")
    python3 scripts/person_ahead.py "$f" "$out/log_$n.jsonl" > "$out/person_$n.json"
    field "$out/person_$n.json" "| $n | %s | %s / %s | %s, %s | %s |" labelled_scans on_person_per_labelled_scan \
      elsewhere_per_labelled_scan person_scans elsewhere_per_person_scan elsewhere_person_like_per_person_scan
  done
fi

if [ "$have_jitter" = 1 ]; then
  section "1c. How much the goal's figures move when nothing that matters changes: poses jittered by up to 0.1 mm and 0.0001 deg (\`--pose-jitter 0.0001 --heading-jitter 0.0001\`), seeds ${jitter_seeds[*]}" \
    "| figure | unjittered | lowest | highest | seeds over 0.3 |"
  for seed in "${jitter_seeds[@]}"; do
    J=(--pose-jitter 0.0001 --heading-jitter 0.0001 --jitter-seed "$seed")
    "$b" track --log "$csail" "${RT[@]}" "${J[@]}" --json "$out/jitter_csail_$seed.json" >/dev/null 2>&1
    "$b" track --log "$rd1" "${RT[@]}" "${J[@]}" --json "$out/jitter_rd1_$seed.json" --jsonl "$out/jitter_rd1_$seed.jsonl" "${SCORED[@]}" >/dev/null 2>&1
    python3 scripts/person_ahead.py "$rd1" "$out/jitter_rd1_$seed.jsonl" > "$out/jitter_rd1_person_$seed.json"
    progress "jitter seed $seed"
  done
  python3 - "$out" "${jitter_seeds[@]}" <<'PY'
import json, sys
out, seeds = sys.argv[1], sys.argv[2:]
def get(f, k):
    d = json.load(open(f))
    if k == "ghosts":  # away from the person ahead and person-like to no one
        return d["elsewhere_per_person_scan"] - d["elsewhere_person_like_per_person_scan"]
    return d[k]
rows = [("csail.log, objects / scan", out + "/log_csail.log.json", "objects_per_scan", out + "/jitter_csail_%s.json", "objects_per_scan"),
        ("robotdata1.log, objects / scan", out + "/log_robotdata1.log.json", "objects_per_scan", out + "/jitter_rd1_%s.json", "objects_per_scan"),
        ("robotdata1.log, objects farther than 0.7 m from the person ahead / scan", out + "/person_robotdata1.log.json",
         "elsewhere_per_person_scan", out + "/jitter_rd1_person_%s.json", "elsewhere_per_person_scan"),
        ("robotdata1.log, of those the ones the leg model scores as no one / scan", out + "/person_robotdata1.log.json",
         "ghosts", out + "/jitter_rd1_person_%s.json", "ghosts")]
for name, f0, k0, fj, kj in rows:
    v = [get(fj % s, kj) for s in seeds]
    print("| %s | %.3f | %.3f | %.3f | %d of %d |" % (name, get(f0, k0), min(v), max(v), sum(x > 0.3 for x in v), len(v)))
PY
fi

echo
echo "## 2. Leg-labelled logs, leave-one-log-out leg models (goal: recall >= 0.8, precision >= today's)"
echo
if [ "$have_legs" = 1 ]; then
  "$b" train-legs --positive-dir "$legs/carmen_export" --negative "$legs/training/negative_2.bag" \
    --negative-topics /left_scan,/rear_scan,/right_scan --output "$out/legs_all_$$.lkleg" \
    --leave-one-out "$out/loo_$$" >/dev/null
  progress "train-legs --leave-one-out"
  echo "| log | recall @0.3 m | precision | issue's precision | false objects / scan on structure |"
  echo "|---|---|---|---|---|"
  # The labels' box plus 0.3 m (docs/notes/grid_recall.md) and the issue's baseline precision.
  for row in "1 0.34,-1.02,5.28,0.53 0.855" "2 0.19,-0.62,5.28,0.66 0.795" "3 -0.06,-1.46,5.29,0.61 0.764" \
             "4 0.20,-0.58,3.15,0.52 0.848" "6 -0.18,-0.57,5.19,0.79 0.756" "7 0.07,-0.49,5.29,0.74 0.907"; do
    read -r n roi base <<<"$row"
    j="$out/legs_positive_$n.json"
    "$b" track --log "$legs/carmen_export/positive_$n.robotlaser1.log.gz" --gt "$legs/carmen_export/positive_$n.gt_legs.csv" \
      --roi "$roi" --match-radius 0.3 --cluster-distance 0.1 --leg-model "$out/loo_$$/legs_without_positive_$n.lkleg" \
      --json "$j" >/dev/null 2>&1
    field "$j" "| positive_$n | %.3f | %.3f | $base | %.3f |" recall precision static_false_objects_per_scan
    progress "track positive_$n"
  done
  echo
  echo "People @0.5 m, runtime options, leave-one-out leg models (docs/GRID.md, \"Only the people who move\"):"
  echo
  echo "| log | every person: recall / precision | moving >= 0.3 m/s: recall / precision |"
  echo "|---|---|---|"
  for row in "1 0.34,-1.02,5.28,0.53" "2 0.19,-0.62,5.28,0.66" "3 -0.06,-1.46,5.29,0.61" \
             "4 0.20,-0.58,3.15,0.52" "6 -0.18,-0.57,5.19,0.79" "7 0.07,-0.49,5.29,0.74"; do
    read -r n roi <<<"$row"
    people=(--log "$legs/carmen_export/positive_$n.robotlaser1.log.gz" --gt "$legs/carmen_export/positive_$n.gt_legs.csv"
            --roi "$roi" --match-radius 0.5 --gt-group 0.6 "${RT[@]}" --leg-model "$out/loo_$$/legs_without_positive_$n.lkleg")
    "$b" track "${people[@]}" --json "$out/people_positive_$n.json" >/dev/null 2>&1
    "$b" track "${people[@]}" --gt-min-speed 0.3 --gt-speed-link 0.5 --json "$out/moving_positive_$n.json" >/dev/null 2>&1
    echo "| positive_$n | $(field "$out/people_positive_$n.json" "%.3f / %.3f" recall precision) | $(field "$out/moving_positive_$n.json" "%.3f / %.3f" recall precision) |"
    progress "people positive_$n"
  done
else
  echo "(skipped: no leg_tracker bags under $legs)"
fi

section "3. Simulated scenarios (goal: precision and recall >= 0.95)" "| scenario | seed | precision | recall |"
for s in "${scenarios[@]}"; do
  for seed in "${seeds[@]}"; do
    d="$out/sim_${s}_$seed"; j="$d.json"
    "$b" sim --scenario "$s" --seed "$seed" --out "$d" >/dev/null
    "$b" track --log "$d/$s.robotlaser1.log.gz" --gt "$d/$s.gt.csv" "${RT[@]}" --json "$j" >/dev/null 2>&1
    field "$j" "| $s | $seed | %.3f | %.3f |" precision recall
    progress "scenario $s seed $seed"
  done
done

section "4. Walkers added to real logs, seeds ${walker_seeds[*]} pooled (people @0.5 m; the log's ghosts are false positives)" \
  "| log | precision | recall | true / false positives, misses |"
[ ${#walker_logs[@]} -gt 0 ] || echo "(skipped: no CMU or BreezySLAM logs under $L)"
for f in "${walker_logs[@]}"; do
  n=$(basename "$f"); n=${n%.*}
  docs=()
  for seed in "${walker_seeds[@]}"; do
    d="$out/walkers_$seed"; j="$out/walkers_${n}_$seed.json"
    "$b" sim --log "$f" --seed "$seed" --out "$d" >/dev/null
    "$b" track --log "$d/${n}_walkers.robotlaser1.log.gz" --gt "$d/${n}_walkers.gt.csv" --match-radius 0.5 "${RT[@]}" \
      --json "$j" >/dev/null 2>&1
    docs+=("$j")
    progress "walkers $n seed $seed"
  done
  python3 - "$n" "${docs[@]}" <<'PY'
import json, sys
tp = fp = fn = 0
for f in sys.argv[2:]:
    d = json.load(open(f))
    tp += d["true_positives"]; fp += d["false_positives"]; fn += d["false_negatives"]
print("| %s | %.3f | %.3f | %d / %d, %d |" % (sys.argv[1], tp / max(tp + fp, 1), tp / max(tp + fn, 1), tp, fp, fn))
PY
done

echo
echo "## 5. Speed (goal: at least 300 scans/s at 3 cm on one core)"
echo
echo '```'
"$b" bench grid --resolution 0.03
echo '```'
progress "bench grid"
