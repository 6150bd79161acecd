# One observation of a task: as the simulator produced it (/sim/observation) or as a
# degradation stage passed it on (the last stage publishes /agent/observation).
uint8 POSITION=0
uint8 VELOCITY=1
uint8 OTHER=2

std_msgs/Header header   # stamp: simulation time
uint32 episode           # counts the resets of this role's task instance, from 0
uint32 step              # steps taken in this episode; 0 is the reset observation
bool evaluation          # an evaluation episode: its own task instance and random streams
float64[] observation
string[] entry_names     # the layout: one name and one kind per entry of observation
uint8[] entry_kinds
float64 reward           # the learning reward of the step that led here (0 at step 0)
float64 original_reward  # the task's own reward of that step, which evaluation scores
bool terminated
bool truncated
bool unstable            # the simulation diverged (then terminated is set too)
