# Actuator command for one control step (held constant over the step).

std_msgs/Header header         # stamp = simulation time at the start of the step
uint64 step                    # 1, the control step this command is for (the step that starts at stamp)
float64 motor_torque           # N m, between stator and propulsion tether
float64 axial_force            # N, axial drive force; positive moves the facility towards end 1
string mode                    # controller mode(s) that produced it, e.g. "constant" or "spin_rate+axial_reset"
