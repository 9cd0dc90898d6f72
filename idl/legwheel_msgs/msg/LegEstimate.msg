# The estimator's output for one leg at one sample.
int32 state                  # 0 swing, 1 stance, -1 invalid
float64 stance_probability   # P(stance) in [0, 1]
float64 tau_beta_nm          # external torque on the beta row, N m
float64 f_theta_nm           # external generalized force on the theta row, N m
float64 f_rm_n               # same along R_m, N (0 where dR_m/dtheta is ~0)
bool f_rm_valid              # f_rm_n defined
int32 segment                # 0 upper_L, 1 lower_L, 2 toe, 3 lower_R, 4 upper_R, -1 none
float64 alpha_rad            # localised rim coordinate, rad
float64[2] p_contact_h       # contact point in the hip frame (x, z), m
float64[3] p_contact_b       # contact point in {B}, m
float64[2] f_contact_h       # contact force (F_x, F_z) in the hip frame, N
