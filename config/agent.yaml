# Node-level settings of prospec_agent (the learning config is config/<task>.yaml). Loaded by
# launch/agent.launch into the node's private namespace; each key can be overridden there.
mode: reproducible          # reproducible: observation n waits for the updates due by then and
                            # the acting copy syncs at fixed update counts (same seed, same run);
                            # async: the learner runs free and pushes weights itself
sync_every_updates: 1       # acting copy takes the learner's weights every n updates
overlap_updates: true       # reproducible: the updates due run after the answer, while the
                            # simulator steps; the next observation waits for them (acting
                            # uses weights one update older). false: wait before answering
async_max_update_ratio: 0   # async only: cap updates per agent step (0 = none)
run_dir: runs/walker        # training_stats.csv, checkpoint/, autosave/, final/
# Autosaves (run_dir/autosave) are the config's checkpoints, as in prospec_train; these two set
# its keys (remove them to take the config's): train.checkpoint_every_env_steps (0: only at the
# end) and train.checkpoint_replay (a real resume needs the replay; pixels: ~3 GB at 100k steps).
autosave_every_env_steps: 10000
autosave_replay: true
save_on_shutdown: true      # the end: one more autosave when the node stops
max_planner_candidates: 32  # set_planner_params and reconfigure refuse more (the core allows
max_planner_horizon: 32     # 256 and 64); a run's own k and t are always allowed
probe: true                 # probe head for the imagined trajectories in rviz
probe_hidden: 128
probe_lr: 0.001
probe_batch: 64
probe_every_updates: 1
probe_body: ""              # "": the task's first body (walker and cheetah torso, cartpole
                            # cart, finger distal, reacher finger, ball_in_cup ball)
eval_every_env_steps: ""    # train.eval_every_env_steps ("": the config's)
eval_episodes: ""           # train.eval_episodes ("": the config's)
describe_service: /mujoco_sim/describe
describe_timeout: 60.0
stats_period: 1.0           # s between ~training_stats messages / CSV rows
progress_period: 10.0       # a progress line when none came in this many s (one also comes
                            # every train.log_every_episodes training episodes)
markers_every: 1
world_frame: world
marker_width: 0.01
chosen_marker_width: 0.03
exit_when_done: true        # at train.total_env_steps, as prospec_train: the final evaluation,
                            # then run_dir/final (and the autosave on the way out)
stream_timeout: 5.0         # several simulators, reproducible: a round waits this long (s) for
                            # a silent one, then goes on without it until it publishes again
resend_after: 5.0           # s without a new observation after an answer: send it once more
allowed_observation_publishers: []  # observations only from the node behind describe_service
                            # (the simulator) and these node names; "*" = from anyone
health_warn_silence: 5.0    # /diagnostics: WARN after this many s (wall) without an observation
health_error_silence: 30.0  # ... and ERROR after this many
