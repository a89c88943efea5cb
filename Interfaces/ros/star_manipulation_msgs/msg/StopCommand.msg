# Brake within the joint limits at once, drop the trajectory, report IDLE with "stopped".
# source: who asked (a component, a page), for the driver's log.
string source
