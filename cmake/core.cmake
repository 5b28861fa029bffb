# core component: see docs/architecture.md
