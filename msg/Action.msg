# The action that answers observation `seq`.
std_msgs/Header header
uint64 seq          # the seq of the observation this action answers
float32[] values    # one value per actuator, inside the task's action bounds
