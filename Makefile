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

# The main job: laboratory condition 1 as it comes (the validated numerics at the paper's
# Δx = 1.5 mm, from the column profile, statistics over T-2.5T = 3.8-9.6 s), then its report.
run: build
	$(VENV)/bin/flumesph run condition-1 --out runs/condition-1 --force
	$(VENV)/bin/flumesph report runs/condition-1
	@echo "report: runs/condition-1/report/index.html"

test: build test-rust test-python

test-rust:
	cargo test --release -p flumesph-core

test-python: build
	$(PY) -m pytest -q -n auto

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
