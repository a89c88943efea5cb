# Brake within the joint limits at once, drop the trajectory, report IDLE with "stopped".
# source: who asked, for the driver's log. issued_at: when it was sent (wall clock; zero: when
# the driver reads it); the stop also cancels every command issued at or before it.
string source
builtin_interfaces/Time issued_at
