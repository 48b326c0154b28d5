# SCALE=laptop (issue 10): N = 1000 (data/scenes/laptop.ini: the default mixed cell, arrest
# threshold 1e-7, about 2.5x the strain-rate floor of an arrested packing at this size), three
# frictions. Stresses are applied ratios tau_a/p_a (Cauchy): at each friction five well below
# the PRL's mu_c, four around it (0.02 apart, 24 seeds each) and one above. The PRL's mu_c
# (0.35, 0.25, 0.12 at mu_s = 1, 0.065, 0.001) places the grid; the runs decide where ours is.
# Censored runs continue with `make extend T_EXTEND=4e4`.
N := 1000
SCENE := $(ROOT)/data/scenes/laptop.ini
T_MAX := 2e4
SEEDS := $(shell seq 1 12)
NEAR := $(shell seq 1 24)
FRICTIONS := high low mid
MU_S_low := 0.001
MU_S_mid := 0.065
MU_S_high := 1
TAUS_high := 1e-5 1.5e-5 2e-5 2.5e-5 2.8e-5 3e-5 3.2e-5 3.4e-5 3.6e-5 3.8e-5 4e-5
TAUS_mid := 5e-6 1e-5 1.5e-5 1.8e-5 2e-5 2.2e-5 2.4e-5 2.6e-5 2.8e-5 3.2e-5
TAUS_low := 2e-6 4e-6 6e-6 7e-6 8e-6 9e-6 1.1e-5 1.3e-5 1.5e-5 1.8e-5
$(foreach t,3e-5 3.2e-5 3.4e-5 3.6e-5 3.8e-5,$(eval SEEDS_high_$(t) := $(NEAR)))
$(foreach t,2e-5 2.2e-5 2.4e-5 2.6e-5,$(eval SEEDS_mid_$(t) := $(NEAR)))
$(foreach t,9e-6 1.1e-5 1.3e-5 1.5e-5,$(eval SEEDS_low_$(t) := $(NEAR)))
FIG2_FRICTION := high
RESAMPLES := 100000
