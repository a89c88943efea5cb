# What the arm driver planned for ToolMotionCommand `id`: the joint trajectory it sends (or keeps
# until an EXECUTE names id, when awaiting_execute), the joints it starts from, and the tool pose
# at each trajectory point.
uint64 id
bool awaiting_execute
float64[] start_joints
trajectory_msgs/JointTrajectory trajectory
geometry_msgs/Pose[] tcp_path
