rosbag2_bagfile_information:
  version: 9
  storage_identifier: mcap
  duration:
    nanoseconds: 300000000000
  starting_time:
    nanoseconds_since_epoch: 0
  message_count: 314
  topics_with_message_count:
    - topic_metadata:
        name: /clock
        type: rosgraph_msgs/msg/Clock
        serialization_format: cdr
        offered_qos_profiles:
          - history: keep_last
            depth: 1000
            reliability: reliable
            durability: volatile
            deadline:
              sec: 9223372036
              nsec: 854775807
            lifespan:
              sec: 9223372036
              nsec: 854775807
            liveliness: automatic
            liveliness_lease_duration:
              sec: 9223372036
              nsec: 854775807
            avoid_ros_namespace_conventions: false
        type_description_hash: RIHS01_692f7a66e93a3c83e71765d033b60349ba68023a8c689a79e48078bcb5c58564
      message_count: 61
    - topic_metadata:
        name: /tether/state
        type: tether_msgs/msg/TetherState
        serialization_format: cdr
        offered_qos_profiles:
          - history: keep_last
            depth: 1000
            reliability: reliable
            durability: volatile
            deadline:
              sec: 9223372036
              nsec: 854775807
            lifespan:
              sec: 9223372036
              nsec: 854775807
            liveliness: automatic
            liveliness_lease_duration:
              sec: 9223372036
              nsec: 854775807
            avoid_ros_namespace_conventions: false
        type_description_hash: RIHS01_1e77f4c8e9610ca52e1d15ab97d74f3a198b9ea270c5f2afe51d4c393d46e3b2
      message_count: 61
    - topic_metadata:
        name: /tether/orbit
        type: tether_msgs/msg/OrbitElements
        serialization_format: cdr
        offered_qos_profiles:
          - history: keep_last
            depth: 1000
            reliability: reliable
            durability: volatile
            deadline:
              sec: 9223372036
              nsec: 854775807
            lifespan:
              sec: 9223372036
              nsec: 854775807
            liveliness: automatic
            liveliness_lease_duration:
              sec: 9223372036
              nsec: 854775807
            avoid_ros_namespace_conventions: false
        type_description_hash: RIHS01_b3f399a517dcc18f8b448f5b51d79e6034ad9ab1e5afc43ba5a6db090ce9a14d
      message_count: 122
    - topic_metadata:
        name: /tether/command
        type: tether_msgs/msg/TetherCommand
        serialization_format: cdr
        offered_qos_profiles:
          - history: keep_last
            depth: 1000
            reliability: reliable
            durability: volatile
            deadline:
              sec: 9223372036
              nsec: 854775807
            lifespan:
              sec: 9223372036
              nsec: 854775807
            liveliness: automatic
            liveliness_lease_duration:
              sec: 9223372036
              nsec: 854775807
            avoid_ros_namespace_conventions: false
        type_description_hash: RIHS01_e591b3c284056c71e34c67dcc3ff5c9ec887c2b104b9e9857458e85af000f607
      message_count: 60
    - topic_metadata:
        name: /tether/event_requests
        type: tether_msgs/msg/PayloadEventRequest
        serialization_format: cdr
        offered_qos_profiles:
          - history: keep_last
            depth: 1000
            reliability: reliable
            durability: transient_local
            deadline:
              sec: 9223372036
              nsec: 854775807
            lifespan:
              sec: 9223372036
              nsec: 854775807
            liveliness: automatic
            liveliness_lease_duration:
              sec: 9223372036
              nsec: 854775807
            avoid_ros_namespace_conventions: false
        type_description_hash: RIHS01_789648d5768bc078bcdbad2df38f96ca08e2931852eecb5eff5aa98b02e2e8d5
      message_count: 2
    - topic_metadata:
        name: /tether/events
        type: tether_msgs/msg/PayloadEventReport
        serialization_format: cdr
        offered_qos_profiles:
          - history: keep_last
            depth: 1000
            reliability: reliable
            durability: transient_local
            deadline:
              sec: 9223372036
              nsec: 854775807
            lifespan:
              sec: 9223372036
              nsec: 854775807
            liveliness: automatic
            liveliness_lease_duration:
              sec: 9223372036
              nsec: 854775807
            avoid_ros_namespace_conventions: false
        type_description_hash: RIHS01_1f631b1bd234f45a86d5eadd99c8fb84048a6487569ff3b09ee8808b455a81d3
      message_count: 1
    - topic_metadata:
        name: /tether/released
        type: tether_msgs/msg/ReleasedBody
        serialization_format: cdr
        offered_qos_profiles:
          - history: keep_last
            depth: 1000
            reliability: reliable
            durability: volatile
            deadline:
              sec: 9223372036
              nsec: 854775807
            lifespan:
              sec: 9223372036
              nsec: 854775807
            liveliness: automatic
            liveliness_lease_duration:
              sec: 9223372036
              nsec: 854775807
            avoid_ros_namespace_conventions: false
        type_description_hash: RIHS01_0be37770e363e1ae91eae83f492cf44f2cbeb38713ba6b3550408023f61576af
      message_count: 0
    - topic_metadata:
        name: /tether/markers
        type: visualization_msgs/msg/MarkerArray
        serialization_format: cdr
        offered_qos_profiles:
          - history: keep_last
            depth: 10
            reliability: reliable
            durability: volatile
            deadline:
              sec: 9223372036
              nsec: 854775807
            lifespan:
              sec: 9223372036
              nsec: 854775807
            liveliness: automatic
            liveliness_lease_duration:
              sec: 9223372036
              nsec: 854775807
            avoid_ros_namespace_conventions: false
        type_description_hash: RIHS01_86cb8800b6fb05b5eff1abd7a56f62a5641d3ae9a1c29e78e67e704f1d067dcf
      message_count: 7
  compression_format: ""
  compression_mode: ""
  relative_file_paths:
    - s8_capture_dv_0.8_headless_0.mcap
  files:
    - path: s8_capture_dv_0.8_headless_0.mcap
      starting_time:
        nanoseconds_since_epoch: 0
      duration:
        nanoseconds: 300000000000
      message_count: 314
  custom_data:
    tether_ros.scenario: |
      name: s8_capture_dv_0.8
      description: 'S8 (000): capture with a magnitude error dv = 0.8 m/s on payload 2,
        then 30,000 s'
      duration: 300.0
      control_step: 5.0
      earth:
        mu: 398778480000000.0
      facility:
        mass: 5000.0
        radius: 0.5
      tether:
        half_length: 10000.0
        material_density: 1330.0
        cross_section_area: null
        taper:
          strength: 7000000000.0
          design_tip_speed: 2492.59582302546
          design_tip_mass: 700.0
      ends:
        end1:
          equipment_mass: 200.0
          payload_mass: 0.0
          radius: 0.0
        end2:
          equipment_mass: 200.0
          payload_mass: 0.0
          radius: 0.0
      outrigger: null
      gravity_elements: 3
      axial_drive: false
      actuators:
        motor_reaction: inertial
        tau_max: .inf
        power_max: null
        force_max: .inf
        z_max: null
      initial_state:
        coordinates: null
        com_orbit:
          perigee_radius: 6728000.0
          apogee_radius: 10360000.0
          eccentricity: null
          argument_of_perigee: 0.0
          true_anomaly: 0.0
          psi: 0.0
          spin_rate: 0.2307959095393944
          psi_dot: null
      controller:
        modes:
        - constant
        motor_torque: 0.0
        axial_force: 0.0
        spin_rate: null
        axial_reset:
          natural_frequency: 0.05
          damping_ratio: 1.0
          tolerance: 1.0
        on_event: {}
      events:
      - id: catch_p1
        kind: capture
        end: 1
        trigger: time
        time: 0.0
        group: catch
        mass: 500.0
        fraction: null
        add_mass: false
        velocity:
          mode: ideal
          vector: null
          dv: 0.0
          alpha: 0.0
          apogee: null
        separation_velocity:
        - 0.0
        - 0.0
      - id: catch_p2
        kind: capture
        end: 2
        trigger: time
        time: 0.0
        group: catch
        mass: 500.0
        fraction: null
        add_mass: false
        velocity:
          mode: ideal
          vector: null
          dv: 0.8
          alpha: 0.0
          apogee: null
        separation_velocity:
        - 0.0
        - 0.0
      integrator:
        method: DOP853
        rtol: 1.0e-10
        atol: 1.0e-12
      time:
        mode: lockstep
        rate: 1.0
      record:
        topics: all
        compression: none
        split_size: null
        split_duration: null
      publish:
        markers_every: 10
        released_every: 10
    tether_ros.scenario_name: s8_capture_dv_0.8
    tether_ros.mode: headless
    tether_ros.status: completed
  ros_distro: jazzy
