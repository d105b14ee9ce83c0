# The demo's cislunar exchange (scenarios/demo.yaml) with a real fibre, on the lumped-mass model
# (docs/flexible.md): the tether catches P1 (end 1, from a lunar transfer orbit) and P2 (end 2, from Earth,
# dv = 0.05 m/s, alpha = 1 mrad) at perigee with the tether vertical, carries them for one orbit and throws
# both at the next perigee (P1 down; P2 up, but not to the Moon: the rigid demo's P2 reaches 0.9999 of the
# Moon's distance, this one's overshoots it (1,040,116 km in a run today, 556,000 to 1,280,000 km at other
# tolerances: the ringing tip's velocity at the throw is not settled, docs/flexible.md section 7; the sweep
# sweeps/demo_flexible_monte_carlo.yaml gives its distribution): the spin stretches the line by up to 234 m and
# rings it, the spin falls from 0.2308 to 0.2244 rad/s, and P2 leaves 65 m/s faster. `tether bag summary`
# tells it against this scenario on the rigid model, run again). The run takes about 10 to 20 s headless (20
# segments, undamped, 9,000 s: the compiled DOP853), not the rigid demo's few seconds. The Sun tether is a braided Zylon
# HM line, tapered
# as Sun et al. taper it but for Zylon's density and half its fibre's strength (a safety factor of 2: 2.9 GPa
# for 700 kg at 1.08 times the tip speed): 7,953 kg per sub-span instead of the 1,243 kg of Sun et al.'s
# 7 GPa material. The spin pre-stretches it (139 m per sub-span with the 200 kg of equipment, 190 m with the
# payloads); the captures load it suddenly (the root tension overshoots its new level by about 14 %, the tip
# segments' by nearly the whole step); the throws let it recoil (the tips spring back and go slack for a
# moment). `tether bag summary` shows the stretch, the largest tension and the events; `tether bag plot` the
# shape and the tension along the tether over time.
name: demo_flexible
description: "The demo's exchange with the Sun tether as a braided Zylon HM line (lumped, 10 segments per sub-span)"
duration: 9000.0             # s
control_step: 5.0            # s
earth:
  mu: 3.9877848e14            # m^3/s^2 (Sun et al. Table 1)
facility:
  mass: 5000.0                # kg, m_c
  radius: 0.5                 # m, r_c
tether:
  half_length: 10000.0        # m, l
  material_density: 1560.0    # kg/m^3, rho: Zylon HM (docs/flexible.md, materials)
  taper:
    strength: 2.9e9           # Pa, sigma: half Zylon HM's 5.8 GPa
    design_tip_speed: 2492.59582302546  # m/s, 1.08 V with V = 2307.959095393944 m/s (Sun et al. Eq. 10)
    design_tip_mass: 700.0    # kg, m_P + m_E
  model: lumped
  segments: 10                # per sub-span
  youngs_modulus: 135.0e9     # Pa: a braided line, half Zylon HM's fibre modulus (270 GPa); c = 9,302 m/s
  damping_ratio: 0.0          # none: the shock and the recoil ring undamped (0.02 would be a braid's)
  root_stiffness: 1.0e4       # N m/rad: the motor is idle, and a stiff clamp on the 625 kg m^2 rotor would
                              # ring far faster than anything the exchange shows
  root_damping: 0.0           # N m s/rad: a clamp this soft rings slowly; no damper needed
ends:                         # capture equipment only (point masses, as Sun et al.); the payloads arrive by capture
  end1: {equipment_mass: 200.0, payload_mass: 0.0, radius: 0.0}
  end2: {equipment_mass: 200.0, payload_mass: 0.0, radius: 0.0}
gravity_elements: 3
initial_state:
  com_orbit:                  # at perigee of r_p0 = 6,728 km, r_a0 = 10,360 km, tether vertical, end 1 up
    perigee_radius: 6728000.0
    apogee_radius: 10360000.0
    true_anomaly: 0.0
    psi: 0.0
    spin_rate: 0.2307959095393944  # rad/s, V / l (Sun et al. Eq. 16)
actuators:
  motor_reaction: inertial
controller:
  modes: [constant]
  motor_torque: 0.0         # N m
  axial_force: 0.0
events:
  - id: catch_p1              # P1 from the Moon, caught at the tip of the upper sub-span
    kind: capture
    end: 1
    group: catch
    trigger: time
    time: 0.0
    mass: 500.0
    velocity: {mode: ideal}
  - id: catch_p2              # P2 from Earth, caught by the lower tip with Sun et al.'s errors
    kind: capture
    end: 2
    group: catch
    trigger: time
    time: 0.0
    mass: 500.0
    velocity: {mode: ideal, dv: 0.05, alpha: 0.001}
  - id: throw_p2              # one orbit later: the first alignment with end 1 down from 7,845 s on
    kind: release
    end: 2
    group: throw
    trigger: end1_down
    time: 7845.0
    fraction: 1.0
  - id: throw_p1
    kind: release
    end: 1
    group: throw
    trigger: end1_down
    time: 7845.0
    fraction: 1.0
integrator:
  method: DOP853
  rtol: 1.0e-10
  atol: 1.0e-12
publish:
  markers_every: 4
  released_every: 4
  shape_every: 4              # a shape every 20 s, and every l/c/10 = 0.107 s for 8.6 s after each event
