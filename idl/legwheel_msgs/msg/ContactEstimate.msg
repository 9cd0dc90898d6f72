# The estimator's answer to one SensorSample.
# status bits: 1 warm-up, 2 bad input (sample rejected), 4 observer reset, 8 not localised.
float64 stamp_s              # stamp of the sample answered, s
uint64 seq                   # seq of the sample answered
uint32 robot_id
uint32 status                # bit set, see above (0 = ok)
LegEstimate[4] legs          # LF, RF, RH, LH
float64[4] w_body            # body wrench [F_x N, F_z N, tau_roll N m, tau_pitch N m]
float64 residual             # weighted localisation residual
float64 compute_time_us      # estimator step time for this sample, us
