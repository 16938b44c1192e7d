# The world's ground-truth obstacles, published latched on /world/obstacles.
#
# For visualisation, recording and checking only: robots never read it. They learn obstacles
# through /world/sense and from each other's broadcasts.

# Stamp of the message and frame of all corners (the world frame).
std_msgs/Header header

# Every obstacle of the resolved scenario, by id [-].
Obstacle[] obstacles
