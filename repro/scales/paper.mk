# SCALE=paper: the PRL's size, for a cluster (make -j on many cores, or `make slurm`).
# N = 1e4, t_max = 2e5 (1e7 steps), 1000 seeds per point, and the stresses of the PRL's Fig. 3,
# the only ones it lists, with one lower ratio per friction: mu = 0.082, 0.109, 0.116, 0.119
# (mu_s = 0.001), 0.243-0.248 (0.065), 0.327-0.35 (1). Applied ratios tau_a / p_a under the
# PRL's cell, the six-component Cauchy control (SIM_OPTIONS), in which the measured mu of an
# arrested packing equals the applied ratio and the steady-flow critical state at mu_s = 1 is
# the PRL's (mu_1 = 0.355 at N = 1000, against 0.378 under the default mixed cell;
# docs/reproduction.md, session 10). The frictions of the PRL's Fig. 5 whose stresses it does
# not list are better located with the adaptive campaign (`make adaptive`) than placed by guess.
# (Until session 10 this scale held the PK2-era stresses, tau_a = 1.2e-5-1.53e-5 at mu_s = 1:
# ratios 0.12-0.15 under today's cells, far below mu_c.)
N := 10000
SCENE := $(ROOT)/data/scenes/paper.ini
# The PRL's cell and the arrest threshold 1e-7 (under this cell the floor of an arrested
# packing at N = 1e4 is 3.0e-8: docs/simulate.md, "The noise floor after arrest"); paper.ini
# sets both since session 11, and the options say it again here.
SIM_OPTIONS := --control cauchy --gamma-dot-min 1e-7
T_MAX := 2e5
SEEDS := $(shell seq 1 1000)
FRICTIONS := low mid high
MU_S_low := 0.001
MU_S_mid := 0.065
MU_S_high := 1
TAUS_low := 5e-6 8.2e-6 1.09e-5 1.16e-5 1.19e-5
TAUS_mid := 2e-5 2.43e-5 2.46e-5 2.47e-5 2.48e-5
TAUS_high := 3e-5 3.27e-5 3.39e-5 3.48e-5 3.5e-5
FIG2_FRICTION := high
RESAMPLES := 100000
