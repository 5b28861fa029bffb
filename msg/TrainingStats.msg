# Learner and planner statistics, one message per report interval.
std_msgs/Header header
uint64 env_steps
uint64 agent_steps
uint64 updates
uint32 episode
float32 episode_return      # return of the last finished episode
float32 eval_return         # mean return of the last evaluation (NaN before the first), in the
                            # protocol's mode (train.eval_with_planner; default: policy mean)
float32 eval_return_policy  # the same evaluation acting with the policy mean, planner off
float32 eval_return_planner # ... acting with the planner (NaN when the planner is disabled)
float32 critic_loss
float32 actor_loss
float32 alpha_loss
float32 prediction_loss
float32 cycle_loss
float32 temperature
float32 updates_per_second
float32 agent_steps_per_second
float32 planner_latency_ms
float32[] candidate_cq      # CQ of each planner candidate at the last action
# Imagination against what followed, averaged over this report interval, per horizon step
# j = 1..t (index j-1); empty when no check completed (agent/imagination_check.h):
float32[] imagined_position_error  # chosen plan's probe track vs the true probe-body position (m)
float32[] model_latent_error       # latent MSE: dynamics model's open-loop prediction under the
                                   # executed actions vs the encoder's latent of the observation
float32[] still_latent_error       # latent MSE of "nothing changes" (z_s), the yardstick
float32 probe_loss                 # the probe head's training MSE (its latest step)
float32 probe_heldout_error        # the probe's MSE on real latents it has not trained on (NaN: none)
uint32 imagination_checks          # completed checks in the interval
