# SCALE=laptop: N = 1000 (data/scenes/laptop.ini: the default mixed cell, arrest threshold
# 1e-7), three frictions from 1e-3 to 1. Stresses are applied ratios tau_a/p_a (Cauchy), chosen
# around the mu_c the cell checks found (docs/simulate.md: at mu_s = 1, 4 of 4 seeds arrest at
# 0.25 by t = 1e4) and the PRL's mu_c at the other frictions; the largest per friction may
# flow. A first pass for issue 10 (12 seeds); the converged scale adds seeds near mu_c.
N := 1000
SCENE := $(ROOT)/data/scenes/laptop.ini
T_MAX := 2e4
SEEDS := $(shell seq 1 12)
FRICTIONS := high low mid
MU_S_low := 0.001
MU_S_mid := 0.065
MU_S_high := 1
TAUS_low := 3e-6 5e-6 7e-6 8e-6 9e-6 1e-5 1.1e-5 1.3e-5
TAUS_mid := 1e-5 1.5e-5 1.8e-5 2e-5 2.2e-5 2.4e-5 2.6e-5
TAUS_high := 1.5e-5 2e-5 2.5e-5 2.8e-5 3e-5 3.2e-5 3.4e-5 3.7e-5
FIG2_FRICTION := high
RESAMPLES := 100000
