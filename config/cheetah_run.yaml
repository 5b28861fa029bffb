# ProSpec on DMControl cheetah-run. Only what this task changes: every other value is the
# paper's Table 14 (and C.1), the defaults of include/prospec/core/config.h and prospec_config.h
# (docs/algorithm.md lists each key beside its Table 14 entry). From pixels by default
# (env.observation); a per-task setting goes here with its reason.
env:
  task: cheetah_run
  action_repeat: 4        # Table 14: 4 "otherwise". From state, 2 (SimbaV2's, MR.Q's: twice
                          # the updates in 100k env steps) gives ~100 more at 80-100k env steps
                          # (docs/studies/dmc100k.md, issue 28's anchors): --set env.action_repeat=2
