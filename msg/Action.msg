# The answer to one Observation: the same (evaluation, episode, step), and the torques.
std_msgs/Header header
uint32 episode
uint32 step
bool evaluation
float64[] torques
