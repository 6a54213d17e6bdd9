# Two commands on a fresh machine (Rust toolchain and Python ≥ 3.10 present):
#   make run   set up, build, and run the main job
#   make test  set up, build, and run every test (cargo + pytest)
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: setup build run test test-rust test-python test-slow browser bench validate clean

setup: $(STAMP)

$(STAMP): requirements-dev.txt
	python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -r requirements-dev.txt
	touch $(STAMP)

build: setup
	$(VENV)/bin/maturin develop --release -q

# The main job: laboratory condition 1 at a coarse Δx = 3 mm (with the resolution-independent
# drag, equal to the paper's at 1.5 mm), started from the 1D column profile, 4 s of flow
# (about 5 min here, on the presets' mdbc bed), then its report.
run: build
	$(VENV)/bin/flumesph run condition-1 --out runs/condition-1-quick --force --set numerics.dx=0.003 \
		--set bed.drag_form=resolution-independent \
		--set 'initial.velocity="column"' --set time.t_end=4.0 --set output.snapshot_interval=1.0
	$(VENV)/bin/flumesph report runs/condition-1-quick
	@echo "report: runs/condition-1-quick/report/index.html"

test: build test-rust test-python

test-rust:
	cargo test --release -p flumesph-core

test-python: build
	$(PY) -m pytest -q

# Long validation runs (opt-in); the report check needs Debian's chromium.
browser:
	command -v chromium >/dev/null || (apt-get update -qq && apt-get install -y -qq chromium)

test-slow: build browser
	$(PY) -m pytest -q -m slow

validate: build
	$(VENV)/bin/flumesph validate --quick

bench: build
	$(VENV)/bin/flumesph bench --case flume

clean:
	cargo clean
	rm -rf $(VENV) runs
