# Move the tool to a pose (the arm's base frame): along a straight line (LINEAR) or by a
# joint-space motion (JOINT). mode: PLAN_AND_EXECUTE plans and runs at once; PLAN_ONLY publishes
# the plan on planned_trajectory and keeps it; EXECUTE runs the kept plan whose id is `id`. Any
# other motion or mode is refused. issued_at: when it was sent (wall clock; zero: when the driver
# reads it): a stop issued at or after it cancels it.
uint8 LINEAR=0
uint8 JOINT=1
uint8 PLAN_AND_EXECUTE=0
uint8 PLAN_ONLY=1
uint8 EXECUTE=2
uint64 id
geometry_msgs/Pose target
uint8 motion
float64 speed_scale
uint8 mode
builtin_interfaces/Time issued_at
