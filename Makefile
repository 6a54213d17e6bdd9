# Two commands on a fresh machine (Rust toolchain and Python ≥ 3.10 present):
#   make run   set up, build, and run the main job
#   make test  set up, build, and run every test (cargo + pytest)
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: setup build run test test-rust test-python test-slow bench clean

setup: $(STAMP)

$(STAMP): requirements-dev.txt
	python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -r requirements-dev.txt
	touch $(STAMP)

build: setup
	$(VENV)/bin/maturin develop --release -q

# The main job, for now: a short run of the paper's smooth-bed channel and its outputs.
run: build
	$(VENV)/bin/flumesph run flume --out runs/flume --force --set time.t_end=0.1 --set output.snapshot_interval=0.02
	@echo "outputs: runs/flume (summary.json, timeseries.csv, snapshots/particles.pvd for ParaView)"

test: build test-rust test-python

test-rust:
	cargo test --release -p flumesph-core

test-python: build
	$(PY) -m pytest -q

# Long validation runs (opt-in).
test-slow: build
	$(PY) -m pytest -q -m slow

bench: build
	$(VENV)/bin/flumesph bench --case flume

clean:
	cargo clean
	rm -rf $(VENV) runs
