# Issue 27: the fraction of the flexible demo's cases whose line breaks. The flexible demo (scenarios/
# demo_flexible.yaml: the demo's exchange with a braided Zylon HM line, 10 segments per sub-span, undamped) with
# the line breaking at its strength (tether.break_at_strength), the fibre's 5.8 GPa: its taper is sized at
# 2.9 GPa, half of it. The Monte Carlo of sweeps/demo_flexible_monte_carlo.yaml: the same parameter paths, seed
# and throws (moved to a time trigger about the line's own alignment at 7,856.266 s), with the angle error widened.
#
# Why widened: at the demo's own errors (alpha ~ N(0, 1 mrad)) the line never comes near breaking. In the first
# 12 of those draws no line breaks and the largest stress is 3.96 to 4.21 GPa, 0.68 to 0.73 of the strength (at
# 81.3 s, the captures' ringing back in phase, or after the throws, in their recoil), and the speed error hardly
# moves it (dv = +-20 m/s: -1 %). The angle error does (P2 arrives with a velocity component along the line):
# about 30 MPa per mrad near 0, 5.67 GPa at 60 mrad in the first 200 s and 6.56 GPa at 75 mrad (runs of
# demo_flexible with alpha alone changed). So alpha is drawn from N(0, 40 mrad), 40 times the demo's (the
# same draws scaled: one stream per distribution from the seed), for a tail past the strength; dv ~ N(0, 0.05
# m/s) and the release timing ~ N(0, 0.1 s) as the demo's.
#
# The duration is the demo's whole 9,000 s: the break is not only at the captures. The undamped line rings for
# the whole carry, and its modes come back into phase: at 60 mrad the stress reaches 5.91 GPa at 4,554 s, past
# the first 200 s's 5.67, and at 75 mrad the recoil after the throws reaches 6.00 GPa at 8,535 s. A case takes
# 12 to 33 s on a loaded 2-core machine (the strength watch is evaluated at every solver step: 5 to 7 s
# without it), and one whose line breaks 75 to 112 s (its pieces flown on, the rest breaking again).
#
# The result: line_broke (summary.md's flags and the fraction below), each case's largest stress over the
# strength (peak_stress_ratio; peak_stress in Pa and its time peak_stress_time, as the solver's steps saw them:
# 1 at its first break for a line that breaks) and what flew off (released[strength_break.end1] and so on). A
# case whose line breaks ends at its throw, refused (status event_refused: the end it throws has lost its
# payload with the broken line). `make sweep-demo-flexible-break` runs the first 20: 2 break (10 %), at 16.6
# and 17.3 s, in the captures' shock (alpha 65 and 90 mrad); the others peak at 0.69 to 0.99 of the strength.
name: demo_flexible_break
description: "Flexible demo (Zylon, lumped) breaking at its fibre's 5.8 GPa under widened capture angle errors"
base: ../scenarios/demo_flexible.yaml
overrides:
  events[throw_p1].trigger: time
  events[throw_p2].trigger: time
  tether.break_at_strength: true
  tether.strength: 5.8e9                     # Pa: Zylon HM's fibre, twice the taper's sizing stress
parameters:
  - path: events[catch_p2].velocity.dv       # m/s
    name: dv
    unit: m/s
    normal: {mean: 0.0, std: 0.05}
  - path: events[catch_p2].velocity.alpha    # rad: widened, 40 times the demo's 1 mrad
    name: alpha
    unit: rad
    normal: {mean: 0.0, std: 0.04}
  - path:                                    # s, one group: both ends thrown at once
      - events[throw_p1].time
      - events[throw_p2].time
    name: release_time
    unit: s
    normal: {mean: 7856.266187891336, std: 0.1}
samples: 1000
seed: 20170414                               # the demo Monte Carlo's: the same draws, alpha's scaled
metrics: [line_cut, peak_stress, released_orbits, ended_early]
fractions:
  - name: the line breaks at its fibre's strength (5.8 GPa)
    column: line_broke
    min: 1.0                                 # a flag: true is 1
