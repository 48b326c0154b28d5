# SCALE=smoke: checks that every figure and the table are produced (minutes on 2 cores).
# Stresses are applied ratios tau_a/p_a (the default mixed control holds the Cauchy shear
# stress): up to 0.3 at mu_s = 1 and 0.1 at mu_s = 0.001, below the PRL's mu_c. At N = 150 an
# arrested packing's strain rate hovers at 0.7-1.7e-7 (docs/simulate.md, "The noise floor after
# arrest"), so the threshold is 5e-7 here. Four seeds at N = 150 do not resolve a divergence:
# the table's fits come out degenerate or undetermined, which is what the data say.
N := 150
SCENE := $(ROOT)/data/scenes/small.ini
T_MAX := 6000
SIM_OPTIONS := --gamma-dot-min 5e-7
FIG2_THRESHOLD := 5e-7
SEEDS := 1 2 3 4
FRICTIONS := low high
MU_S_low := 0.001
MU_S_high := 1
TAUS_low := 2e-6 5e-6 8e-6 1e-5
TAUS_high := 1e-5 2e-5 2.5e-5 3e-5
FIG2_FRICTION := high
RESAMPLES := 2000
# make adaptive: the campaign at mu_s = 1 with a small budget (a minute or two on 2 cores);
# at N = 150 it checks the loop, not the physics.
ADAPTIVE_OPTIONS := --bracket-seeds 2 --design-seeds 3 --seeds-per-step 2 --target-half-width 0.05 --max-runs 40
