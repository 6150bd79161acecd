# One evaluation (a row of the run's progress.csv): deterministic episodes on the evaluation
# instance, scored with the original reward.
std_msgs/Header header
uint64 step
float64 return_mean
float64 return_std
float64 length_mean
float64[] returns
string[] metric_names    # the agent's last losses and statistics
float64[] metric_values
