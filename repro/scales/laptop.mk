# SCALE=laptop: about 2 hours on 2 cores (not yet measured): N = 1000, three frictions from
# 1e-3 to 1, stresses bracketing mu_c (mu ~ 2.3 tau_a/p_a with the dilute reference cell).
N := 1000
SCENE := $(ROOT)/data/scenes/small.ini
T_MAX := 2e4
SEEDS := $(shell seq 1 16)
FRICTIONS := low mid high
MU_S_low := 0.001
MU_S_mid := 0.065
MU_S_high := 1
TAUS_low := 2e-6 3e-6 4e-6 4.5e-6 5e-6
TAUS_mid := 6e-6 8e-6 9e-6 1e-5 1.05e-5
TAUS_high := 8e-6 1.1e-5 1.3e-5 1.45e-5 1.5e-5
FIG2_FRICTION := high
RESAMPLES := 100000
