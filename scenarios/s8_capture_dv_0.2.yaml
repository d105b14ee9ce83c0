# S8 (000): capture with a magnitude error dv = 0.2 m/s on payload 2, then 30,000 s
name: s8_capture_dv_0.2
description: "S8 (000): capture with a magnitude error dv = 0.2 m/s on payload 2, then 30,000 s"
duration: 30000.0             # s
control_step: 5.0            # s
earth:
  mu: 3.9877848e14            # m^3/s^2 (Sun et al. Table 1)
facility:
  mass: 5000.0                # kg, m_c
  radius: 0.5                 # m, r_c
tether:
  half_length: 10000.0        # m, l
  material_density: 1330.0    # kg/m^3, rho
  taper:
    strength: 7.0e9           # Pa, sigma
    design_tip_speed: 2492.59582302546  # m/s, 1.08 V with V = 2307.959095393944 m/s (Sun et al. Eq. 10)
    design_tip_mass: 700.0    # kg, m_P + m_E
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
events:                       # both payloads at once, at perigee with the tether vertical
  - id: catch_p1
    kind: capture
    end: 1
    group: catch
    trigger: time
    time: 0.0
    mass: 500.0
    velocity: {mode: ideal}   # P1 arrives from the lunar transfer orbit
  - id: catch_p2
    kind: capture
    end: 2
    group: catch
    trigger: time
    time: 0.0
    mass: 500.0
    velocity: {mode: ideal, dv: 0.2, alpha: 0.0}   # P2 from Earth, with Sun et al.'s errors
integrator:
  method: DOP853
  rtol: 1.0e-10
  atol: 1.0e-12
