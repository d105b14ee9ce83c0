# V7 (issue 27, outside the three papers): a hanging lumped tether cut at its root. V1's tether (L / R = 1e-3:
# l = 6,870 m, 1000 kg at each end, the facility at the centre of mass on a circular orbit of 6,870 km), in
# Dyneema SK78 (120 GPa) on the lumped model, hangs along the local vertical turning at the orbit rate n; end 1's
# sub-span is cut at its root (at: 0) at t = 0: its root segment breaks, and the upper free chain (the line beyond
# that segment's middle and end 1's 1000 kg) flies off with the rigid rotation's velocity. Its released body's
# apogee against the rigid release rule (V1's two-body closed form, the 7 L rule to first order) for the rod of
# the same material: docs/validation.md, V7. Soft clamps as the f* scenarios (no torque to hold).
name: v7_hanging_cut
description: "V7: V1's hanging tether in Dyneema on the lumped model, cut at the root of its upper sub-span"
duration: 60.0               # s: the released body's orbit is its centre's at the cut (tests/core/lumped/test_sever.py flies a free chain on)
control_step: 10.0           # s
earth:
  mu: 3.9877848e14            # m^3/s^2, the papers' value (as V1)
facility:
  mass: 5000.0                # kg
  radius: 0.5                 # m
tether:
  model: lumped
  segments: 10                # per sub-span
  half_length: 6870.0         # m, L = 0.001 R
  material_density: 970.0     # kg/m^3, Dyneema SK78
  cross_section_area: 62.83e-6  # m^2 (60.95 g/m)
  youngs_modulus: 120.0e9     # Pa, Dyneema SK78's fibre
  damping_ratio: 0.0
  root_stiffness: 1.0e4       # N m/rad: a soft clamp, no torque to hold (see f1_longitudinal_mode.yaml)
  root_damping: 0.0           # N m s/rad
ends:
  end1: {equipment_mass: 0.0, payload_mass: 1000.0, radius: 0.5}
  end2: {equipment_mass: 0.0, payload_mass: 1000.0, radius: 0.5}
gravity_elements: 3
initial_state:
  coordinates:                # hanging, rotating rigidly at the orbit rate n = sqrt(mu / R^3) (as V1)
    r: 6870000.0
    theta: 0.0
    r_dot: 0.0
    theta_dot: 0.001108997970147477
    psi: 0.0
    psi_dot: 0.0
actuators:
  motor_reaction: inertial    # no torque: the reaction does not matter
controller:
  modes: [constant]
  motor_torque: 0.0           # N m
  axial_force: 0.0
events:
  - id: cut
    kind: sever
    end: 1
    trigger: time
    time: 0.0
    at: 0.0                   # at the root: the whole upper sub-span but half its root segment leaves
integrator:
  method: DOP853
  rtol: 1.0e-10
  atol: 1.0e-12
