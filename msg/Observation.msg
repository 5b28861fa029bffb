# One agent step of a task, as the simulator (or a real robot) publishes it.
# header.stamp is the sim time of this observation; it never goes back, also across resets.
std_msgs/Header header

uint64 seq            # strictly increasing over the whole run (across episodes)
uint32 episode        # episode counter, from 0
uint32 step           # agent step within the episode; 0 on the first observation
bool first            # first observation of an episode: reward and discount are meaningless
bool last             # the episode ends here (time limit, instability or terminal state)
bool terminal         # a true terminal state (bootstrap with 0). A time limit is NOT terminal.
float32 reward        # reward of the action that led here, summed over the action repeat
float32 discount      # 1 unless terminal

sensor_msgs/Image image            # camera image, rgb8, rows top-down; empty in state-only mode
float32[] state                    # proprioceptive observation (DMC layout)
geometry_msgs/Point[] body_positions  # world positions of the robot's bodies (probe targets)
