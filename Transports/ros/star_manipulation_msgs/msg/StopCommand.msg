# Brake within the joint limits at once, drop the trajectory, report IDLE with "stopped".
# source: who asked (a component, a page), for the driver's log.
# issued_at: when it was sent (wall clock, as header stamps are; zero: when the driver reads it).
# The stop also cancels every command issued at or before it that is still on its way.
string source
time issued_at
