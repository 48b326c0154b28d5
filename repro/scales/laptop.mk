# SCALE=laptop: about 1.5 hours on 2 cores. N = 1000 (data/scenes/laptop.ini: METHOD's cell,
# arrest threshold 1e-7), three frictions from 1e-3 to 1, five stresses each below the PRL's
# mu_c (mu ~ 2.4 tau_a/p_a with the dilute reference cell, measured), 12 seeds.
N := 1000
SCENE := $(ROOT)/data/scenes/laptop.ini
T_MAX := 2e4
SEEDS := $(shell seq 1 12)
FRICTIONS := high mid low
MU_S_low := 0.001
MU_S_mid := 0.065
MU_S_high := 1
TAUS_low := 2e-6 3e-6 3.8e-6 4.3e-6 4.7e-6
TAUS_mid := 6e-6 8e-6 9e-6 9.6e-6 1.02e-5
TAUS_high := 8e-6 1.1e-5 1.25e-5 1.33e-5 1.4e-5
FIG2_FRICTION := high
RESAMPLES := 100000
