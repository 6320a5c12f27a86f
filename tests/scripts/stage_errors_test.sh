#!/usr/bin/env bash
# scripts/stage-errors on a run made here with known answers: ground truth at the origin
# looking along +z turned 90 deg about the world's z (so camera x is world y), and two
# iterations whose estimates are off by known world offsets.
set -euo pipefail
script=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/data/G0/T1_J0_K0" "$tmp/res/DPDT/mix/enforcenet/G0"
q="0 0 0.7071067811865476 0.7071067811865476"  # 90 deg about z: camera x = world y, camera y = -world x
{ echo "1.0 0 0 0 $q"; echo "2.0 0 0 0 $q"; } > "$tmp/data/G0/T1_J0_K0/poses.tum"
stem=$tmp/res/DPDT/mix/enforcenet/G0/T1_J0_K0
echo "frame,stamp,E_trans_m" > "$stem.errors.csv"
# Iteration 1: both frames 0.02 m along world -x, i.e. +0.02 m camera y (below).
{ echo "1.0 -0.02 0 0 $q"; echo "2.0 -0.02 0 0 $q"; } > "$stem.iter1.tum"
# Iteration 2: 0.03 m along world y (camera x) and 0.04 m along world -x (camera y).
{ echo "1.0 -0.04 0.03 0 $q"; echo "2.0 -0.04 0.03 0 $q"; } > "$stem.iter2.tum"
out=$("$script" "$tmp/data" "$tmp/res" --height-from 1 --height-offset 0.04)
echo "$out"
[[ "$out" == *"iteration 1 G0: 2 frames, mean E_x +0.0000 E_y +0.0200 E_z +0.0000 m"* ]] || { echo "iteration 1"; exit 1; }
[[ "$out" == *"iteration 2 all: 2 frames, mean E_x +0.0300 E_y +0.0400 E_z +0.0000 m, median |E_x| 0.0300 |E_y| 0.0400"* ]] ||
  { echo "iteration 2"; exit 1; }
[[ "$out" == *"last iteration: 2 frames, E_trans mean 0.0500 median 0.0500 m"* ]] || { echo "last"; exit 1; }
# E_y from iteration 1: hypot(0.03, 0.02); less 0.04: 0.03.
[[ "$out" == *"with E_y from iteration 1: E_trans mean 0.0361 median 0.0361 m"* ]] || { echo "height-from"; exit 1; }
[[ "$out" == *"with E_y less 0.04: E_trans mean 0.0300 median 0.0300 m"* ]] || { echo "height-offset"; exit 1; }
# --tail: frame 2 ends farther off (0.05 m sideways more at iteration 2), the guesses 0.1 m
# ahead (camera z = world z here).
{ echo "1.0 -0.04 0.03 0 $q"; echo "2.0 -0.04 0.08 0 $q"; } > "$stem.iter2.tum"
{ echo "1.0 0 0 0.1 $q"; echo "2.0 0 0 0.1 $q"; } > "$stem.init.txt"
out=$("$script" "$tmp/data" "$tmp/res" --tail 0.06)
echo "$out"
[[ "$out" == *"tail: 1 of 2 frames end more than 0.06 m off: G0/T1_J0_K0:2.0"* ]] || { echo "tail count"; exit 1; }
# Final errors 0.05 and hypot(0.08, 0.04) = 0.0894: the worst tenth (one frame) 64 %.
[[ "$out" == *"the worst tenth (1 frames) carries 64 % of the summed E_trans"* ]] || { echo "tail share"; exit 1; }
# With frame numbers in errors.csv the tail names them.
{ echo "frame,stamp,E_trans_m"; echo "0,1.0,0.05"; echo "7,2.0,0.09"; } > "$stem.errors.csv"
out=$("$script" "$tmp/data" "$tmp/res" --tail 0.06)
[[ "$out" == *"off: G0/T1_J0_K0:7"* ]] || { echo "tail frame names"; exit 1; }
[[ "$out" == *"the guess: all mean |E_x| 0.000 |E_y| 0.000 |E_z| 0.100 m; the tail mean |E_x| 0.000 |E_y| 0.000 |E_z| 0.100 m"* ]] ||
  { echo "tail guess"; exit 1; }
[[ "$out" == *"iteration 2: all mean |E_x| 0.055 |E_y| 0.040 |E_z| 0.000 m; the tail mean |E_x| 0.080 |E_y| 0.040"* ]] ||
  { echo "tail iteration 2"; exit 1; }
out=$("$script" "$tmp/data" "$tmp/res" --tail 1)
[[ "$out" == *"iteration 1: all mean |E_x| 0.000 |E_y| 0.020 |E_z| 0.000 m; the tail no frames"* ]] || { echo "empty tail"; exit 1; }
# --by-route: a second route (J2) whose one frame ends 0.1 m ahead; each route's median
# E_trans per iteration (J0: 0.02 then the median of 0.05 and 0.0894).
mkdir -p "$tmp/data/G0/T1_J2_K0"
echo "1.0 0 0 0 $q" > "$tmp/data/G0/T1_J2_K0/poses.tum"
stem2=$tmp/res/DPDT/mix/enforcenet/G0/T1_J2_K0
{ echo "frame,stamp,E_trans_m"; echo "0,1.0,0.1"; } > "$stem2.errors.csv"
echo "1.0 0 0 0.2 $q" > "$stem2.iter1.tum"
echo "1.0 0 0 0.1 $q" > "$stem2.iter2.tum"
out=$("$script" "$tmp/data" "$tmp/res" --by-route)
[[ "$out" == *"route J0: 2 frames, median E_trans after iterations 1..2: 0.020 0.070 m"* ]] || { echo "by-route J0"; exit 1; }
[[ "$out" == *"route J2: 1 frames, median E_trans after iterations 1..2: 0.200 0.100 m"* ]] || { echo "by-route J2"; exit 1; }
rm -r "$tmp/data/G0/T1_J2_K0" "$stem2".*
rm "$stem.init.txt"
# Errors name what is missing.
rm "$stem.iter1.tum" "$stem.iter2.tum"
if msg=$("$script" "$tmp/data" "$tmp/res" 2>&1); then echo "accepted a run without trace files"; exit 1; fi
[[ "$msg" == *"no T1_J0_K0.iter1.tum"* ]] || { echo "unexpected message: $msg"; exit 1; }
if msg=$("$script" "$tmp/data" "$tmp/nothing" 2>&1); then echo "accepted an empty directory"; exit 1; fi
[[ "$msg" == *"no *.errors.csv under"* ]] || { echo "unexpected message: $msg"; exit 1; }
echo ok
