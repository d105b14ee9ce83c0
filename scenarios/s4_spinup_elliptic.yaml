# S4 (001): 24 h spin-up on an elliptical orbit (e = 0.2) at 5 MNm
name: s4_spinup_elliptic
description: "S4 (001): 24 h spin-up on an elliptical orbit (e = 0.2) at 5 MNm"
duration: 86400.0             # s
control_step: 10.0            # s
earth:
  mu: 3.9877848e14            # m^3/s^2, the papers' value
facility:
  mass: 5000.0                # kg, M_m
  radius: 0.5                 # m, r_m
tether:
  half_length: 50000.0        # m, l
  material_density: 970.0     # kg/m^3, rho
  cross_section_area: 62.83e-6  # m^2, A (3047.6 kg per sub-span)
ends:
  end1: {equipment_mass: 0.0, payload_mass: 1000.0, radius: 0.5}
  end2: {equipment_mass: 0.0, payload_mass: 1000.0, radius: 0.5}
gravity_elements: 3
initial_state:
  coordinates:                # Cartmell et al. 2018 (001): e = 0.20004
    r: 6870000.0
    theta: 97.1877
    r_dot: 0.0
    theta_dot: 0.00121485
    psi: 0.0
    psi_dot: 0.0
actuators:
  motor_reaction: lvlh      # the papers' form: the motor's reaction goes into the orbit
controller:
  modes: [constant]
  motor_torque: 5000000.0         # N m
  axial_force: 0.0
integrator:
  method: DOP853
  rtol: 1.0e-10
  atol: 1.0e-12
