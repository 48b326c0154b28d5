# The paper's pipeline: simulate -> postprocess -> tabulate -> gnuplot.
#   make -C repro SCALE=smoke|laptop|paper [-j N]
# One target per run (make -j parallelises; an interrupted make resumes; a changed scene, N,
# t_max or mu_s reruns the runs it affects, new stresses or seeds only add runs). Outputs in repro/out/$(SCALE)/.
SCALE ?= smoke
ROOT := $(abspath $(dir $(lastword $(MAKEFILE_LIST)))/..)
BIN ?= $(ROOT)/build/bin
include $(ROOT)/repro/scales/$(SCALE).mk
# PRESET=fast|default|paper: simulate's --preset for every run of the scale (a setting the scale
# or its scene gives wins, and simulate says so on stderr), with its own outputs in
# repro/out/$(SCALE)-$(PRESET)/; `make -C repro SCALE=laptop PRESET=fast` is the laptop scale
# at the fast preset's time step (docs/speed-accuracy.md).
PRESET ?=
OUT := $(ROOT)/repro/out/$(SCALE)$(if $(PRESET),-$(PRESET))
RUN_OPTIONS := $(if $(PRESET),--preset $(PRESET)) $(SIM_OPTIONS)

# run files: $(OUT)/runs/<friction>/<tau>/<seed>.tsv
# SEEDS_<friction>_<tau>, else SEEDS_<friction>, else SEEDS: the seeds of a stress (more near
# mu_c). SIM_OPTIONS (optional) are added to every simulate command, after the scene (so they
# override it).
seeds_of = $(or $(SEEDS_$(1)_$(2)),$(SEEDS_$(1)),$(SEEDS))
RUNS := $(foreach f,$(FRICTIONS),$(foreach t,$(TAUS_$(f)),$(foreach s,$(call seeds_of,$(f),$(t)),$(OUT)/runs/$(f)/$(t)/$(s).tsv)))
# DONE_ONLY=1: the tables and figures from the runs finished so far (records present and not
# interrupted), starting none; for a scale spread over sittings.
ifeq ($(DONE_ONLY),1)
RUNS := $(foreach r,$(RUNS),$(if $(and $(wildcard $(r)),$(if $(wildcard $(r).exit),,yes)),$(r)))
endif

.PHONY: all runs extend clean FORCE print-runs slurm slurm-status
all: $(OUT)/groups.tsv $(OUT)/table.tsv $(OUT)/table.md $(OUT)/table_lognormal.tsv $(OUT)/compare.md $(OUT)/fig2.png $(OUT)/fig3.png $(OUT)/fig4.png $(OUT)/fig5.png boundary collapse
runs: $(RUNS)

# A run depends on its scene file and on a stamp holding the parameters it is run with
# (scene path, N, t_max, mu_s, PRESET and SIM_OPTIONS): the stamp is rewritten only when they change (the scene's
# content is a prerequisite of its own), so editing the scale file
# (adding stresses or seeds, say) reruns only the runs whose parameters changed.
# STAMPS_FROZEN=1 (the Slurm back end's listing, after `make stamps`): take the stamps as they
# are, so that `make -n` lists only the runs that are really out of date.
STAMPS := $(foreach f,$(FRICTIONS),$(OUT)/runs/$(f)/parameters)
define STAMP_RULE
ifeq ($(STAMPS_FROZEN),1)
$(OUT)/runs/$(1)/parameters: ;
else
$(OUT)/runs/$(1)/parameters: FORCE
	@mkdir -p $$(@D)
	@printf 'scene=%s n=%s t_max=%s mu_s=%s options=%s\n' '$(SCENE)' '$(N)' '$(T_MAX)' '$(MU_S_$(1))' '$(strip $(RUN_OPTIONS))' > $$@.new
	@if cmp -s $$@.new $$@; then rm $$@.new; else mv $$@.new $$@; fi
endif
endef
$(foreach f,$(FRICTIONS),$(eval $(call STAMP_RULE,$(f))))
.PHONY: stamps
stamps: $(STAMPS)

# One line per run (repro/run_one.sh: atomic record, resumes an interrupted run file, keeps
# simulate's exit code); the Slurm back end runs exactly these lines, read from `make -n`.
define RUN_RULE
$(OUT)/runs/$(1)/$(2)/%.tsv: $(OUT)/runs/$(1)/parameters $(SCENE)
	bash $(ROOT)/repro/run_one.sh $$@ $(OUT)/runs/$(1)/parameters $(SCENE) $(BIN) -- --scene $(SCENE) --n $(N) --mu-s $(MU_S_$(1)) --tau $(2) --seed $$* --t-max $(T_MAX) $(RUN_OPTIONS)
endef
$(foreach f,$(FRICTIONS),$(foreach t,$(TAUS_$(f)),$(eval $(call RUN_RULE,$(f),$(t)))))

# The list of runs, rewritten only when it changes, so that dropping a stress remakes runs.tsv.
$(OUT)/run_list: FORCE
	@mkdir -p $(@D)
	@printf '%s\n' $(RUNS) > $@.new
	@if cmp -s $@.new $@; then rm $@.new; else mv $@.new $@; fi

# RECORDS=FILE (with OUT=DIR): the statistics, tables and figures of a file of records instead
# of the scale's runs (e.g. several sessions' runs of one scene pooled; any ratios and seeds);
# `make RECORDS=FILE OUT=DIR records`. The scale names the scene only for Fig. 2 and the stamps,
# which records mode does not make.
ifneq ($(RECORDS),)
ifneq ($(abspath $(RECORDS)),$(abspath $(OUT)/runs.tsv)) # else the records are runs.tsv itself
$(OUT)/runs.tsv: $(RECORDS)
	@mkdir -p $(@D)
	@head -1 $< | grep -q '^mu_s	tau_a	' || { echo "make: RECORDS=$<: not a file of simulate's records (no header)" >&2; exit 2; }
	cp $< $@.tmp
	mv $@.tmp $@
endif
else
$(OUT)/runs.tsv: $(RUNS) $(OUT)/run_list
	$(BIN)/simulate --record-columns > $@.tmp
	cat $(RUNS) >> $@.tmp
	mv $@.tmp $@
endif

# Outcome per group: arrested, censored at t_max, runaway; mu and phi of the arrested runs.
$(OUT)/groups.tsv: $(OUT)/runs.tsv $(ROOT)/repro/summarize_runs.sh
	bash $(ROOT)/repro/summarize_runs.sh $< > $@.tmp
	mv $@.tmp $@

# MEAN_INTERVAL: the interval of each group's censored log-normal mean, profile (default since
# 2026-12-21) or wald (the results committed before that; docs/statistics.md).
MEAN_INTERVAL ?= profile
$(OUT)/ensemble.tsv: $(OUT)/runs.tsv
	$(BIN)/postprocess ensemble --resamples $(RESAMPLES) --mean-interval $(MEAN_INTERVAL) --out $@ $<

$(OUT)/powerlaw.tsv: $(OUT)/ensemble.tsv
	$(BIN)/postprocess powerlaw --out $@ $<

$(OUT)/table.tsv: $(OUT)/ensemble.tsv $(OUT)/powerlaw.tsv
	$(BIN)/tabulate --out $@ $^

# The same fit of the censored log-normal's mean (ensemble's ln_mean), which unlike the PRL's
# mean of the arrested runs accounts for the censored ones (docs/statistics.md); so a point
# where few runs arrested stays in (its interval says how little it knows), and only a mean
# that falls past the peak is left out.
$(OUT)/powerlaw_lognormal.tsv: $(OUT)/ensemble.tsv
	$(BIN)/postprocess powerlaw --tbar-column ln_mean --lo-column ln_mean_lo \
	    --hi-column ln_mean_hi --min-arrested-fraction 0 --out $@ $<

$(OUT)/table_lognormal.tsv: $(OUT)/ensemble.tsv $(OUT)/powerlaw_lognormal.tsv
	$(BIN)/tabulate --out $@ $^

# The fits with t0 within the measured collapse (table_t0.tsv, table_t0_arrested.tsv) need the
# runs' time series (flow_state.tsv), or the collapse given as T0_RANGE (postprocess powerlaw's
# --t0-range, e.g. "1=562.4:794.3,0.065=794.3:1190": a committed collapse_time.tsv's brackets);
# NO_SERIES=1 (tables_from_records.sh: records alone) without T0_RANGE leaves them out of
# compare.md and Fig. 5.
T0_RANGE ?=
T0_TABLE := $(if $(and $(filter 1,$(NO_SERIES)),$(if $(T0_RANGE),,no range)),,$(OUT)/table_t0.tsv)
T0_TABLES := $(if $(T0_TABLE),$(T0_TABLE) $(OUT)/table_t0.md $(OUT)/table_t0_arrested.tsv)
T0_LABEL := censored log-normal mean; t0 in the measured collapse
# Beside the paper: the fits against the PRL's values and issue 10's targets.
$(OUT)/compare.md: $(OUT)/table.tsv $(OUT)/table_lognormal.tsv $(T0_TABLES) $(ROOT)/repro/compare_paper.sh
	{ bash $(ROOT)/repro/compare_paper.sh $(OUT)/table.tsv "mean t_c of arrested runs (PRL)"; echo; \
	  bash $(ROOT)/repro/compare_paper.sh $(OUT)/table_lognormal.tsv "censored log-normal mean"; \
	  $(if $(T0_TABLE),echo; bash $(ROOT)/repro/compare_paper.sh $(T0_TABLE) "$(T0_LABEL)"; \
	  echo; bash $(ROOT)/repro/compare_paper.sh $(OUT)/table_t0_arrested.tsv "mean t_c of arrested runs (PRL); t0 in the measured collapse";) } > $@.tmp
	mv $@.tmp $@

# Every table, the comparison and Figs. 3-5 of RECORDS (above).
.PHONY: records
records: $(OUT)/groups.tsv $(OUT)/table.tsv $(OUT)/table.md $(OUT)/table_lognormal.tsv $(T0_TABLES) \
    $(OUT)/compare.md $(OUT)/fig3.png $(OUT)/fig4.png $(OUT)/fig5.png

$(OUT)/table.md: $(OUT)/ensemble.tsv $(OUT)/powerlaw.tsv
	$(BIN)/tabulate --format markdown --out $@ $^

# Two boundaries per (mu_s, N) that need no power law (postprocess boundary: a logistic
# midpoint and width with profile intervals; docs/reproduction.md, session 19): where the runs
# stop decelerating all the way to arrest (flow_state.tsv's log_slope of gamma_dot against t
# over each run's late window <= FLOW_SLOPE), and where half of them arrest by t_max. Fig. 2's
# time series are what flow_state.sh reads, so records alone cannot remake these two.
FLOW_SLOPE ?= -1
.PHONY: boundary
boundary: $(OUT)/boundary_flow.tsv $(OUT)/boundary_arrest.tsv
$(OUT)/flow_state.tsv: $(RUNS) $(OUT)/run_list $(ROOT)/repro/flow_state.sh $(ROOT)/repro/median.awk
	bash $(ROOT)/repro/flow_state.sh $(BIN) $(RUNS) > $@.tmp
	mv $@.tmp $@
$(OUT)/boundary_flow.tsv: $(OUT)/flow_state.tsv
	$(BIN)/postprocess boundary --outcome-column log_slope --outcome-at-most $(FLOW_SLOPE) --out $@ $<
$(OUT)/boundary_arrest.tsv: $(OUT)/runs.tsv
	$(BIN)/postprocess boundary --by-time $(T_MAX) --out $@ $<

# t0 measured (session 20): the collapse from the dilute start per friction (flow_state.tsv's
# t_peak and t_settle), and the censored log-normal fit with t0 fitted within each friction's
# bracket [median t_peak, median t_settle] (session 21; session 20 held it at t_settle), so
# that alpha is not traded against a free t0 (docs/statistics.md); table.tsv stays the PRL's
# free fit (issue 10's table of record is table_t0.tsv: docs/reproduction.md, session 22).
# The same bracket for the PRL's mean of the arrested runs: powerlaw_t0_arrested.tsv.
.PHONY: collapse
collapse: $(OUT)/collapse_time.tsv $(OUT)/table_t0.tsv $(OUT)/table_t0.md $(OUT)/table_t0_arrested.tsv
$(OUT)/collapse_time.tsv: $(OUT)/flow_state.tsv $(ROOT)/repro/collapse_time.sh $(ROOT)/repro/median.awk
	bash $(ROOT)/repro/collapse_time.sh $< > $@.tmp
	mv $@.tmp $@
T0_RANGE_SOURCE := $(if $(T0_RANGE),,$(OUT)/flow_state.tsv $(ROOT)/repro/collapse_time.sh)
T0_RANGE_ARGUMENT = $(or $(T0_RANGE),$$(bash $(ROOT)/repro/collapse_time.sh --t0-range $(OUT)/flow_state.tsv))
$(OUT)/powerlaw_t0.tsv: $(OUT)/ensemble.tsv $(T0_RANGE_SOURCE)
	$(BIN)/postprocess powerlaw --tbar-column ln_mean --lo-column ln_mean_lo \
	    --hi-column ln_mean_hi --min-arrested-fraction 0 \
	    --t0-range "$(T0_RANGE_ARGUMENT)" --out $@ $<
$(OUT)/powerlaw_t0_arrested.tsv: $(OUT)/ensemble.tsv $(T0_RANGE_SOURCE)
	$(BIN)/postprocess powerlaw --t0-range "$(T0_RANGE_ARGUMENT)" --out $@ $<
$(OUT)/table_t0.tsv: $(OUT)/ensemble.tsv $(OUT)/powerlaw_t0.tsv
	$(BIN)/tabulate --out $@ $^
# The same table in Markdown: issue 10's table of record as a paper prints it.
$(OUT)/table_t0.md: $(OUT)/ensemble.tsv $(OUT)/powerlaw_t0.tsv
	$(BIN)/tabulate --format markdown --out $@ $^
$(OUT)/table_t0_arrested.tsv: $(OUT)/ensemble.tsv $(OUT)/powerlaw_t0_arrested.tsv
	$(BIN)/tabulate --out $@ $^

# Fig. 2: gamma_dot(t) and phi(t) of seed 1 at every stress of one friction, with the scene's
# arrest threshold (FIG2_THRESHOLD of the scale, else the scene's gamma-dot-min, else
# simulate's default 1e-9).
THRESHOLD := $(or $(FIG2_THRESHOLD),$(shell awk -F'[ =]+' '$$1 == "gamma-dot-min" { print $$2 }' $(SCENE)),1e-9)
FIG2_SERIES := $(foreach t,$(TAUS_$(FIG2_FRICTION)),$(OUT)/runs/$(FIG2_FRICTION)/$(t)/1.tsv)
ifeq ($(DONE_ONLY),1)
FIG2_SERIES := $(filter $(RUNS),$(FIG2_SERIES))
endif
$(OUT)/fig2.png: $(FIG2_SERIES) $(ROOT)/repro/plots/fig2.gp
	gnuplot -e "files='$(FIG2_SERIES:.tsv=.series.tsv)'; out='$(OUT)/fig2'; threshold=$(THRESHOLD)" \
	    $(ROOT)/repro/plots/fig2.gp

# Fig. 3: survival of t_c per (mu_s, tau_a) group with the fitted log-normal.
$(OUT)/fig3.png: $(OUT)/runs.tsv $(OUT)/ensemble.tsv $(ROOT)/repro/plots/fig3.sh
	bash $(ROOT)/repro/plots/fig3.sh $(BIN) $(OUT)

# Fig. 4: mean t_c against mu with the power-law fits, and Delta against mu.
$(OUT)/fig4.png: $(OUT)/ensemble.tsv $(OUT)/powerlaw.tsv $(ROOT)/repro/plots/fig4.sh
	bash $(ROOT)/repro/plots/fig4.sh $(OUT)

# Fig. 5: mu_c and phi_c against mu_s with the reference values, and alpha against mu_s.
$(OUT)/fig5.png: $(OUT)/table.tsv $(T0_TABLE) $(ROOT)/repro/plots/fig5.gp
	gnuplot -e "table='$(OUT)/table.tsv'; $(if $(T0_TABLE),table_t0='$(T0_TABLE)'; )out='$(OUT)/fig5'" $(ROOT)/repro/plots/fig5.gp

# Censored runs continue from their run file to T_EXTEND (simulate --resume --t-max), instead
# of being rerun; then the tables and figures are remade. Runaway flows (censored before
# t_max, t_c < t_max) cannot continue and are left. make extend T_EXTEND=4e4
T_EXTEND ?= $(shell awk 'BEGIN {print 2 * $(T_MAX)}')
JOBS ?= $(shell nproc)
extend: $(RUNS)
	@printf '%s\n' $(RUNS) | xargs -P $(JOBS) -I{} sh -c 'f={}; b=$${f%.tsv}; \
	    if bash $(ROOT)/repro/record.sh censored $(BIN) $$f; then \
	        $(BIN)/simulate --resume $$b.h5 --t-max $(T_EXTEND) --timeseries $$b.series.tsv > $$f.tmp && mv $$f.tmp $$f; \
	    fi'
	$(MAKE) -f $(firstword $(MAKEFILE_LIST)) SCALE=$(SCALE) all

# The adaptive campaign at one friction (repro/campaign.sh, docs/campaign.md): the same
# records, ensemble and tables as the grid, under $(OUT)/adaptive/.
ADAPTIVE_FRICTION ?= high
ADAPTIVE_OPTIONS ?=
P_A ?= 1e-4
.PHONY: adaptive
adaptive:
	bash $(ROOT)/repro/campaign.sh $(OUT)/adaptive $(BIN) $(SCENE) $(N) $(MU_S_$(ADAPTIVE_FRICTION)) $(P_A) $(JOBS) '$(strip $(RUN_OPTIONS))' '--run-t-max $(T_MAX) $(ADAPTIVE_OPTIONS)'

# The cluster back end (repro/slurm.sh; docs/reproduction.md, "On a cluster").
slurm:
	@bash $(ROOT)/repro/slurm.sh submit $(SCALE) $(OUT) $(BIN)
slurm-status:
	@bash $(ROOT)/repro/slurm.sh status $(SCALE) $(OUT) $(BIN)
print-runs:
	@printf '%s\n' $(RUNS)
# One line per friction: its name and mu_s (repro/tables_from_records.sh).
.PHONY: print-frictions
print-frictions:
	@$(foreach f,$(FRICTIONS),printf '%s %s\n' $(f) $(MU_S_$(f));)

clean:
	rm -rf $(OUT)

FORCE:
