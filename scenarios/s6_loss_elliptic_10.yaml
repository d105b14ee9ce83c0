# S6 (001, 002): as S5, end 2 loses 10 % of its payload at t = 0; closed-loop axial reset
name: s6_loss_elliptic_10
description: "S6 (001, 002): as S5, end 2 loses 10 % of its payload at t = 0; closed-loop axial reset"
duration: 3000.0             # s
control_step: 1.0            # s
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
axial_drive: true              # z is a degree of freedom: the facility rides the tether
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
  force_max: 6250.0            # N, the papers' axial correction force
  z_max: 25000.0              # m, end stops of the axial drive
controller:
  modes: [constant]
  motor_torque: 25.0e6        # N m, as S5
  axial_force: 0.0
  axial_reset: {natural_frequency: 0.05, damping_ratio: 1.0, tolerance: 1.0}
  on_event:
    loss: [constant, axial_reset]   # keep the torque, start the axial reset
events:
  - id: loss_end2
    kind: loss
    end: 2
    trigger: time
    time: 0.0
    fraction: 0.1
integrator:
  method: DOP853
  rtol: 1.0e-10
  atol: 1.0e-12
