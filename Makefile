# wbr-dyn: every target creates .venv and installs the project when needed.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-stamp
# Where `make results` writes (logs, figures and replays stay here; the summaries
# are copied into docs/results/).
RESULTS := results/docs
SHIPPED := baseline admittance skyhook lqr-suspension hybrid-suspension wiener-target wiener-hold
# The reproduction's runs the serial legs are checked against the parallelogram on.
CHAIN_LOGS = $(foreach t,slope rugged sine,$(foreach c,baseline admittance,$(RESULTS)/reproduce/logs/$(t)__$(c).npz))
# Terrain the target stabilizer was not designed on (its held-out families).
HOLDOUT := $(sort $(wildcard studies/target_holdout/*.toml))
# The sensors of DIABLO's Webots model, which the paper most likely ran: noise-free.
NOISE_FREE := --config configs/noise_free_sensors.toml
# Upkie's published model (the upkie_description test dependency), beside DIABLO.
UPKIE = "$$($(BIN)/python -c 'import upkie_description; print(upkie_description.URDF_PATH)')"

.PHONY: install install-browser test test-slow reproduce results studies docs docs-check bench mutate lint format clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[dev]"
	touch $(STAMP)

install: $(STAMP)

# Debian's Chromium for the browser tests of the replay (needs root and apt).
install-browser:
	command -v chromium >/dev/null || (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium)

# The suite on every core (pytest-xdist; idle workers take queued tests from busy ones).
test: $(STAMP)
	$(BIN)/python -m pytest -n auto --dist worksteal

test-slow: $(STAMP)
	$(BIN)/python -m pytest -n auto --dist worksteal -m slow

reproduce: $(STAMP)
	$(BIN)/wbr reproduce --out results

# Every command whose summaries the docs show, then the copy into docs/results/.
results: $(STAMP)
	$(BIN)/wbr validate --out $(RESULTS)/validation.json
	$(BIN)/wbr limits --out $(RESULTS)/limits.json
	$(BIN)/wbr limits --urdf $(UPKIE) --out $(RESULTS)/upkie/limits.json
	$(BIN)/wbr reproduce --research --out $(RESULTS)/reproduce
	$(BIN)/wbr reproduce --research --simulator mujoco --out $(RESULTS)/mujoco/reproduce
	$(BIN)/wbr engines --out $(RESULTS)/engines
	for terrain in slope rugged sine; do \
		$(BIN)/wbr run --terrain $$terrain --simulator mujoco --out $(RESULTS)/estimate/$$terrain.npz || exit 1; \
		$(BIN)/wbr estimate $(RESULTS)/estimate/$$terrain.npz --out $(RESULTS)/estimate/$${terrain}_1khz.json || exit 1; \
		$(BIN)/wbr estimate $(RESULTS)/estimate/$$terrain.npz --stride 20 --out $(RESULTS)/estimate/$${terrain}_50hz.json || exit 1; \
	done
	$(BIN)/wbr closed-chain $(CHAIN_LOGS) --out $(RESULTS)/closed_chain.json
	$(BIN)/wbr research hold-bound $(foreach t,slope rugged sine,$(RESULTS)/reproduce/logs/$(t)__baseline.npz) --out $(RESULTS)/hold_bound.csv
	$(BIN)/wbr transmissibility --out $(RESULTS)/transmissibility
	for controller in $(SHIPPED); do \
		$(BIN)/wbr faults --controller $$controller --out $(RESULTS)/faults/$$controller || exit 1; \
	done
	$(BIN)/wbr tune-k --out $(RESULTS)/k_gains.toml --report $(RESULTS)/k_tuning
	$(BIN)/wbr tune-k --leg-weight --out $(RESULTS)/k_gains_leg_weight.toml --report $(RESULTS)/k_tuning_leg_weight
	$(BIN)/wbr validate --urdf urdf/diablo_webots.urdf --out $(RESULTS)/diablo_webots/validation.json
	$(BIN)/wbr reproduce --research --urdf urdf/diablo_webots.urdf --out $(RESULTS)/diablo_webots/reproduce
	$(BIN)/wbr validate --urdf $(UPKIE) --out $(RESULTS)/upkie/validation.json
	$(BIN)/wbr reproduce --research --urdf $(UPKIE) --out $(RESULTS)/upkie/reproduce
	$(BIN)/wbr tune-k --urdf $(UPKIE) --out $(RESULTS)/upkie/k_gains.toml --report $(RESULTS)/upkie/k_tuning
	$(BIN)/wbr tune-k --urdf $(UPKIE) --leg-weight --out $(RESULTS)/upkie/k_gains_leg_weight.toml --report $(RESULTS)/upkie/k_tuning_leg_weight
	$(BIN)/wbr study studies/smoke.toml --out $(RESULTS)/studies/smoke
	$(BIN)/wbr study studies/hybrid_gains.toml --out $(RESULTS)/studies/hybrid_gains
	$(BIN)/wbr compare $(foreach t,$(HOLDOUT),--terrain $(t)) --controllers wiener-target,wiener-hold --out $(RESULTS)/target_holdout
	$(BIN)/wbr reproduce --research --no-sweep --controllers baseline,admittance,wiener-target,wiener-hold $(NOISE_FREE) --out $(RESULTS)/noise_free_sensors/reproduce
	$(BIN)/wbr compare $(foreach t,$(HOLDOUT),--terrain $(t)) --controllers wiener-target,wiener-hold $(NOISE_FREE) --out $(RESULTS)/noise_free_holdout
	$(BIN)/wbr study studies/hold_time.toml --out $(RESULTS)/studies/hold_time
	$(BIN)/wbr study studies/hold_time_ideal_imu.toml --out $(RESULTS)/studies/hold_time_ideal_imu
	$(BIN)/wbr study studies/hold_calibration.toml --out $(RESULTS)/studies/hold_calibration
	$(BIN)/wbr study studies/robustness_logs.toml --out $(RESULTS)/studies/robustness_logs
	$(BIN)/wbr research harm-front $(RESULTS)/studies/robustness_logs --out $(RESULTS)/harm_front
	$(BIN)/wbr research harm-bound $(RESULTS)/studies/robustness_logs --out $(RESULTS)/harm_bound
	$(BIN)/python -m analysis.docs collect $(RESULTS)

# The long studies (each resumes where it stopped), then the
# copy of their summaries into docs/results/ with the rest.
LONG_STUDIES := admittance_best admittance_best_world robustness robustness_load guard_impact robustness_target robustness_hybrid robustness_hybrid_stiff mobility mobility_mujoco mobility_upkie
# The mobility studies' maps against the obstacle limits.
MOBILITY := mobility mobility_mujoco mobility_upkie
studies: $(STAMP)
	for study in $(LONG_STUDIES); do \
		$(BIN)/wbr study studies/$$study.toml --out $(RESULTS)/studies/$$study || exit 1; \
	done
	for study in $(MOBILITY); do \
		$(BIN)/wbr mobility $(RESULTS)/studies/$$study --out $(RESULTS)/mobility/$$study || exit 1; \
	done
	$(BIN)/python -m analysis.docs collect $(RESULTS)

# The generated tables of README.md and docs/ from docs/results/ and benchmarks/results.json.
docs: $(STAMP)
	$(BIN)/python -m analysis.docs build

docs-check: $(STAMP)
	$(BIN)/python -m analysis.docs check

bench: $(STAMP)
	$(BIN)/python -m benchmarks --out benchmarks/results.json

# Mutation testing (not in CI): MODULES='wbr_dyn.estimation.*' to run some only.
mutate: $(STAMP)
	$(BIN)/python -m benchmarks.mutation $(MODULES)

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy

format: $(STAMP)
	$(BIN)/ruff format .
	$(BIN)/ruff check --fix .

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache build dist *.egg-info
