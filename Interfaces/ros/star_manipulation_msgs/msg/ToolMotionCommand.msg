# Move the tool to a pose (base frame): along a straight line (LINEAR) or a joint-space move.
uint8 LINEAR=0
uint8 JOINT=1
uint64 id
geometry_msgs/Pose target
uint8 motion
float64 speed_scale
