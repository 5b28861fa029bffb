# sim component: see docs/architecture.md
