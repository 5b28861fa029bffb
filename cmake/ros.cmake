# ros component: see docs/architecture.md
