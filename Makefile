# Quick start: `make demo` and `make test` both work on a fresh machine with
# only Python 3.11: they create .venv and install the package first.
PYTHON ?= python3.11
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: install test test-fast fuzz demo bench dictionary library-demos results calibration validation experience experience-noise experience-friction experience-validation ranker ranker-report validation-test clean

install: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test]"
	touch $(STAMP)

# Whole suite, simulation tests included (they are marked `sim`).
test: install
	$(BIN)/python -m pytest -q --durations=15

# Everything but the Drake simulation tests, for quick iteration.
test-fast: install
	$(BIN)/python -m pytest -q --durations=15 -m "not sim"

# Property-based tests of every loader (tests/test_fuzz_loaders.py) with many more examples
# than `make test` runs, from a random seed (`make fuzz FUZZ_SEED=...` repeats a run).
FUZZ_EXAMPLES ?= 2000
ifeq ($(FUZZ_SEED),)
FUZZ_SEED := $(shell od -An -N4 -tu4 /dev/urandom | tr -d ' ')
endif
fuzz: install
	@echo "make fuzz: $(FUZZ_EXAMPLES) examples per test, seed $(FUZZ_SEED)"
	PARTGRASP_FUZZ_EXAMPLES=$(FUZZ_EXAMPLES) PARTGRASP_FUZZ_RANDOM=1 \
		$(BIN)/python -m pytest -q --durations=15 tests/test_fuzz_loaders.py \
		--hypothesis-seed=$(FUZZ_SEED)

demo: install
	$(BIN)/partgrasp demo --output out/demo

# The default dictionary shipped in the package, rebuilt from the checked-in (already
# validated) training demonstrations: byte-identical on the machine that made it (see
# tests/test_default_dictionary.py for another CPU).
DEFAULT_DICT := partgrasp_drake/data/default_dictionary.npz
dictionary: install
	$(BIN)/partgrasp learn examples/library/demos.yaml -o $(DEFAULT_DICT) --compact --seed 0

# The training library's demonstrations, executed in simulation; only those that work are
# kept (examples/library/demos.yaml). About 10 minutes on 2 cores.
library-demos: install
	$(BIN)/python examples/library/teach.py
	$(BIN)/partgrasp validate-demos examples/library/demos_raw.yaml \
		-o examples/library/demos.yaml --workers 2

# docs/results.md and its figures (learns the library again, runs the novel-set and clutter
# trials; records in out/results/ are resumed). The counts are those of the committed page:
# 10 trials per object for the main transfer rows, 5 for three baselines, 2 per curve point,
# 100 packed and 100 pile clutter scenes; the robustness rows (seed 1, pad friction) at 10.
# From scratch about 50 min on the 2-core machine of the tenth session (3x that on older ones).
RESULTS_FLAGS ?= --only library learning transfer robustness curves clutter --transfer-trials 10 \
	--fewer-trials centroid=5 per-example=5 "part (FPFH)=5" --curve-trials 2 \
	--clutter-scenes 100 --clutter-scenes-pile 100 --clutter-screenshot figures/clutter_packed.png
results: install
	$(BIN)/python docs/make_results.py $(RESULTS_FLAGS)

# docs/calibration.md: FallbackConfig.max_score calibrated on the training library's 81
# objects (4 values x 243 trials, about 10 min on 2 cores; records in out/calibration/).
calibration: install
	$(BIN)/python docs/calibrate_fallback.py

# docs/validation.md: the planner's rows on the validation objects (hard protocol, 2 trials
# per object; records in out/validation/ resumed): the shipped ranker, the rules, the paper,
# the ranker without parts and without geometric generators, the naive top-down grasp.
# `make validation-test` also runs them once on the test set (the novel set, 3 trials per
# object) into docs/results.md: after the choices are made, never to make them.
validation: install
	$(BIN)/python docs/make_validation.py
validation-test: install
	$(BIN)/python docs/make_validation.py --test

# Grasps of every generator executed on the train split, one Parquet row each
# (docs/formats.md#experience). Resumable: run it again to continue where it stopped (a
# folder made with other parameters is refused, not mixed). The shipped ranker was fitted
# to every folder in out/experience/: those made by earlier builds of the same command
# (library, train, train600, the *-point folders collected before the table became
# hydroelastic, and train600-s1, stopped at 1 535 of 2 400 snapshots before the planner
# dropped the table's noisy returns; their _manifest.json say how) cannot be resumed by
# this build, whose planner configuration hashes differently, and this target collects
# into folders of its own: the training library's objects (2 snapshots) and the 600
# generated objects (2 snapshots), 6 grasps a snapshot: about 14 000 rows, about 2 h on 2
# processes; and the 240 stands (1 snapshot, about 1 400 rows, 15 min), which this build
# made (out/experience/stand-s4), so that folder resumes.
EXPERIENCE_FLAGS ?= --candidates 6 --workers 2
TRAIN600 := out/objects/train600/objects.yaml
# The families the 600 objects and the generated validation split were drawn from (`chunk`
# came later and has its own set, so that those sets and their experience stay valid).
FIVE_FAMILIES := hull slab bar handled lidded
CHUNKS := out/objects/train-chunk/objects.yaml
STANDS := out/objects/train-stand/objects.yaml
out/experience/library_objects.yaml: | install
	mkdir -p out/experience
	$(BIN)/python docs/calibrate_fallback.py --objects-file-only $@
$(TRAIN600): | install
	$(BIN)/partgrasp make-objects --count 600 --seed 0 --split train \
		--families $(FIVE_FAMILIES) -o out/objects/train600
$(CHUNKS): | install
	$(BIN)/partgrasp make-objects --count 240 --seed 1 --split train --families chunk \
		-o out/objects/train-chunk
$(STANDS): | install
	$(BIN)/partgrasp make-objects --count 240 --seed 2 --split train --families stand \
		-o out/objects/train-stand
experience: out/experience/library_objects.yaml $(TRAIN600) $(CHUNKS) $(STANDS)
	$(BIN)/partgrasp collect-experience --objects out/experience/library_objects.yaml \
		--seed 1 -o out/experience/library-s1 --snapshots-per-object 2 $(EXPERIENCE_FLAGS) \
		--resume
	$(BIN)/partgrasp collect-experience --objects $(TRAIN600) --seed 2 \
		-o out/experience/train600-s2 --snapshots-per-object 2 $(EXPERIENCE_FLAGS) --resume
	$(BIN)/partgrasp collect-experience --objects $(STANDS) --seed 4 \
		-o out/experience/stand-s4 --snapshots-per-object 1 $(EXPERIENCE_FLAGS) --resume

# The chunk hulls seen by a noisy camera (depth noise up to 3 mm, dropout up to 10 %, drawn
# per object; 2 snapshots, 2 867 rows, 25 min), kept apart from out/experience/: a ranker
# fitted with them held 9 more of the noisy validation trials and 4 fewer of the clean ones
# (docs/results.md#depth-noise---depth-noise-0002---dropout-005), so `make ranker` does not
# fit them.
experience-noise: $(CHUNKS)
	$(BIN)/partgrasp collect-experience --objects $(CHUNKS) --seed 3 \
		-o out/experience-noise/chunk-s3-noise --snapshots-per-object 2 \
		--depth-noise-max 0.003 --dropout-max 0.1 $(EXPERIENCE_FLAGS) --resume

# The chunk hulls again with the object's friction drawn per snapshot in 0.3-1.0 (the rest
# of the experience has our objects' 0.8; 2 snapshots, 2 875 rows, 28 min), kept apart from
# out/experience/: a ranker fitted with them was better calibrated on the validation
# experience and lifted no more in the paired validation trials (4 won, 6 lost;
# docs/results.md#the-objects-friction), so `make ranker` does not fit them.
experience-friction: $(CHUNKS)
	$(BIN)/partgrasp collect-experience --objects $(CHUNKS) --seed 5 \
		-o out/experience-friction/chunk-friction-s5 --snapshots-per-object 2 \
		--object-friction 0.3 1.0 $(EXPERIENCE_FLAGS) --resume

# The same on the validation objects (never fitted to: where the model and its settings are
# chosen, and its calibration is shown): the generated validation split and the shared
# irregular objects, 1 snapshot each; about 10 min. (Folders an earlier build made there are
# refused, not mixed: move them aside to collect again.)
VALIDATION_OBJECTS := ../shared/validation/irregular/objects.yaml
experience-validation: install
	$(BIN)/partgrasp make-objects --count 60 --seed 0 --split validation \
		--families $(FIVE_FAMILIES) -o out/validation/objects
	$(BIN)/partgrasp collect-experience --objects out/validation/objects/objects.yaml \
		-o out/experience-validation/generated --snapshots-per-object 1 \
		$(EXPERIENCE_FLAGS) --resume
	$(BIN)/partgrasp collect-experience --objects $(VALIDATION_OBJECTS) \
		-o out/experience-validation/irregular --snapshots-per-object 1 \
		$(EXPERIENCE_FLAGS) --resume

# The shipped grasp-success model (GraspRanker.default()), fitted to every experience folder
# in out/experience/ and reported on those in out/experience-validation/.
DEFAULT_RANKER := partgrasp_drake/data/default_ranker.npz
ranker: install
	$(BIN)/partgrasp train-ranker $$(dirname $$(ls out/experience/*/_manifest.json)) \
		--validation $$(for m in out/experience-validation/*/_manifest.json; do \
			[ -f "$$m" ] && dirname "$$m"; done) \
		-o $(DEFAULT_RANKER) --seed 0

# docs/ranker.md and its figures (model choice, calibration, learning curve, success by
# generator and prototype) from out/experience/* and out/experience-validation/*.
ranker-report: install
	$(BIN)/python docs/make_ranker_report.py

bench: install
	$(BIN)/python benchmarks/distance_matrix.py --json out/bench/distance_matrix.json
	$(BIN)/python benchmarks/trial_cost.py --json out/bench/trial_cost.json
	$(BIN)/python benchmarks/planning_latency.py --json out/bench/planning_latency.json
	$(BIN)/python benchmarks/reachability.py --json out/bench/reachability.json

clean:
	rm -rf $(VENV) out build dist .pytest_cache
