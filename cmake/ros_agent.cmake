# ros_agent component: see docs/architecture.md
