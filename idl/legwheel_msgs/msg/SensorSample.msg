# One 1 kHz proprioceptive sample (motor drivers + IMU).
# Leg order LF, RF, RH, LH; motor k of leg i at index 2*i + k (k = 0 phi_R, k = 1 phi_L).
float64 stamp_s              # sample time (sim or robot clock), s
uint64 seq                   # sample counter, +1 per sample
uint32 robot_id              # which robot sent it
float64[8] motor_angle_rad   # encoder angles [phi_R, phi_L] per leg, rad
float64[8] motor_torque_nm   # torque feedback, N m
float64[3] gyro_b            # body angular velocity in {B}, rad/s
float64[3] accel_b           # specific force at the body COM in {B}, m/s^2
float64[4] q_wb              # attitude of {B} in {W}, (w, x, y, z)
