#!/usr/bin/env bash
# Reference data set of docs/data (issue 10): one sweep per condition, in this order
# (F2 ran first with 2e6 steps; the others with 1.5e6 to fit the session).
# Raw run directories go to ${RUNS:-/work/runs}; docs/data/collect.py copies the tables.
set -u
RUNS=${RUNS:-/work/runs}
# F2_L750: 25 points
plectoneme simulate --force 2 --length 750 --turns 0 1 2 3 4 5 6 6.5 7 7.25 7.5 7.75 8 8.25 8.5 8.75 9 9.5 10 11 12 13 14 15 16 --steps 2000000 --equilibrate 500000 --chains 4 --seed 2026 --workers 2 --no-progress --out $RUNS/F2_L750 > $RUNS/F2_L750.log 2>&1
# F3_L750: 25 points
plectoneme simulate --force 3 --length 750 --turns 0 2 4 6 8 9 10 10.5 10.75 11 11.25 11.5 11.75 12 12.25 12.5 12.75 13 13.5 14 15 16 17 18 19 --steps 1500000 --equilibrate 400000 --chains 4 --seed 2026 --workers 2 --no-progress --out $RUNS/F3_L750 > $RUNS/F3_L750.log 2>&1
# F3_L750_transition: a finer ladder across the 3 pN transition (9-10.5 turns), added
# after the F3_L750 ladder's exchange acceptance there (1-turn steps) proved too low
# F3_L750_transition: 11 points
plectoneme simulate --force 3 --length 750 --turns 8 8.5 9 9.25 9.5 9.75 10 10.25 10.5 11 12 --steps 1500000 --equilibrate 400000 --chains 4 --seed 2026 --workers 2 --no-progress --out $RUNS/F3_L750_transition > $RUNS/F3_L750_transition.log 2>&1
# F1_L750: 21 points
plectoneme simulate --force 1 --length 750 --turns 0 1 2 3 4 4.25 4.5 4.75 5 5.25 5.5 5.75 6 6.25 6.75 7.25 8 9 10 11 12 --steps 1500000 --equilibrate 400000 --chains 4 --seed 2026 --workers 2 --no-progress --out $RUNS/F1_L750 > $RUNS/F1_L750.log 2>&1
# F4_L750: 26 points
plectoneme simulate --force 4 --length 750 --turns 0 2 4 6 8 10 10.5 11 11.25 11.5 11.75 12 12.25 12.5 12.75 13 13.25 13.5 14 14.5 15 16 17 18 19 20 --steps 1500000 --equilibrate 400000 --chains 4 --seed 2026 --workers 2 --no-progress --out $RUNS/F4_L750 > $RUNS/F4_L750.log 2>&1
# F4_L750_transition: a finer ladder across the 4 pN transition, added for the same reason as at 3 pN
plectoneme simulate --force 4 --length 750 --turns 9 9.5 9.75 10 10.25 10.5 10.75 11 11.5 12 13 --steps 1500000 --equilibrate 400000 --chains 4 --seed 2026 --workers 2 --no-progress --out $RUNS/F4_L750_transition > $RUNS/F4_L750_transition.log 2>&1
# F2_L1500 and F1_L1500 (run afterwards, 2026-12-16 16:25 UTC on; 2x the moves for 2x the segments)
# F2_L1500: 21 points
plectoneme simulate --force 2 --length 1500 --turns 0 3 6 9 11 12 12.5 13 13.25 13.5 13.75 14 14.25 14.5 15 16 17 18 19 20 21 --steps 3000000 --equilibrate 800000 --chains 4 --seed 2026 --workers 2 --no-progress --out $RUNS/F2_L1500 > $RUNS/F2_L1500.log 2>&1
# F1_L1500: 20 points
plectoneme simulate --force 1 --length 1500 --turns 0 2 4 6 7 8 8.5 8.75 9 9.25 9.5 9.75 10 10.5 11 12 13 14 15 16 --steps 3000000 --equilibrate 800000 --chains 4 --seed 2026 --workers 2 --no-progress --out $RUNS/F1_L1500 > $RUNS/F1_L1500.log 2>&1
# F2_L375 and F0.5_L750 (third session of 2026-12-16, 19:00 UTC on): the length and force
# ends of issue 11's dependence figure
# F2_L375: 18 points
plectoneme simulate --force 2 --length 375 --turns 0 1 2 3 3.5 3.75 4 4.25 4.5 4.75 5 5.25 5.5 6 7 8 9 10 --steps 1500000 --equilibrate 400000 --chains 4 --seed 2026 --workers 2 --no-progress --out $RUNS/F2_L375 > $RUNS/F2_L375.log 2>&1
# F0.5_L750: 20 points
plectoneme simulate --force 0.5 --length 750 --turns 0 1 2 2.5 2.75 3 3.25 3.5 3.75 4 4.25 4.5 5 5.5 6 6.5 7 8 9 10 --steps 1500000 --equilibrate 400000 --chains 4 --seed 2026 --workers 2 --no-progress --out $RUNS/F0.5_L750 > $RUNS/F0.5_L750.log 2>&1
# F2_L1500_transition and F1_L1500_transition: finer and 2x longer ladders across the
# 1500-nm transitions, whose main-ladder points there were flagged (as at 3 and 4 pN)
plectoneme simulate --force 2 --length 1500 --turns 12 12.5 12.75 13 13.25 13.5 13.75 14 14.5 15 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2027 --workers 2 --no-progress --out $RUNS/F2_L1500_transition > $RUNS/F2_L1500_transition.log 2>&1
# F2_L750_transition and F1_L750_transition (20:06 UTC on): the 1500-nm transition ladder
# at 6e6 moves moved the simulated 2 pN jump from 57.9 +- 4.5 to 66.3 +- 2.4 nm, so the
# 750-nm transitions are rerun the same way (the calibration condition first)
plectoneme simulate --force 2 --length 750 --turns 6.5 6.75 7 7.25 7.5 7.75 8 8.5 9 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2027 --workers 2 --no-progress --out $RUNS/F2_L750_transition > $RUNS/F2_L750_transition.log 2>&1
plectoneme simulate --force 1 --length 750 --turns 4.25 4.5 4.75 5 5.25 5.5 5.75 6 6.5 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2027 --workers 2 --no-progress --out $RUNS/F1_L750_transition > $RUNS/F1_L750_transition.log 2>&1
# F4_L750_plateau: 4x longer runs over the 4 pN post-buckling window (11-17 turns), where 11
# of the 12 main-ladder points were flagged not equilibrated and the torque rose by
# 0.16 pN nm per turn (scripts/plateau_partition.py): is the rise the simulation's?
plectoneme simulate --force 4 --length 750 --turns 11 12 13 14 15 16 17 --steps 6000000 --equilibrate 2000000 --chains 4 --seed 2027 --workers 2 --no-progress --out $RUNS/F4_L750_plateau > $RUNS/F4_L750_plateau.log 2>&1
plectoneme simulate --force 2 --length 375 --turns 3.5 3.75 4 4.25 4.5 4.75 5 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2027 --workers 2 --no-progress --out $RUNS/F2_L375_transition > $RUNS/F2_L375_transition.log 2>&1
# planned in the third session, run in the fourth (below): F1_L1500_transition and transition
# ladders of this length for 0.5, 3 and 4 pN
# fourth session of 2026-12-16 (21:49 UTC on): 4x longer ladders across the transitions
# still resting on main-ladder values (0.5 pN; 3 and 4 pN, whose jump errors were 10.3 and
# 8.5 nm; 1 pN at 1500 nm), seed 2027, 6e6 + 1e6 moves per chain; collect.py applies the
# "_transition_long" ladders after the "_transition" ones and before the "_plateau" one
# (4 pN: the plateau ladder's 2e6-move equilibration wins its shared turns 11 and 12)
plectoneme simulate --force 0.5 --length 750 --turns 3 3.25 3.5 3.75 4 4.25 4.5 5 5.5 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2027 --workers 1 --no-progress --out $RUNS/F0.5_L750_transition > $RUNS/F0.5_L750_transition.log 2>&1
plectoneme simulate --force 3 --length 750 --turns 8 8.5 8.75 9 9.25 9.5 9.75 10 10.5 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2027 --workers 1 --no-progress --out $RUNS/F3_L750_transition_long > $RUNS/F3_L750_transition_long.log 2>&1
plectoneme simulate --force 1 --length 1500 --turns 8.5 8.75 9 9.25 9.5 10 10.5 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2027 --workers 2 --no-progress --out $RUNS/F1_L1500_transition > $RUNS/F1_L1500_transition.log 2>&1
plectoneme simulate --force 4 --length 750 --turns 9.75 10 10.25 10.5 10.75 11 11.25 11.5 12 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2027 --workers 2 --no-progress --out $RUNS/F4_L750_transition_long > $RUNS/F4_L750_transition_long.log 2>&1
# F2_L3000 (started 23:51 UTC at the end of the fourth session, collected in the first session of
# 2026-12-17 (resumed from its checkpoints at 00:18): the
# 3000-nm point of issue 11's length line; ~2 h on both cores; rerun to resume)
plectoneme simulate --force 2 --length 3000 --turns 0 12 20 23 24 24.5 25 25.5 26 27 29 32 --steps 6000000 --equilibrate 1600000 --chains 4 --seed 2026 --workers 2 --no-progress --out $RUNS/F2_L3000 > $RUNS/F2_L3000.log 2>&1
# F2_L3000_transition: planned at the end of the first session of 2026-12-17 as 12 points
# 23-27 turns, 2.4e7 + 4e6 moves (4x longer, ~7 h on both cores); its machine was shut down
# with the checkpoints and the raw runs of every condition (docs/data keeps their tables).
# Run instead in the second session of 2026-12-18 (12:35 UTC on, ~2 h on both cores), 5
# points across the transition at 2x the main ladder's moves; collect.py --base docs/data
# merges it onto the main ladder's rows of the tables:
plectoneme simulate --force 2 --length 3000 --turns 24 24.5 25 25.5 26 --steps 12000000 --equilibrate 3000000 --chains 4 --seed 2027 --workers 2 --no-progress --out $RUNS/F2_L3000_transition > $RUNS/F2_L3000_transition.log 2>&1
# F2_L3000_plateau (third session of 2026-12-18, 14:51-15:55 UTC on both cores): 6 points over
# the 3000-nm post-buckling window (26.1-31.1 turns, where the later buckling of the 2x
# transition ladder had left only the 27- and 29-turn points), the main ladder's moves;
# merged by collect.py --base docs/data (the "_plateau" ladder wins its turns)
plectoneme simulate --force 2 --length 3000 --turns 26.5 27.5 28 28.5 30 31 --steps 6000000 --equilibrate 1600000 --chains 4 --seed 2027 --workers 2 --no-progress --out $RUNS/F2_L3000_plateau > $RUNS/F2_L3000_plateau.log 2>&1
# F2_L3000_plateau_long (third session of 2026-12-18, 16:05-16:44 UTC): the two points of
# that ladder whose chains disagreed most (26.5 turns: P(buckled) 0.80 / 1.00 / 0.59 / 0.16),
# 2x its moves, seed 2028; collect.py applies it after "_plateau" (unknown suffixes come last)
plectoneme simulate --force 2 --length 3000 --turns 26.5 27.5 --steps 12000000 --equilibrate 3000000 --chains 4 --seed 2028 --workers 2 --no-progress --out $RUNS/F2_L3000_plateau_long > $RUNS/F2_L3000_plateau_long.log 2>&1
# fourth session of 2026-12-18 (17:07 UTC on, one core each): a new condition on the force
# line between 0.5 and 1 pN (main ladder, then a 4x transition ladder; the models'
# predictions for it were committed before it finished: docs/predictions/F0.75_L750.json),
# and the calibration condition's transition ladder again with another seed, an
# independent check of its errors (scripts/replica_check.py; not merged into F2_L750)
plectoneme simulate --force 0.75 --length 750 --turns 0 1 2 3 3.5 3.75 4 4.25 4.5 4.75 5 5.25 5.5 6 6.5 7 8 9 10 11 --steps 1500000 --equilibrate 400000 --chains 4 --seed 2026 --workers 1 --no-progress --out $RUNS/F0.75_L750 > $RUNS/F0.75_L750.log 2>&1
plectoneme simulate --force 0.75 --length 750 --turns 3.5 3.75 4 4.25 4.5 4.75 5 5.5 6 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2027 --workers 1 --no-progress --out $RUNS/F0.75_L750_transition_long > $RUNS/F0.75_L750_transition_long.log 2>&1
plectoneme simulate --force 2 --length 750 --turns 6.5 6.75 7 7.25 7.5 7.75 8 8.5 9 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2029 --workers 1 --no-progress --out $RUNS/F2_L750_replica > $RUNS/F2_L750_replica.log 2>&1
# and (18:23 UTC on, one core) replicas of the 375-nm and 1 pN, 750 nm transition ladders
plectoneme simulate --force 2 --length 375 --turns 3.5 3.75 4 4.25 4.5 4.75 5 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2029 --workers 1 --no-progress --out $RUNS/F2_L375_replica > $RUNS/F2_L375_replica.log 2>&1
plectoneme simulate --force 1 --length 750 --turns 4.25 4.5 4.75 5 5.25 5.5 5.75 6 6.5 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2029 --workers 1 --no-progress --out $RUNS/F1_L750_replica > $RUNS/F1_L750_replica.log 2>&1
# first session of 2026-12-23 (20:09 UTC on, one core each): a second replica of the calibration
# condition's transition ladder (seed 2030; the first replica, seed 2029, had moved its jump by
# 3.3 errors), and a replica of the 0.5 pN transition ladder (seed 2029; 21:10 UTC on), the
# condition with the largest miss; neither merged (scripts/replica_check.py)
plectoneme simulate --force 2 --length 750 --turns 6.5 6.75 7 7.25 7.5 7.75 8 8.5 9 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2030 --workers 1 --no-progress --out $RUNS/F2_L750_replica2 > $RUNS/F2_L750_replica2.log 2>&1
plectoneme simulate --force 0.5 --length 750 --turns 3 3.25 3.5 3.75 4 4.25 4.5 5 5.5 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2029 --workers 1 --no-progress --out $RUNS/F0.5_L750_replica > $RUNS/F0.5_L750_replica.log 2>&1
# second session of 2026-12-23 (23:15 UTC on, one core): a replica of the 0.75 pN transition
# ladder (seed 2029), the condition with the second-largest jump miss; not merged
plectoneme simulate --force 0.75 --length 750 --turns 3.5 3.75 4 4.25 4.5 4.75 5 5.5 6 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2029 --workers 1 --no-progress --out $RUNS/F0.75_L750_replica > $RUNS/F0.75_L750_replica.log 2>&1
# the same session, 23:25 UTC on, the other core: a replica of the 1 pN, 1500 nm transition
# ladder (seed 2029), a jump miss of the domains model (+13%); not merged
plectoneme simulate --force 1 --length 1500 --turns 8.5 8.75 9 9.25 9.5 10 10.5 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2029 --workers 1 --no-progress --out $RUNS/F1_L1500_replica > $RUNS/F1_L1500_replica.log 2>&1
# the same session: a replica of the 0.5 pN main ladder's post-buckling points (the slope's
# window, 4.9-9.9 turns; same moves as F0.5_L750, seed 2029), the slope miss (-7.5%, 3.1 errors); not merged
plectoneme simulate --force 0.5 --length 750 --turns 4.5 5 5.5 6 6.5 7 8 9 10 --steps 1500000 --equilibrate 400000 --chains 4 --seed 2029 --workers 1 --no-progress --out $RUNS/F0.5_L750_plateau_replica > $RUNS/F0.5_L750_plateau_replica.log 2>&1
# the same session, 00:33 UTC on, one core each: third ladders (seed 2030) of the 1 pN,
# 1500 nm and 0.75 pN transitions, whose replicas moved buckling (z = -2.8) and the jump
# (z = -2.8); not merged
plectoneme simulate --force 1 --length 1500 --turns 8.5 8.75 9 9.25 9.5 10 10.5 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2030 --workers 1 --no-progress --out $RUNS/F1_L1500_replica2 > $RUNS/F1_L1500_replica2.log 2>&1
plectoneme simulate --force 0.75 --length 750 --turns 3.5 3.75 4 4.25 4.5 4.75 5 5.5 6 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2030 --workers 1 --no-progress --out $RUNS/F0.75_L750_replica2 > $RUNS/F0.75_L750_replica2.log 2>&1
# 2026-12-24, 02:08 UTC on, one core each: third ladders (seed 2030) of the 0.5 pN and
# 1 pN (750 nm) transitions, the two largest jump misses with only two ladders each; not merged
plectoneme simulate --force 0.5 --length 750 --turns 3 3.25 3.5 3.75 4 4.25 4.5 5 5.5 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2030 --workers 1 --no-progress --out $RUNS/F0.5_L750_replica2 > $RUNS/F0.5_L750_replica2.log 2>&1
plectoneme simulate --force 1 --length 750 --turns 4.25 4.5 4.75 5 5.25 5.5 5.75 6 6.5 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2030 --workers 1 --no-progress --out $RUNS/F1_L750_replica2 > $RUNS/F1_L750_replica2.log 2>&1
# 2026-12-24, 02:48 UTC on, one core each: a third ladder of the 0.5 pN plateau points (the
# slope miss, two ladders so far) and of the 2 pN, 375 nm transition (two ladders); not merged
plectoneme simulate --force 0.5 --length 750 --turns 4.5 5 5.5 6 6.5 7 8 9 10 --steps 1500000 --equilibrate 400000 --chains 4 --seed 2030 --workers 1 --no-progress --out $RUNS/F0.5_L750_plateau_replica2 > $RUNS/F0.5_L750_plateau_replica2.log 2>&1
plectoneme simulate --force 2 --length 375 --turns 3.5 3.75 4 4.25 4.5 4.75 5 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2030 --workers 1 --no-progress --out $RUNS/F2_L375_replica2 > $RUNS/F2_L375_replica2.log 2>&1
# 2026-12-24, 03:06 UTC on, one core each: first replicas (seed 2029) of the 3 and 4 pN
# transition ladders (F3_L750_transition_long, F4_L750_transition_long), which had none; not merged
plectoneme simulate --force 3 --length 750 --turns 8 8.5 8.75 9 9.25 9.5 9.75 10 10.5 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2029 --workers 1 --no-progress --out $RUNS/F3_L750_replica > $RUNS/F3_L750_replica.log 2>&1
plectoneme simulate --force 4 --length 750 --turns 9.75 10 10.25 10.5 10.75 11 11.25 11.5 12 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2029 --workers 1 --no-progress --out $RUNS/F4_L750_replica > $RUNS/F4_L750_replica.log 2>&1
# 2026-12-24, 03:41 UTC on, one core each: second replicas (seed 2030) of the 3 and 4 pN
# transition ladders; not merged
plectoneme simulate --force 3 --length 750 --turns 8 8.5 8.75 9 9.25 9.5 9.75 10 10.5 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2030 --workers 1 --no-progress --out $RUNS/F3_L750_replica2 > $RUNS/F3_L750_replica2.log 2>&1
plectoneme simulate --force 4 --length 750 --turns 9.75 10 10.25 10.5 10.75 11 11.25 11.5 12 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2030 --workers 1 --no-progress --out $RUNS/F4_L750_replica2 > $RUNS/F4_L750_replica2.log 2>&1
# 2026-12-24, second session (04:22 UTC on, one core each): a new condition, F = 5 pN at
# 750 nm, where the domains model warns that its domains sit beyond the end loop's eq.-18 cut
# (m > 0.56): the main sweep, its 4x longer transition ladder (seed 2027, as at 3-4 pN), then
# the post-buckling window at 4x the moves (as F4_L750_plateau)
plectoneme simulate --force 5 --length 750 --turns 0 2 4 6 8 10 11 11.5 11.75 12 12.25 12.5 12.75 13 13.5 14 15 16 17 18 19 20 --steps 1500000 --equilibrate 400000 --chains 4 --seed 2026 --workers 1 --no-progress --out $RUNS/F5_L750 > $RUNS/F5_L750.log 2>&1
plectoneme simulate --force 5 --length 750 --turns 11 11.25 11.5 11.75 12 12.25 12.5 12.75 13 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2027 --workers 1 --no-progress --out $RUNS/F5_L750_transition_long > $RUNS/F5_L750_transition_long.log 2>&1
plectoneme simulate --force 5 --length 750 --turns 13 14 15 16 17 18 19 --steps 6000000 --equilibrate 2000000 --chains 4 --seed 2027 --workers 1 --no-progress --out $RUNS/F5_L750_plateau > $RUNS/F5_L750_plateau.log 2>&1
# the same session, 05:09 UTC on, one core: the 5 pN transition ladder at 6e6 moves did not
# equilibrate (straight- and buckled-start chains disagree at 11-12.5 turns, chains
# inconsistent), so a 3x longer ladder over its middle (collect.py applies it last)
plectoneme simulate --force 5 --length 750 --turns 11.5 11.75 12 12.25 12.5 --steps 18000000 --equilibrate 3000000 --chains 4 --seed 2028 --workers 1 --no-progress --out $RUNS/F5_L750_transition_xl > $RUNS/F5_L750_transition_xl.log 2>&1
# the same session, 05:31 UTC on, the other core: a replica of that ladder (seed 2029; not merged)
plectoneme simulate --force 5 --length 750 --turns 11.5 11.75 12 12.25 12.5 --steps 18000000 --equilibrate 3000000 --chains 4 --seed 2029 --workers 1 --no-progress --out $RUNS/F5_L750_transition_xl_replica > $RUNS/F5_L750_transition_xl_replica.log 2>&1
# the same session, 06:17 UTC on, both cores: a second replica of it (seed 2030; not merged; 24 min)
plectoneme simulate --force 5 --length 750 --turns 11.5 11.75 12 12.25 12.5 --steps 18000000 --equilibrate 3000000 --chains 4 --seed 2030 --workers 2 --no-progress --out $RUNS/F5_L750_transition_xl_replica2 > $RUNS/F5_L750_transition_xl_replica2.log 2>&1
# F0.4_L750 (third session of 2026-12-24, 07:46 UTC on): a blind test of the domains
# model's end-loop option (eq. D7) against its default, where they differ most (the jump:
# 47 against 27 nm, docs/predictions/F0.4_L750.json, committed before these finished); the
# main sweep and a 4x longer transition ladder, one worker each, side by side
plectoneme simulate --force 0.4 --length 750 --turns 0 1 2 2.5 2.75 3 3.25 3.5 3.75 4 4.25 4.5 5 5.5 6 6.5 7 8 9 10 --steps 1500000 --equilibrate 400000 --chains 4 --seed 2026 --workers 1 --no-progress --out $RUNS/F0.4_L750 > $RUNS/F0.4_L750.log 2>&1 &
plectoneme simulate --force 0.4 --length 750 --turns 3 3.25 3.5 3.75 4 4.25 4.5 5 5.5 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2027 --workers 1 --no-progress --out $RUNS/F0.4_L750_transition > $RUNS/F0.4_L750_transition.log 2>&1
wait
# the same session, 08:13 UTC on, the core the main sweep freed: a replica of the 0.4 pN
# transition ladder (seed 2028; not merged; 38 min)
plectoneme simulate --force 0.4 --length 750 --turns 3 3.25 3.5 3.75 4 4.25 4.5 5 5.5 --steps 6000000 --equilibrate 1000000 --chains 4 --seed 2028 --workers 1 --no-progress --out $RUNS/F0.4_L750_transition_replica > $RUNS/F0.4_L750_transition_replica.log 2>&1
# the same session, 08:55 UTC on, both cores: a 4x longer ladder over the 0.4 pN
# post-buckling window (the main sweep's points there are flagged), merged as "plateau"
plectoneme simulate --force 0.4 --length 750 --turns 4.5 5 5.5 6 6.5 7 7.5 8 8.5 9 9.5 10 --steps 6000000 --equilibrate 2000000 --chains 4 --seed 2027 --workers 2 --no-progress --out $RUNS/F0.4_L750_plateau > $RUNS/F0.4_L750_plateau.log 2>&1
# F0.5_L1500 (fourth session of 2026-12-24, 10:04 UTC on, both cores): a blind test of the
# default model (end loop of eq. D7) at low force and twice the length, where every miss
# at 750 nm is (predictions in docs/predictions/F0.5_L1500.json, committed before the start)
plectoneme simulate --force 0.5 --length 1500 --turns 0 2 4 5 5.5 6 6.25 6.5 6.75 7 7.25 7.5 7.75 8 8.5 9 10 11 12 13 --steps 3000000 --equilibrate 800000 --chains 4 --seed 2026 --workers 2 --no-progress --out $RUNS/F0.5_L1500 > $RUNS/F0.5_L1500.log 2>&1
# the same session, 11:10 UTC on, both cores: a longer transition ladder at 0.5 pN, 1500 nm
# (the main sweep's jump error is 3.4 nm and two of its transition points are flagged)
plectoneme simulate --force 0.5 --length 1500 --turns 5.5 5.75 6 6.25 6.5 6.75 7 7.25 7.5 --steps 5000000 --equilibrate 1000000 --chains 4 --seed 2027 --workers 2 --no-progress --out $RUNS/F0.5_L1500_transition > $RUNS/F0.5_L1500_transition.log 2>&1
# F0.75_L1500 (fifth session of 2026-12-24, 12:19 UTC on, both cores): a blind test of the
# default model at 0.75 pN and twice the length, where the 750-nm jump misses by -10%
# (predictions in docs/predictions/F0.75_L1500.json, committed before the start); the main
# ladder (unbuckled, plateau) and then a longer transition ladder, one after the other
plectoneme simulate --force 0.75 --length 1500 --turns 0 2 4 6 9.5 10 10.5 11 12 13 14 15 --steps 3000000 --equilibrate 800000 --chains 4 --seed 2026 --workers 2 --no-progress --out $RUNS/F0.75_L1500 > $RUNS/F0.75_L1500.log 2>&1
plectoneme simulate --force 0.75 --length 1500 --turns 7 7.25 7.5 7.75 8 8.25 8.5 8.75 9 --steps 5000000 --equilibrate 1000000 --chains 4 --seed 2027 --workers 2 --no-progress --out $RUNS/F0.75_L1500_transition > $RUNS/F0.75_L1500_transition.log 2>&1
# F0.4_L1500 (fifth session of 2026-12-24, after F0.75_L1500, both cores): a blind test of the
# default at 0.4 pN and twice the length, where the 750-nm slope, plateau and overshoot miss
# by 5.0-5.4% (predictions in docs/predictions/F0.4_L1500.json, committed before the start);
# the main ladder (unbuckled, plateau) and then a transition ladder, one after the other.
# (A replica of F0.75_L1500_transition, seed 2028, was started and stopped after 3 minutes
# to give the cores to this condition; nothing of it was kept.)
plectoneme simulate --force 0.4 --length 1500 --turns 0 2 4 8 9 10 11 12 13 --steps 4000000 --equilibrate 1000000 --chains 4 --seed 2026 --workers 2 --no-progress --out $RUNS/F0.4_L1500 > $RUNS/F0.4_L1500.log 2>&1
# (the transition ladder planned here, 10 points at 5-7.5 turns with 5e6 + 1e6 moves, was
# replaced before it started by this shorter one, so that it would finish within the session)
plectoneme simulate --force 0.4 --length 1500 --turns 5.5 5.75 6 6.25 6.5 6.75 7 --steps 4000000 --equilibrate 1000000 --chains 4 --seed 2027 --workers 2 --no-progress --out $RUNS/F0.4_L1500_transition > $RUNS/F0.4_L1500_transition.log 2>&1
# F0.6_L1050 (sixth session of 2026-12-24, from 14:56 UTC, both cores): a blind test of the
# default with the curls of eq. D7' (finding 22) at a force and a length no condition had
# (predictions in docs/predictions/F0.6_L1050.json, committed before the start; 1000 nm,
# planned first, is not a whole number of 3-nm segments); the
# transition ladder first, then the main ladder (unbuckled, plateau), one after the other
plectoneme simulate --force 0.6 --length 1050 --turns 4.75 5 5.25 5.5 5.75 6 6.25 6.5 6.75 --steps 4000000 --equilibrate 1000000 --chains 4 --seed 2027 --workers 2 --no-progress --out $RUNS/F0.6_L1050_transition > $RUNS/F0.6_L1050_transition.log 2>&1
plectoneme simulate --force 0.6 --length 1050 --turns 0 2 3.5 7 8 9 10 11 12 --steps 3000000 --equilibrate 800000 --chains 4 --seed 2026 --workers 2 --no-progress --out $RUNS/F0.6_L1050 > $RUNS/F0.6_L1050.log 2>&1
# the same session, after F0.6_L1050, both cores: a replica of the 0.75 pN, 1500-nm
# transition ladder (seed 2028; not merged; scripts/replica_check.py)
plectoneme simulate --force 0.75 --length 1500 --turns 7 7.25 7.5 7.75 8 8.25 8.5 8.75 9 --steps 5000000 --equilibrate 1000000 --chains 4 --seed 2028 --workers 2 --no-progress --out $RUNS/F0.75_L1500_transition_replica > $RUNS/F0.75_L1500_transition_replica.log 2>&1
# the same session, after that replica, both cores: a replica of the 0.6 pN, 1050-nm
# transition ladder (seed 2028; not merged)
plectoneme simulate --force 0.6 --length 1050 --turns 4.75 5 5.25 5.5 5.75 6 6.25 6.5 6.75 --steps 4000000 --equilibrate 1000000 --chains 4 --seed 2028 --workers 2 --no-progress --out $RUNS/F0.6_L1050_transition_replica > $RUNS/F0.6_L1050_transition_replica.log 2>&1
# the same session, 16:52 UTC on, both cores: a replica of the 0.4 pN, 1500-nm transition
# ladder (seed 2028; not merged)
plectoneme simulate --force 0.4 --length 1500 --turns 5.5 5.75 6 6.25 6.5 6.75 7 --steps 4000000 --equilibrate 1000000 --chains 4 --seed 2028 --workers 2 --no-progress --out $RUNS/F0.4_L1500_transition_replica > $RUNS/F0.4_L1500_transition_replica.log 2>&1
# F3_L1500 (seventh session of 2026-12-24, 17:44 UTC on, both cores): a blind condition,
# the models' numbers committed first in docs/predictions/F3_L1500.json; main ladder, then
# the transition ladder
plectoneme simulate --force 3 --length 1500 --turns 0 4 8 12 14 15 18 19 20 21 22 23 --steps 3000000 --equilibrate 800000 --chains 4 --seed 2026 --workers 2 --no-progress --out $RUNS/F3_L1500 > $RUNS/F3_L1500.log 2>&1
plectoneme simulate --force 3 --length 1500 --turns 15.5 15.75 16 16.25 16.5 16.75 17 17.25 17.5 --steps 5000000 --equilibrate 1000000 --chains 4 --seed 2027 --workers 2 --no-progress --out $RUNS/F3_L1500_transition > $RUNS/F3_L1500_transition.log 2>&1
# the same session, 18:44 UTC on, both cores: a replica of the F3_L1500 transition ladder
# (seed 2028; not merged): its four chains disagreed at every point (one buckled at ~16.1
# turns, another at ~16.85), so the scatter between ladders is the honest error
plectoneme simulate --force 3 --length 1500 --turns 15.5 15.75 16 16.25 16.5 16.75 17 17.25 17.5 --steps 5000000 --equilibrate 1000000 --chains 4 --seed 2028 --workers 2 --no-progress --out $RUNS/F3_L1500_transition_replica > $RUNS/F3_L1500_transition_replica.log 2>&1
# F3_L1500_plateau (after the replica): the main ladder's 18-23 turns came out
# unequilibrated at 3e6 moves, so the post-buckling window again at 2x the moves and 2.5x
# the equilibration (as F4_L750_plateau); the "_plateau" ladder wins its turns
plectoneme simulate --force 3 --length 1500 --turns 18 19 20 21 22 23 --steps 6000000 --equilibrate 2000000 --chains 4 --seed 2027 --workers 2 --no-progress --out $RUNS/F3_L1500_plateau > $RUNS/F3_L1500_plateau.log 2>&1
# The machine of the seventh session of 2026-12-24 was shut down at its end: the raw runs
# of every condition went with it, as in the first session of 2026-12-17 (docs/data keeps
# their tables; the replicas' comparisons are in docs/figures/replica*.json).
# F3_L1500_transition_long (eighth session of 2026-12-24, 20:07 UTC on, both cores): the
# blind condition's transition, least converged of the reference set (its chains disagreed
# at every point), again at 3.2x the moves per chain and 4x the equilibration on the 7
# points around the crossing (seed 2029); merged onto docs/data with
# `python docs/data/collect.py /work/runs --base docs/data`; it wins its turns over the
# "_transition" ladder
plectoneme simulate --force 3 --length 1500 --turns 16 16.25 16.5 16.75 17 17.25 17.5 --steps 16000000 --equilibrate 4000000 --chains 4 --seed 2029 --workers 2 --no-progress --out $RUNS/F3_L1500_transition_long > $RUNS/F3_L1500_transition_long.log 2>&1
# F2_L1500_transition_long (the same session, 21:40 UTC on, both cores): the 3 pN, 1500-nm
# ladder's buckled state moved by 8-13 nm with 4x the equilibration, so the 2 pN, 1500-nm
# transition (6e6 + 1e6 moves before) again at 2x the moves and 4x the equilibration on
# its 5 points around the crossing (seed 2029)
plectoneme simulate --force 2 --length 1500 --turns 12.75 13 13.25 13.5 13.75 --steps 12000000 --equilibrate 4000000 --chains 4 --seed 2029 --workers 2 --no-progress --out $RUNS/F2_L1500_transition_long > $RUNS/F2_L1500_transition_long.log 2>&1
# F2_L1500_plateau (ninth session of 2026-12-24, 22:47 UTC on, both cores): the 2 pN,
# 1500-nm post-buckling points (the main ladder's, 3e6 moves after 8e5, several flagged,
# and the transition ladder's at 14, 14.5, 15 turns, 6e6 after 1e6; the slope of the
# eighth session, -36.0 +- 1.0 nm/turn, passed or missed by a window edge) again with
# 6e6 moves after 2e6 over the whole slope and plateau window, buckling + 1 to + 6 turns
# (seed 2030); a "_plateau" ladder wins the turns it shares with the others (collect.py)
plectoneme simulate --force 2 --length 1500 --turns 14 14.25 14.5 15 15.5 16 16.5 17 17.5 18 18.5 19 19.5 --steps 6000000 --equilibrate 2000000 --chains 4 --seed 2030 --workers 2 --no-progress --out $RUNS/F2_L1500_plateau > $RUNS/F2_L1500_plateau.log 2>&1
# F0.4_L750_plateau_replica (the same session, 00:22 UTC on, both cores): an independent
# replica of the 0.4 pN, 750-nm plateau window, not merged (scripts/replica_check.py;
# docs/simulation.md 4.29)
plectoneme simulate --force 0.4 --length 750 --turns 4.5 5 5.5 6 6.5 7 7.5 8 8.5 9 9.5 10 --steps 4000000 --equilibrate 1500000 --chains 4 --seed 2031 --workers 2 --no-progress --out $RUNS/F0.4_L750_plateau_replica > $RUNS/F0.4_L750_plateau_replica.log 2>&1
# F5_L750_transition_xxl (the session of 2026-12-25, 01:29 UTC on, both cores): the 5 pN
# transition, the domains model's one reference miss, measured again on the xl ladder's
# 5 points with 6 chains and 1.7x the moves per chain (seed 2032; first started at 01:14
# with 8 chains and stopped before any chain finished: it would not have ended in the
# session); merged after the xl ladder, so it wins its turns (docs/simulation.md 4.30;
# rule fixed before it finished)
plectoneme simulate --force 5 --length 750 --turns 11.5 11.75 12 12.25 12.5 --steps 32000000 --equilibrate 4000000 --chains 6 --seed 2032 --workers 2 --no-progress --out $RUNS/F5_L750_transition_xxl > $RUNS/F5_L750_transition_xxl.log 2>&1
