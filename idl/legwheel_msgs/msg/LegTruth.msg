# Ground truth of one leg at one sample (evaluation only).
bool contact                 # total normal force above the contact threshold
float64 normal_force_n       # total normal force on the terrain, N
float64[3] f_contact_w       # total contact force on the leg, {W}, N
float64[3] p_contact_w       # force-weighted contact centroid, {W}, m
float64[2] p_contact_h       # same point in the hip frame (x, z), m
int32 segment                # 0 upper_L, 1 lower_L, 2 toe, 3 lower_R, 4 upper_R, -1 none
float64 alpha_rad            # rim coordinate of the largest-force point, rad
int32 num_points             # contact points summed
