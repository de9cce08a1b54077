# vdyn — quick start: `make demo`, then `make test`.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: install compile demo test lint clean docs bench fuzz

install: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev,plot]'
	touch $(STAMP)

# Byte-compile the sources: with PYTHONDONTWRITEBYTECODE set (as on this machine) an editable
# install would otherwise recompile every module on every run (~0.1 s per command).
compile: install
	@$(BIN)/python -m compileall -q src

demo: compile
	$(BIN)/vdyn validate vehicles/*.toml
	$(BIN)/vdyn traction vehicles/gillespie-rwd-sedan.toml
	$(BIN)/vdyn traction vehicles/bma4723-fwd-car.toml --format csv
	$(BIN)/vdyn brake-efficiency vehicles/gillespie-brake-example.toml --pressures 100:700:100psi --units us
	$(BIN)/vdyn understeer vehicles/bma4723-course-car.toml vehicles/saab-9-3.toml --radius 220 --speeds 0:150:25
	$(BIN)/vdyn handling-diagram vehicles/saab-9-3.toml --ay 0:1:0.1
	$(BIN)/vdyn combined-braking-envelope vehicles/rrl-lr314-saloon.toml --decels 0:0.5:0.05
	$(BIN)/vdyn tire vehicles/rrl-lr314-brush.toml --compare vehicles/rrl-lr314-burckhardt.toml --table summary
	$(BIN)/vdyn acceleration vehicles/bma4723-drivetrain-problem.toml --table gears
	$(BIN)/vdyn road-load vehicles/gillespie-heavy-truck.toml --speeds 0:70:10mph --speed 67mph --units us
	$(BIN)/vdyn stopping vehicles/rrl-lr314-saloon.toml --decel 0.25 --speeds 20:120:20
	$(BIN)/vdyn ride vehicles/vdyn-ride-example.toml vehicles/bma4723-mustang-ride.toml
	$(BIN)/vdyn anti-squat vehicles/vdyn-ride-example.toml --ax 0.5g
	$(BIN)/vdyn new --template sedan | $(BIN)/vdyn steering-torque - --steer -30:30:10 --ay 0.3
	$(BIN)/vdyn rollover vehicles/gillespie-rwd-sedan.toml --speed 60mph --radius 300ft --cross-slope 3deg --speeds 0:160:20
	$(BIN)/vdyn transient vehicles/tme102-problem3.toml vehicles/saab-9-3.toml --speeds 20:200:30

lint: install
	$(BIN)/ruff check src tests
	$(BIN)/ruff format --check src tests
	$(BIN)/mypy

test: compile lint
	env -u PYTHONDONTWRITEBYTECODE $(BIN)/python -m pytest

# All 10 016 generated hostile inputs (make test runs 30 % of them).
fuzz: compile
	VDYN_FUZZ_SCALE=1 $(BIN)/python -m pytest tests/test_fuzz.py

# Timings against `python -c "import numpy"` in the same run (not part of the tests).
bench: compile
	$(BIN)/python tests/benchmark.py

clean:
	rm -rf $(VENV) build src/*.egg-info .pytest_cache .hypothesis

docs: install
	$(BIN)/python -m vdyn.spec.reference README.md
