# After a fault (arm_status ERROR): back to IDLE once the cause is gone, without a restart.
string source
