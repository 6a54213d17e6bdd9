# Two commands on a fresh machine (Rust toolchain and Python ≥ 3.10 present):
#   make run   set up, build, and run the main job
#   make test  set up, build, and run every test (cargo + pytest)
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: setup build run test test-rust test-python test-slow browser bench validate wheel wheel-check clean

setup: $(STAMP)

$(STAMP): requirements-dev.txt
	python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -r requirements-dev.txt
	touch $(STAMP)

# The extension is one abi3 module (_core.abi3.so); an older per-version build beside it
# would be imported first, so it goes.
build: setup
	rm -f python/flumesph/_core.cpython-*.so
	$(VENV)/bin/maturin develop --release -q

# The main job: laboratory condition 1 as it comes (the validated numerics at the paper's
# Δx = 1.5 mm, from the column profile), ended as soon as its U is known: the window opens when
# U is steady and the run stops when U and the depth have a 95 % uncertainty within 0.5 %
# (docs/validation.md, "Stop when converged"); then its report.
run: build
	$(VENV)/bin/flumesph run condition-1 --out runs/condition-1 --force --set time.stop=converged --set statistics.start=steady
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

# One abi3 wheel (CPython >= 3.11) for the x86-64 baseline: the pair loops pick their
# instruction set at run time, so the same wheel runs on any x86-64 CPU.
wheel: setup
	$(VENV)/bin/maturin build --release -q -o dist

# The wheel installed into a fresh venv outside the checkout, and the test suite run
# against the installed package (not the sources).
WHEEL_VENV := /tmp/flumesph-wheel-check
wheel-check: wheel
	rm -rf $(WHEEL_VENV)
	python3 -m venv $(WHEEL_VENV)
	$(WHEEL_VENV)/bin/python -m pip install -q --upgrade pip
	$(WHEEL_VENV)/bin/python -m pip install -q "$$(ls -t dist/flumesph-*-abi3-*.whl | head -1)" pytest pytest-xdist hypothesis
	cd $(WHEEL_VENV) && bin/python -c "import flumesph, flumesph._core as c; assert '$(WHEEL_VENV)' in flumesph.__file__, flumesph.__file__; print('installed', flumesph.__file__, c.CPU_PAIR_LOOPS)"
	cd $(WHEEL_VENV) && bin/python -m pytest -q -n auto -p no:cacheprovider -c $(CURDIR)/pyproject.toml --rootdir=$(CURDIR) $(CURDIR)/tests

clean:
	cargo clean
	rm -rf $(VENV) runs
