# ProSpec on DMControl cartpole-swingup. Only what this task changes: every other value is the
# paper's Table 14 (and C.1), the defaults of include/prospec/core/config.h and prospec_config.h
# (docs/algorithm.md lists each key beside its Table 14 entry). From pixels by default
# (env.observation); a per-task setting goes here with its reason.
env:
  task: cartpole_swingup
  action_repeat: 8        # Table 14: 8 for cartpole swingup
