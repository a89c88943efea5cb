# What the arm driver says about the motion it was asked for; reason says why on ERROR.
uint8 IDLE=0
uint8 MOVING=1
uint8 DONE=2
uint8 ERROR=3
uint8 state
uint64 command_id
uint32 waypoint
uint32 waypoints
float64 progress
geometry_msgs/Pose tcp
float64 distance_to_goal_m
float64 max_path_deviation_m
float64 planned_max_path_deviation_m
float64 duration_s
float64 planned_duration_s
float64[] joints
string reason
