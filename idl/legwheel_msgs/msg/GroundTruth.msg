# Ground truth of the whole robot at one sample (evaluation only; the estimator never reads it).
float64 stamp_s              # sample time, s
uint64 seq                   # seq of the sensor sample taken at the same instant
uint32 robot_id
LegTruth[4] legs             # LF, RF, RH, LH
float64[3] p_wb              # body COM position in {W}, m
float64[4] q_wb              # body attitude (w, x, y, z)
float64[3] v_wb_w            # body COM velocity in {W}, m/s
float64[3] w_wb_b            # body angular velocity in {B}, rad/s
float64[4] theta_rad         # true linkage angles theta, rad
float64[4] beta_rad          # true leg rotations beta, rad
