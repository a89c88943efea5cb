float64 phi    # roll
float64 theta  # pitch
float64 psi    # yaw
