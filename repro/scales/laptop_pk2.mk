# SCALE=laptop_pk2: the laptop scale as run before issue 9, with the PK2 cell it used (now
# options: SIM_OPTIONS below); its results are docs/results/laptop_pk2/. About 2 hours on 2
# cores. N = 1000 (data/scenes/laptop.ini with the old cell: METHOD's W, no quench, the PRL's
# arrest test at threshold 1e-7), three frictions from 1e-3 to 1, 12 seeds (4 at mu_s = 0.065), stresses chosen from a first
# pass at mu_s = 1 (arrested mu ~ 2.6-2.8 tau_a/p_a with the dilute reference cell; at
# tau_a = 1.1e-5 4 of 12 arrested at mu = 0.28-0.33, at 1.25e-5 all ran away, so mu_c ~ 0.34)
# and the PRL's mu_c at the other frictions. The largest stress per friction may flow.
N := 1000
SCENE := $(ROOT)/data/scenes/laptop.ini
SIM_OPTIONS := --control pk2 --cell-mass-factor 1 --volume-quench off --volume-damping 0 \
    --arrest-rate deviatoric \
    --arrest-criterion first_crossing
T_MAX := 2e4
SEEDS := $(shell seq 1 12)
# Four at the intermediate friction, to keep the scale within about 2 hours on 2 cores.
SEEDS_mid := $(shell seq 1 4)
FRICTIONS := high low mid
MU_S_low := 0.001
MU_S_mid := 0.065
MU_S_high := 1
TAUS_low := 1.5e-6 2.5e-6 3.2e-6 3.7e-6 4.1e-6
TAUS_mid := 4e-6 6e-6 7.5e-6 8.5e-6 9.2e-6
TAUS_high := 5e-6 8e-6 9.5e-6 1.03e-5 1.1e-5 1.25e-5
FIG2_FRICTION := high
RESAMPLES := 100000
