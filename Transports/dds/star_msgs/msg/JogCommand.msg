# Move this way while the button is held: sent 10 to 100 times a second; the driver stops the arm
# when none came for its deadman time (docs/jogging.md). frame: JOINT moves each joint at
# `velocities` (rad/s, one per joint, base to tip, twist all zero); BASE and TOOL move the tool
# centre point at `twist` (vx vy vz in m/s, wx wy wz in rad/s) in the base frame or in the tool's
# own frame (velocities empty). Any other frame is refused. speed: in (0, 1], the fraction to move
# at. source: who jogs, for the driver's log. issued_at: when it was sent (wall clock; zero: when
# the driver reads it): a stop issued after it drops it.
uint8 JOINT=0
uint8 BASE=1
uint8 TOOL=2
uint8 frame
float64[] velocities
float64[6] twist
float64 speed
string source
builtin_interfaces/Time issued_at
