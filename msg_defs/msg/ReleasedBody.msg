# A body that has left the tether (lost or released), propagated on its Kepler orbit.

std_msgs/Header header         # stamp = simulation time of this sample; frame_id = "eci"
string id                      # unique id of the body
uint8 end                      # 1 or 2, the end it left from
float64 mass                   # kg
float64 release_time           # s, simulation time it left the tether
geometry_msgs/Point position   # m, position at header.stamp
geometry_msgs/Vector3 velocity # m/s, velocity at header.stamp
OrbitElements orbit            # its two-body orbit
