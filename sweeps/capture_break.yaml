# Issue 27: the fraction of captures whose line breaks. F6's capture shock (the Sun tether in Zylon HM, its taper
# sized at the fibre's 5.8 GPa for S8's design load) with P1 caught at end 1 alone and the line breaking at its
# strength (tether.break_at_strength). The line is given a strength of 7.55 GPa, 1.30 times the stress its taper
# was sized at: the shock of an exact capture (dv = 0) peaks at 7.52 GPa, near end 1's tip 8.5 s after it, and
# each m/s of the payload's speed error adds about 3 MPa (0.054 % of the strength as the taper was sized), so
# the line breaks for a speed error beyond about +10 m/s. A grid of speed errors from -40 to +40 m/s: the
# two fastest break (summary.md's line_broke: 2 of 5), the exact capture and the slower ones do not.
# Each case takes 2 to 4 s; the flexible demo's line (demo_flexible) takes minutes a case (docs/sweeps.md).
name: capture_break
base: ../scenarios/f6_capture_shock.yaml
overrides:
  tether.break_at_strength: true
  tether.strength: 7.55e9             # Pa: 1.30 times the 5.8 GPa the taper was sized at
  events:                             # P1 alone, at end 1
    - id: catch_p1
      kind: capture
      end: 1
      trigger: time
      time: 0.0
      mass: 500.0
      velocity: {mode: ideal}
parameters:
  - path: events[catch_p1].velocity.dv
    name: dv
    unit: m/s
    range: {start: -40.0, stop: 40.0, step: 20.0}
metrics: [line_cut, released_orbits, ended_early]
