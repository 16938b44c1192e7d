# One axis-aligned rectangular obstacle, as sensed by a robot or known to the world.
#
# Robots share the obstacles they discover inside their RobotState broadcast; the coordinator
# relays them in SwarmStatus, so that every robot can drift around obstacles that another
# robot found first.

# Identifier of the obstacle, unique within one scenario [-].
uint32 id

# The four corners of the rectangle [units]; z is always 0 [units].
# Order: (min x, min y), (max x, min y), (max x, max y), (min x, max y), i.e.
# counter-clockwise starting from the lower-left corner.
geometry_msgs/Point[4] corners

# Velocity of a moving obstacle where the corners place it [units/iteration]; zero for a
# static one. A moving obstacle is shared each time it is seen, with where it is then.
geometry_msgs/Vector3 velocity
