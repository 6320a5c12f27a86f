#!/usr/bin/env bash
# scripts/pool-errors on two results directories made here with known rows: the pooled
# statistics, and a sideways error that is exactly -5 m per radian of turn.
set -euo pipefail
script=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
header=frame,stamp,E_trans_m,E_rot_deg,E_x_m,E_y_m,E_z_m,E_roll_deg,E_pitch_deg,E_yaw_deg,value,init_E_trans_m,init_E_rot_deg,iterations,evaluations,stop_reason,time_ms
for run in 1 2; do
  d=$tmp/res-$run/SPDT/mix/enforcenet/G0
  mkdir -p "$d"
  {
    echo "$header"
    for i in 1 2 3; do
      pitch_deg=$(python3 -c "print(($run * 3 + $i) * 0.1)")
      x=$(python3 -c "import math; print(-5 * math.radians($pitch_deg))")
      z=$(python3 -c "print($i * 0.1 + ($run - 1) * 0.02)")
      echo "$i,$i.0,0.$run$i,$i.5,$x,0,$z,0,$pitch_deg,0,-1,0.5,5,3,12,max_iterations,30"
    done
  } > "$d/T1_J0_K0.errors.csv"
done
out=$("$script" "$tmp/res-1" "$tmp/res-2")
echo "$out"
# E_trans 0.11 0.12 0.13 0.21 0.22 0.23: mean 0.170, median 0.170; E_rot 1.5 2.5 3.5 twice: mean 2.50.
expect="enforcenet: 6 frames, E_trans mean 0.170 m median 0.170 m, E_rot mean 2.50 deg median 2.50 deg; E_x vs E_pitch: correlation -1.00, slope -5.0 m/rad"
[[ "$out" == "$expect"* ]] || { echo "expected: $expect"; exit 1; }
[[ "$out" == *"0.000 m without that line"* ]] || { echo "expected no residual"; exit 1; }
# |E_z| 0.1 0.2 0.3 0.12 0.22 0.32: mean 0.210; E_y 0.
[[ "$out" == *"enforcenet: mean |E_x| "*" m, |E_y| 0.000 m, |E_z| 0.210 m; median time a frame 30.0 ms"* ]] ||
  { echo "expected the per-axis line"; exit 1; }
# |E_pitch| 0.4 0.5 0.6 0.7 0.8 0.9: mean and median 0.650; roll and yaw 0.
[[ "$out" == *"enforcenet: E_trans 0.1700 / 0.1700 m, E_rot 2.500 / 2.500 deg, |E_roll| 0.000 / 0.000, |E_pitch| 0.650 / 0.650, |E_yaw| 0.000 / 0.000 deg (mean / median)"* ]] ||
  { echo "expected the rotation-axes line"; exit 1; }
# E_z of the same three frames in both runs: 0.1 i and 0.1 i + 0.02, so the frames' means
# (0.11, 0.21, 0.31) spread 0.082 m and the runs 0.010 m about them.
[[ "$out" == *"E_z over the 2 runs of 3 frames: the frames' means spread 0.082 m, the runs 0.010 m about their frame's mean" ]] ||
  { echo "expected the E_z spread line"; exit 1; }
# --compare: E_trans 0.11 0.12 0.13 against 0.21 0.22 0.23, so every frame differs by 0.1 m;
# run 1's fourth frame has no partner and is left out.
echo "4,4.0,0.9,1,0,0,0,0,0,0,-1,0.5,5,3,12,max_iterations,30" >> "$tmp/res-1/SPDT/mix/enforcenet/G0/T1_J0_K0.errors.csv"
out=$("$script" --compare "$tmp/res-1" "$tmp/res-2")
[[ "$out" == *"enforcenet: E_trans of 3 frames in both runs differs by median 0.1000 m, p90 0.1000 m, max 0.1000 m"* ]] ||
  { echo "expected the compare line in: $out"; exit 1; }
sed -i '$d' "$tmp/res-1/SPDT/mix/enforcenet/G0/T1_J0_K0.errors.csv"
# Pairs: res-1 against res-2 (0.1 m three times) and res-2 against itself (0 three times).
out=$("$script" --compare "$tmp/res-1" "$tmp/res-2" "$tmp/res-2" "$tmp/res-2")
[[ "$out" == *"E_trans of 6 frames in both runs differs by median 0.0500 m, p90 0.1000 m, max 0.1000 m"* ]] ||
  { echo "expected the pooled compare line in: $out"; exit 1; }
if "$script" --compare "$tmp/res-1" 2>/dev/null; then echo "--compare with an odd number of directories was accepted"; exit 1; fi
[[ "$("$script" "$tmp/res-1" "$tmp/res-2")" != *"differs by"* ]] || { echo "compare line without --compare"; exit 1; }
# --bootstrap draws frames, each with both its runs ((0.11, 0.21), (0.12, 0.22), (0.13, 0.23)):
# every resample's mean and median then lie within 0.16-0.18 m (rows drawn alone would reach
# 0.11 m); without the option no such line.
out=$("$script" --bootstrap "$tmp/res-1" "$tmp/res-2")
line=$(grep "bootstrap over 3 frames (each with its runs), 2000 resamples" <<< "$out") ||
  { echo "expected the bootstrap line in: $out"; exit 1; }
python3 - "$line" <<'PY' || { echo "bootstrap intervals outside 0.16-0.18 m: $line"; exit 1; }
import re, sys
b = [float(v) for pair in re.findall(r"(\d\.\d{4})-(\d\.\d{4})", sys.argv[1]) for v in pair]
assert len(b) == 4 and all(0.16 <= v <= 0.18 for v in b) and b[0] <= b[1] and b[2] <= b[3], b
PY
[[ "$("$script" "$tmp/res-1" "$tmp/res-2")" != *"bootstrap"* ]] || { echo "bootstrap line without --bootstrap"; exit 1; }
# Per sequence: a second sequence of one frame (E_trans 0.5) in run 1.
mkdir -p "$tmp/res-1/SPDT/mix/enforcenet/G1"
{ echo "$header"; echo "1,1.0,0.5,1,0,0,-0.4,0,0,0,-1,0.5,5,3,12,max_iterations,30"; } > "$tmp/res-1/SPDT/mix/enforcenet/G1/T2_J1_K0.errors.csv"
out=$("$script" --by-sequence "$tmp/res-1" "$tmp/res-2")
echo "$out"
[[ "$out" == *"enforcenet: G0/T1_J0_K0: 6 frames, E_trans mean 0.170 m median 0.170 m, |E_z| mean 0.210 m, E_pitch mean +0.650 deg; the others' mean 0.500 m"* ]] ||
  { echo "expected the G0 sequence line"; exit 1; }
[[ "$out" == *"enforcenet: G1/T2_J1_K0: 1 frames, E_trans mean 0.500 m median 0.500 m, |E_z| mean 0.400 m, E_pitch mean +0.000 deg; the others' mean 0.170 m"* ]] ||
  { echo "expected the G1 sequence line"; exit 1; }
[[ "$("$script" "$tmp/res-1" "$tmp/res-2")" != *"G1/T2_J1_K0"* ]] || { echo "sequence lines without --by-sequence"; exit 1; }
rm -r "$tmp/res-1/SPDT/mix/enforcenet/G1"
# Runs with --starts: the start spread against E_trans. Spreads 0.01 0.3 0.05 0.6 with
# E_trans 0.05 0.4 0.1 0.08: Spearman of ranks (1 3 2 4) and (1 4 3 2) is 0.40; one failure
# (0.4) whose spread beats all three good frames' but 0.6: ROC area 2/3; spread > 0.1 flags
# 0.3 and 0.6: the failure and one false alarm; their median 0.175.
hs=$header,agreeing_starts,start_spread_m
d=$tmp/res-s/SPDT/mix/enforcenet/G0
mkdir -p "$d"
{
  echo "$hs"
  echo "1,1.0,0.05,1,0,0,0,0,0,0,-1,0.5,5,3,12,max_iterations,30,3,0.01"
  echo "2,2.0,0.4,1,0,0,0,0,0,0,-1,0.5,5,3,12,max_iterations,30,1,0.3"
  echo "3,3.0,0.1,1,0,0,0,0,0,0,-1,0.5,5,3,12,max_iterations,30,3,0.05"
  echo "4,4.0,0.08,1,0,0,0,0,0,0,-1,0.5,5,3,12,max_iterations,30,2,0.6"
} > "$d/T1_J0_K0.errors.csv"
out=$("$script" "$tmp/res-s")
expect="enforcenet: start agreement of 4 frames (median spread 0.1750 m): Spearman(spread, E_trans) 0.40, ROC area 0.667; spread > 0.10 m flags 2: 1 of 1 failures (> 0.20 m), 1 false alarms; by agreeing starts: 3: 2 frames, median E_trans 0.075 m; 2: 1 frames, median E_trans 0.080 m; 1: 1 frames, median E_trans 0.400 m"
[[ "$out" == *"$expect"* ]] || { echo "expected: $expect in: $out"; exit 1; }
[[ "$("$script" "$tmp/res-1")" != *"start agreement"* ]] || { echo "start agreement without --starts runs"; exit 1; }
# A bad row names its file and line.
echo "4,4.0,oops,1,0,0,0,0,0,0,0,0,0,1,1,max_iterations,1" >> "$tmp/res-2/SPDT/mix/enforcenet/G0/T1_J0_K0.errors.csv"
if err=$("$script" "$tmp/res-2" 2>&1); then echo "a bad row was accepted"; exit 1; fi
[[ "$err" == *"T1_J0_K0.errors.csv:5:"* ]] || { echo "no file:line in: $err"; exit 1; }
# A directory without results is an error too.
if "$script" "$tmp" 2>/dev/null; then echo "an empty directory was accepted"; exit 1; fi
echo "pool_errors_test: ok"
