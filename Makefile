# Cohesive powders under isotropic loads (Gilabert, Roux & Castellanos 2008) with YADE.
#
#   make run         the main job: set-up, a small default study (yade-scripts/tables/default.table)
#                    end to end, and its report (results/report/report.md); resumes if interrupted
#   make test        set-up (Debian packages, YADE + plugin build) and the test suite
#   make yade        only the set-up; rebuilds what changed in custom-law-cpp/
#   make which-yade  absolute path of the project's yade (the one with the plugin)
#   make study TABLE=yade-scripts/tables/series-n1400.table
#                    every row of a parameter table with yade-batch (one thread per job,
#                    as many jobs as cores), into results/<table name>/<description>/;
#                    the table is checked first, and rerunning resumes each row
#   make report      results/report/report.md (+ PNGs, + report-stages.md, each sample's stages) from whatever runs results/ holds
#   make bench-engine  CohPowderEngine2D against the engines on YADE's containers and LAMMPS (installed if missing),
#                    N = 1400 / 5600 / 11200, 1 and 2 threads, and its profile (results/benchmark/engine.md)
#   make bench       bench-engine, then the speed figures of the engines on YADE's containers
#                    (results/benchmark/benchmark.md): plugin against YADE's linear
#                    law, the plugin's engines against YADE's stock ones, N = 1400 / 5600 / 11200,
#                    threads, side-by-side runs, LAMMPS if installed
#                    (apt-get install lammps); needs the cohesionless state of the free-s1 sample
#   make bench-stages  four stages of the N = 1400 sample t2RR-s1 rerun from their parents' checkpoints
#                    (on this machine only) with the plugin's engines and with YADE's loop and integrator:
#                    the same stages bit for bit, and their wall and CPU times (results/benchmark/stages.md)
#   make bench-quench  six stages of the N = 1400 sample t2RR-p0.002 rerun from their parents' checkpoints
#                    (this machine only) with the default quench and with quench_local_damping = 0.7: steps,
#                    CPU time and how far apart the two states are (results/benchmark/stages-quench_local_damping-0.7.json,
#                    shown by the report's section "The quench's damping ratio")
#   make bench-builds OTHER=PREFIX  this build against the one installed under PREFIX (e.g. a clone of the
#                    revision before a plugin change), alternately on two checkpoints of t2RR-s1 (this
#                    machine only): steps/s and whether they give the same bits (results/benchmark/builds.md)
#   make bench-moduli  the elastic-moduli solve against N, 1400 to 11200 (results/benchmark/moduli.md)
#   make bench-threads STATE=FILE  one against two OpenMP threads on a state file of the study (a stage's or a
#                    pause's), alternated: steps/s printed (the README's t2RR-n5600-ld figures)
#   make one-step    the report's "one pressure step against a numerical setting" (yade-scripts/one_step.py,
#                    results/one-step/): loading steps of the default sample rerun from their
#                    committed states with cell_mass 0.01 to 10 (two) and 0.01, 1 (Table IV's), one of
#                    the N = 1400 sample with 0.01 and 1 (about 1.5 h on one core); and the first two
#                    of those steps with time-step factors 0.025 to 0.2, and 0.0999998 to 0.1000002
#                    (changes of 1e-6 that show the step's chaos); the first compression (P* = 0 -> 0.01)
#                    of the N = 1400 samples t2RR-s1..s3 and of the N = 800 and 400 error-vs-time samples
#                    (n800-s21..s23, ref-s21..s23, whose states only this machine has) with cell_mass 0.01
#                    and 1 (another 4 h); the first unloading step (P* = 13.34 -> 10) of t2-s3 and t2-s1
#                    with cell_damping 0.25 (three replicas, 0.2499999-0.2500001) and 0 (about 0.6 h);
#                    the first compression of the N = 400 gel t2RR-v0.095 and of the default sample with
#                    cell_mass 1 and 10 (0.6 h) and with I_a 0.05 (the default), 0.01, 0.002, 0.0005, 0.0002
#                    (the last three bind: about 2 h), both with 0.0001 (2 h), and the default sample with
#                    0.0001 and quench_time 5000 (no quench before the compression ends: 0.5 h); values
#                    already run are skipped
#   make first-compression  the large-RR gel's first compression (P* = 0 -> 0.01) at I_a = 1e-4 and at the default,
#                    from t2RR-large-ld's gel (yade-scripts/tables/first-compression.table; 56 and 25 min on one core);
#                    its rows' folders get that gel's states and summary rows once, and rerunning resumes
#
# The YADE build lives in .yade/ of this clone; the verified source tarball and
# the ccache in $(COHESIVE_CACHE) (machine-level, shared by clones).

SHELL        := /bin/bash
PYTHON       := /usr/bin/python3
YADE_PREFIX  := $(CURDIR)/.yade/install
YADE         := $(YADE_PREFIX)/bin/yade
YADE_BATCH   := $(YADE_PREFIX)/bin/yade-batch
TABLE        ?= yade-scripts/tables/series-n1400.table
STUDY        := results/$(basename $(notdir $(TABLE)))
STAMP        := .yade/deps.stamp
PLUGIN_SRC   := $(wildcard custom-law-cpp/*.hpp custom-law-cpp/*.cpp) custom-law-cpp/build-yade.sh custom-law-cpp/fetch-yade-source.sh

SUMMARIES    := $(wildcard results/*/*/summary.csv)
STATES       := $(wildcard results/*/*/states/*.npz)
ONE_STEPS    := $(wildcard results/one-step/*/*.csv)
# what the standing and the work left read besides the summaries: the plans, the pauses, the replacements, the tables
PROGRESS     := $(wildcard results/*/*/stages.json results/*/*/progress.json results/*/*/superseded.txt results/*/*/failure.json) \
                $(wildcard yade-scripts/tables/*.table)
ANALYSIS     := $(wildcard analysis/*.py) analysis/paper_values.csv

.PHONY: deps yade which-yade run test study report bench bench-engine bench-stages bench-quench bench-builds bench-moduli bench-threads one-step first-compression clean-build

deps: $(STAMP)
$(STAMP): custom-law-cpp/install-deps.sh
	custom-law-cpp/install-deps.sh
	@mkdir -p .yade && touch $@

yade: $(YADE)
$(YADE): $(STAMP) $(PLUGIN_SRC)
	custom-law-cpp/build-yade.sh
	@touch $@

which-yade:
	@echo $(YADE)

test: $(YADE)
	$(PYTHON) -m pytest -q --durations=15 tests

study: $(YADE)
	$(PYTHON) yade-scripts/table.py $(TABLE)
	@mkdir -p $(STUDY)
	$(YADE_BATCH) --job-threads=1 --log '$(STUDY)/@.log' $(TABLE) yade-scripts/run_sample.py

bench: $(YADE) bench-engine
	OMP_NUM_THREADS=1 $(YADE) -n -j1 -x yade-scripts/benchmark.py

# CohPowderEngine2D against the engines on YADE's containers and LAMMPS (installed if missing): results/benchmark/engine.md
bench-engine: $(YADE)
	@command -v lmp >/dev/null || { echo "installing Debian's lammps for the benchmark" >&2; \
	    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends lammps >&2; }
	OMP_NUM_THREADS=1 $(YADE) -n -j1 -x yade-scripts/engine_speed.py

# stages of t2RR-s1 (line 6 of the table): the Table IV step, dense loading steps, an unloading step
bench-stages: $(YADE)
	OMP_NUM_THREADS=1 $(YADE) -n -j1 -x yade-scripts/stage_speed.py yade-scripts/tables/series-n1400.table 6 \
	    --stages 11-load-p0.2371,16-load-p1,22-load-p5.623,40-unload-p0.1778

# stages of t2RR-p0.002 (line 12 of the table): elastic and collapsing loading steps from P* = 0.0027 to 1.1, an unloading step
bench-quench: $(YADE)
	OMP_NUM_THREADS=1 $(YADE) -n -j1 -x yade-scripts/stage_speed.py yade-scripts/tables/special-n1400.table 12 \
	    --stages 01-load-p0.002667,04-load-p0.006325,11-load-p0.04743,12-load-p0.06325,22-load-p1.125,40-unload-p0.6325 \
	    --variant quench_local_damping=0.7

# this build against another install (OTHER=its prefix, e.g. a clone of the revision before a plugin change) on
# checkpoints of t2RR-s1: results/benchmark/builds.md
BUILD_CHECKPOINTS ?= results/series-n1400/t2RR-s1/checkpoints/16-load-p1.yade.gz results/series-n1400/t2RR-s1/checkpoints/40-unload-p0.1778.yade.gz
bench-builds: $(YADE)
	OMP_NUM_THREADS=1 $(YADE) -n -j1 -x yade-scripts/build_speed.py --against $(OTHER) $(BUILD_CHECKPOINTS)

# one against two threads on a state of the study, printed (STATE= a state or pause file; the README measured the
# pause of stage 07, STATE=results/large-n5600/t2RR-n5600-ld/pauses/07-load-p0.07499.npz, while it existed)
STATE ?= results/large-n5600/t2RR-n5600-ld/states/06-load-p0.05623.npz
bench-threads: $(YADE)
	OMP_NUM_THREADS=1 $(YADE) -n -j1 -x yade-scripts/thread_speed.py $(STATE)

# the moduli solve against N (plain Python, on a committed state): results/benchmark/moduli.md
bench-moduli:
	$(PYTHON) analysis/bench_moduli.py

ONE_STEP     := OMP_NUM_THREADS=1 $(YADE) -n -j1 -x yade-scripts/one_step.py
one-step: $(YADE)
	$(ONE_STEP) results/default/t2RR-n300/states/09-load-p0.1334.npz --to 0.1778279410038922 --set cell_mass=1,0.01,0.1,10
	$(ONE_STEP) results/default/t2RR-n300/states/14-load-p0.5623.npz --to 0.7498942093324554 --set cell_mass=1,0.01,0.1,10
	$(ONE_STEP) results/default/t2RR-n300/states/10-load-p0.1778.npz --to 0.2371373705661654 --set cell_mass=1,0.01
	$(ONE_STEP) results/series-n1400/t2RR-s1/states/09-load-p0.1334.npz --to 0.1778279410038922 --set cell_mass=0.01,1
	$(ONE_STEP) results/default/t2RR-n300/states/09-load-p0.1334.npz --to 0.1778279410038922 --set dt_safety=0.1,0.1000001,0.0999999,0.1000002,0.0999998,0.025,0.05,0.2
	$(ONE_STEP) results/default/t2RR-n300/states/14-load-p0.5623.npz --to 0.7498942093324554 --set dt_safety=0.1,0.1000001,0.0999999,0.1000002,0.0999998,0.025,0.05,0.2
	for s in t2RR-s3 t2RR-s2 t2RR-s1; do $(ONE_STEP) results/series-n1400/$$s/states/prep-p0.npz --to 0.01 --set cell_mass=0.01,1 || exit 1; done
	for s in n800-s21 n800-s22 n800-s23 ref-s21 ref-s22 ref-s23; do state=results/error-vs-time/$$s/states/prep-p0.npz; \
		if [ ! -f $$state ]; then echo "one-step: skipped $$state (not committed: only the machine that ran $$s has it)"; continue; fi; \
		$(ONE_STEP) $$state --to 0.01 --set cell_mass=0.01,1 || exit 1; done
	for s in t2-s3 t2-s1; do $(ONE_STEP) results/series-n1400/$$s/states/25-load-p13.34.npz --to 10 \
		--set cell_damping=0.25,0.2500001,0.2499999,0 || exit 1; done
	for s in special-n1400/t2RR-v0.095 default/t2RR-n300; do $(ONE_STEP) results/$$s/states/prep-p0.npz --to 0.01 \
		--set cell_mass=1,10 || exit 1; $(ONE_STEP) results/$$s/states/prep-p0.npz --to 0.01 --set i_a=0.05,0.01,0.002,0.0005,0.0002 || exit 1; done
	for s in special-n1400/t2RR-v0.095 default/t2RR-n300; do $(ONE_STEP) results/$$s/states/prep-p0.npz --to 0.01 \
		--set i_a=0.0001 || exit 1; done
	$(ONE_STEP) results/default/t2RR-n300/states/prep-p0.npz --to 0.01 --set i_a=0.0001 --with quench_time=5000

# each row's folder starts with t2RR-large-ld's gel: its prep-aggregated and prep-p0 states and summary rows
FIRST_TABLE  := yade-scripts/tables/first-compression.table
FIRST_GEL    := results/special-n1400/t2RR-large-ld
first-compression: $(YADE)
	for s in $$(awk '!/^#/ && NF && $$1 != "description" {print $$1}' $(FIRST_TABLE)); do d=results/first-compression/$$s; \
		[ -f $$d/summary.csv ] && continue; mkdir -p $$d/states && \
		cp $(FIRST_GEL)/states/prep-aggregated.npz $(FIRST_GEL)/states/prep-p0.npz $$d/states/ && \
		awk -F, 'NR == 1 || $$1 == "prep-aggregated" || $$1 == "prep-p0"' $(FIRST_GEL)/summary.csv > $$d/summary.csv || exit 1; done
	$(MAKE) study TABLE=$(FIRST_TABLE)

run: $(YADE)
	$(MAKE) study TABLE=yade-scripts/tables/default.table
	$(MAKE) report
	@echo "report: $(CURDIR)/results/report/report.md"

report: results/report/report.md
results/report/report.md: $(SUMMARIES) $(STATES) $(ONE_STEPS) $(PROGRESS) $(ANALYSIS)
	$(PYTHON) analysis/report.py results results/report

clean-build:
	rm -rf .yade
