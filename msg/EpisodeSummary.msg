# One finished training episode (a row of the run's episodes.csv).
std_msgs/Header header
uint64 end_step          # training steps so far
uint64 episode
uint32 length
float64 episode_return   # with the original reward
float64 learning_return  # with the learning (possibly accumulated) reward
bool terminated
bool truncated
bool unstable
