"""Running a scenario: in one process on the core alone (headless) or as ROS 2 processes."""
