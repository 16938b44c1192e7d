# The coordinator's lock-step status, published latched on /swarm/status.
#
# It is all a robot hears of the swarm: a robot that sees iteration k learns the obstacles
# relayed here and computes its step k with the global best given here. The coordinator
# publishes iteration k once it holds the iteration k-1 broadcasts of every active robot, so
# every robot steps with what the whole swarm discovered up to k-1, without subscribing to
# the all-to-all /swarm/broadcast.

# Stamp of the status and frame of global_best (the world frame).
std_msgs/Header header

# The step the robots compute next [iterations]; 0 while waiting for the initial states.
uint32 iteration

# Phase of the run [enum, one of PHASE_*]. A serving swarm (serving true) ends each goal with
# COMPLETE or FAILED and then goes IDLE; otherwise COMPLETE and FAILED end the run.
uint8 phase
uint8 PHASE_WAITING=0   # waiting for every expected robot's initial state
uint8 PHASE_RUNNING=1   # robots compute step `iteration`
uint8 PHASE_COMPLETE=2  # every active robot reached the target; the run is over
uint8 PHASE_FAILED=3    # the run ended without completion; see reason
uint8 PHASE_IDLE=4      # serving: the swarm has gathered and waits for a goal; robots hold still

# Best personal best over the active swarm [units]; z is always 0 [units].
geometry_msgs/Point global_best

# Fitness of global_best: Euclidean distance to the target [units]; lower is better.
float64 global_best_fitness

# Identifier of the robot whose personal best is global_best [-].
uint32 global_best_robot

# Identifiers of the robots still taking part in the run [-].
uint32[] active_robots

# Positions of the active robots at iteration - 1, aligned with active_robots [units]; empty
# while waiting. Robots with a size keep clear of each other with them.
float64[] positions_x
float64[] positions_y

# Obstacles the swarm discovered in its iteration - 1 broadcasts, relayed to every robot:
# only those no earlier status carried [-].
Obstacle[] discovered_obstacles

# Number of active robots whose fitness is within the completion radius [robots].
uint32 robots_reached

# Human-readable explanation of the phase, e.g. why a robot was dropped or the run failed [-];
# empty when there is nothing to explain.
string reason

# Digest of the coordinator's resolved scenario (file, seed, robot count, method options) [-];
# a robot started with another scenario refuses to take part. Empty when unknown.
string scenario_digest

# The target of the goal being run [units]; z is always 0 [units]. Robots step towards it.
geometry_msgs/Point target

# Number of the goal being run or last run [-]: 1 for the first goal, 0 before any. Robots
# reset their personal best (and, from goal 2 on, draw a new velocity) when it changes.
uint32 goal

# True when the coordinator serves /swarm/navigate and the swarm stays up between goals [-].
bool serving
