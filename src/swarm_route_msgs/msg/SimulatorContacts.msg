# A simulator's own collision check over an episode, published latched on /irsim/contacts.
#
# The IR-SIM bridge asks IR-SIM, after every tick it simulates, which robots' discs touch an
# obstacle or another robot (IR-SIM's collision flags: shapely intersection of the shapes),
# and counts the samples in contact. It publishes at every tick (stamped with it), again every
# half second, and when an episode begins (all counts 0).

# Simulated time of the last tick counted.
std_msgs/Header header

# The simulator that checked [-], e.g. "irsim".
string simulator

# Ticks simulated in this episode [ticks].
uint64 ticks

# Samples (robot, tick) in which a robot touched an obstacle [samples].
uint64 robot_obstacle

# Samples (pair of robots, tick) in which two robots touched [samples].
uint64 robot_robot

# The robots that touched anything in this episode, each once, ascending [-].
uint32[] robots_in_contact
