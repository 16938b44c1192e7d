# A node giving up, published on /swarm/faults just before it stops taking part.
#
# Robots publish one when sensing keeps failing, when the coordinator falls silent, when they
# were dropped or refused, or when another robot uses their id. The coordinator drops such a
# robot at once and names the fault in /swarm/status.

# Stamp of the fault.
std_msgs/Header header

# Identifier of the robot that gives up [-].
uint32 robot_id

# The robot's last completed step when it gave up [iterations].
uint32 iteration

# What went wrong, in one line [-].
string reason
