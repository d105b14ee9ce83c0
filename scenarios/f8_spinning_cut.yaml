# F8 (docs/flexible.md section 3): a cut of the spinning lumped tether (issue 27). F7's Sun tether in Zylon HM,
# spinning at 0.2308 rad/s with both payloads on, is cut at the middle of end 1's sub-span one second in: the
# segment there (its 6th of 10) breaks for good, the 4.5 km of line beyond that segment's middle and end 1's
# 700 kg fly off as a free chain (on /tether/shape with the rest: the points outboard of the broken segment,
# whose tension stays 0; its centre of mass's orbit on /tether/orbit as the released body cut.end1), the stub
# recoils and the tension wave runs back to the facility. The cut's report (and its /diagnostics ERROR,
# tether_cut, in a DDS run) says what left.
name: f8_spinning_cut
description: "F8: the Sun tether in Zylon HM cut at the middle of end 1's sub-span while it spins"
duration: 10.0                # s, the cut at 1 s, then several trips of the wave
control_step: 0.01            # s
earth:
  mu: 3.9877848e14            # m^3/s^2 (Sun et al. Table 1)
facility:
  mass: 5000.0                # kg, m_c
  radius: 0.5                 # m, r_c
tether:
  model: lumped
  segments: 10                # per sub-span
  half_length: 10000.0        # m, l
  material_density: 1560.0    # kg/m^3, Zylon HM
  taper:
    strength: 5.8e9           # Pa, Zylon HM's (as f6_capture_shock.yaml)
    design_tip_speed: 2492.59582302546  # m/s, 1.08 V
    design_tip_mass: 700.0    # kg, m_P + m_E
  youngs_modulus: 270.0e9     # Pa, Zylon HM's fibre
  damping_ratio: 0.0
  root_stiffness: 1.0e4       # N m/rad: a soft clamp, no torque to hold (see f1_longitudinal_mode.yaml)
  root_damping: 0.0           # N m s/rad: a clamp this soft rings slowly; no damper needed
ends:                         # the payloads on board, as after the demo's captures
  end1: {equipment_mass: 200.0, payload_mass: 500.0, radius: 0.0}
  end2: {equipment_mass: 200.0, payload_mass: 500.0, radius: 0.0}
gravity_elements: 3
initial_state:
  com_orbit:                  # at perigee, tether vertical, end 1 up
    perigee_radius: 6728000.0
    apogee_radius: 10360000.0
    true_anomaly: 0.0
    psi: 0.0
    spin_rate: 0.2307959095393944  # rad/s, V / l (Sun et al. Eq. 16)
actuators:
  motor_reaction: inertial
controller:
  modes: [constant]
  motor_torque: 0.0           # N m
  axial_force: 0.0
events:
  - id: cut
    kind: sever
    end: 1
    trigger: time
    time: 1.0
    at: 0.5                   # end 1's sub-span at its middle: its 6th segment of 10 breaks
integrator:
  method: DOP853
  rtol: 1.0e-10
  atol: 1.0e-12
publish:
  shape_every: 5              # a shape every 0.05 s
