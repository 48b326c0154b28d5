# SCALE=laptop_record (issue 10): the design of the laptop reproduction's outcome of record
# (docs/results/laptop/), as one grid: the PRL's six-component cell (SCALE=laptop_cauchy's
# scene), N = 1000, t_max 6e4, three frictions. At each friction at least 6 ratios below the
# measured mu_c, the top two within 0.03 of it, and ratios above it where runs flow on;
# 16 seeds per ratio and 20 on the ratios within about 0.03 of mu_c (more would be
# `SEEDS_<friction>_<tau>=...`). The record itself was gathered on this grid over sessions
# 10-23 (some ratios have more seeds, the campaigns' extra ratios at mu_s = 0.065, censored runs
# extended to 1.8e5-2e5) and its tables are remade with `make RECORDS=... records` (README).
# A fresh `make -C repro SCALE=laptop_record -j 2` is 676 runs (the record's 828 runs cost
# 8.2e11 particle-steps, about 14 core-hours at today's speed); then
# `make ... extend T_EXTEND=1.8e5` for the runs near mu_c still flowing.
# SCALE=laptop_cauchy keeps the session-11 grid (t_max 2e4, 8 seeds) that the campaign
# comparisons of docs/campaign.md were made against.
include $(ROOT)/repro/scales/laptop_cauchy.mk
T_MAX := 6e4
SEEDS := $(shell seq 1 16)
NEAR := $(shell seq 1 20)
TAUS_high := 2e-5 2.5e-5 2.8e-5 3e-5 3.2e-5 3.3e-5 3.4e-5 3.5e-5 3.6e-5 3.7e-5 3.8e-5 4e-5
TAUS_mid := 5e-6 1e-5 1.5e-5 1.8e-5 2e-5 2.1e-5 2.2e-5 2.3e-5 2.4e-5 2.45e-5 2.5e-5 2.6e-5 3.25e-5
TAUS_low := 2e-6 4e-6 6e-6 8e-6 9e-6 1e-5 1.1e-5 1.15e-5 1.2e-5 1.3e-5 1.4e-5 1.5e-5 1.6e-5 1.8e-5
# The near ratios' seeds only when SEEDS is not given on the command line, so that
# `SEEDS="17 18"` means those seeds at every ratio.
ifneq ($(origin SEEDS),command line)
$(foreach t,3.6e-5 3.7e-5 3.8e-5 4e-5,$(eval SEEDS_high_$(t) := $(NEAR)))
$(foreach t,2.3e-5 2.4e-5 2.45e-5 2.5e-5 2.6e-5,$(eval SEEDS_mid_$(t) := $(NEAR)))
$(foreach t,1.3e-5 1.4e-5 1.5e-5 1.6e-5,$(eval SEEDS_low_$(t) := $(NEAR)))
endif
