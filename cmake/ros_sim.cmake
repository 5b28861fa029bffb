# ros_sim component: see docs/architecture.md
