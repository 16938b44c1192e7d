# The state one robot (one PSO particle) broadcasts on /swarm/broadcast after each step.
#
# It carries everything the coordinator needs for the next step: the robot's position and
# personal best, and the obstacles it has just discovered, which the coordinator relays to
# the other robots in /swarm/status.

# Stamp of the broadcast and frame of all positions (the world frame).
std_msgs/Header header

# Identifier of the broadcasting robot [-].
uint32 robot_id

# PSO step this state belongs to [iterations]; 0 means the initial state before step 1.
uint32 iteration

# Position of the robot after this step [units]; z is always 0 [units].
geometry_msgs/Point position

# Velocity: the move actually made in this step [units/iteration]; z is always 0.
geometry_msgs/Vector3 velocity

# Best position this robot has occupied so far [units]; z is always 0 [units].
geometry_msgs/Point personal_best

# Fitness of personal_best: Euclidean distance to the target [units]; lower is better.
float64 personal_best_fitness

# Fitness of position: Euclidean distance to the target [units]; lower is better.
float64 fitness

# How this step was resolved against known obstacles [enum, one of AVOIDANCE_*].
uint8 avoidance
uint8 AVOIDANCE_NONE=0     # the PSO candidate was free; the robot moved there
uint8 AVOIDANCE_DRIFT=1    # the candidate was inside an obstacle; the robot drifted around a corner
uint8 AVOIDANCE_BLOCKED=2  # both drift points were blocked; the robot stayed put

# Obstacles this robot sensed at this position that it did not know yet (neither from its
# own sensing nor from the statuses up to this iteration) [-].
Obstacle[] discovered_obstacles

# True when fitness is within the completion radius of the target [-].
bool reached
