# SCALE=laptop_cauchy (issue 10): the laptop scale's scene at mu_s = 1 under the six-component
# Cauchy cell (--control cauchy: sigma = S in every component, so the normal stress
# differences are zero and the cell changes shape as the flow needs, as in the PRL's cell),
# the rest of the scene as SCALE=laptop (volume mass 0.01 quenched twice, arrest on the
# deviatoric rate held 100 tau0 at 1e-7). Chosen after steady flows under this cell gave
# mu_1 = 0.37 against the mixed cell's 0.378 and kept flowing at 0.35-0.36 to t = 1.2e4
# (docs/reproduction.md, session 10). A flow whose cell has become too thin ends as a runaway,
# censored where it stopped. 8 seeds per ratio. mu_s = 1 first (session 10: about 70
# core-minutes at 2e4); the two lower frictions added in session 11 around their steady-flow
# mu_1 (0.224 and 0.128 under this cell, docs/reproduction.md) and the mixed cell's arrest
# brackets: make -C repro SCALE=laptop_cauchy FRICTIONS="mid low" runs only those.
N := 1000
SCENE := $(ROOT)/data/scenes/laptop.ini
SIM_OPTIONS := --control cauchy
T_MAX := 2e4
SEEDS := $(shell seq 1 8)
FRICTIONS := high mid low
MU_S_high := 1
MU_S_mid := 0.065
MU_S_low := 0.001
TAUS_high := 2e-5 2.5e-5 2.8e-5 3e-5 3.2e-5 3.3e-5 3.4e-5 3.5e-5 3.6e-5 3.7e-5
TAUS_mid := 1e-5 1.5e-5 1.8e-5 2e-5 2.1e-5 2.2e-5 2.3e-5 2.4e-5 2.5e-5 2.6e-5
TAUS_low := 4e-6 6e-6 8e-6 9e-6 1e-5 1.1e-5 1.15e-5 1.2e-5 1.3e-5 1.4e-5
FIG2_FRICTION := high
RESAMPLES := 100000
