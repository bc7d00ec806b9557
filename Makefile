# Set-up is part of every target: a fresh machine needs only `make run` or `make test`.
PYTHON ?= python3.11
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: run test test-slow test-slurm test-ui ui bench compare-features reproduce report server setup clean-cache

run: $(STAMP)
	$(BIN)/tba stage=evaluate scale=quick

# Two pytest workers of one thread each: every test is one process's work, so two of them use
# both cores, and one thread each keeps torch's thread pools from fighting over them; tests are
# grouped (tests/conftest.py) so the tiny pipeline is built on one worker only (default suite on
# a 2-core AMD EPYC: 127 s this way, at 25d3a28; WORKERS=0: one process)
WORKERS ?= 2
PYTEST  := OMP_NUM_THREADS=1 $(BIN)/python -m pytest $(if $(filter-out 0,$(WORKERS)),-n $(WORKERS) --dist loadgroup)

test: $(STAMP)
	$(PYTEST) --durations=15

test-slow: $(STAMP)
	$(PYTEST) -m slow

# sweeps through a real one-node SLURM cluster on this machine (root; installs Debian's SLURM if missing)
test-slurm: $(STAMP)
	@command -v slurmctld >/dev/null || PATH="$$PATH:/usr/sbin" command -v slurmctld >/dev/null || \
	  { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge; }
	$(BIN)/python -m pytest -m slurm

# MLflow's UI in a real browser (root; installs Debian's chromium and playwright's Python client if missing)
test-ui: $(STAMP)
	@command -v chromium >/dev/null || \
	  { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends chromium; }
	@$(BIN)/python -c "import playwright" 2>/dev/null || $(BIN)/pip install -q playwright
	$(BIN)/python -m pytest -m ui

# the simulation's frames/s; then one quick-scale seed reproduced before issue 47's cuts and now,
# and on 1 against 2 workers (three cold reproductions: 25 minutes on 2 cores)
bench: $(STAMP)
	$(BIN)/python -m tba.bench.babble
	$(BIN)/python -m tba.bench.reproduce --before ebb48d2

# DNN vs SOM and HF vs Adam at paper scale (about 15 minutes)
compare-features: $(STAMP)
	$(BIN)/python -m tba.bench.features

# every paper experiment at paper scale for seeds 0, 1, 2, then reports/paper/ (105 CPU-minutes a seed,
# so about 2h40m cold on a 2-core AMD EPYC, at f147c90; 1h35m before the best recipe's jobs, at 55bbf5c)
reproduce: $(STAMP)
	$(BIN)/python -m tba.reproduce --seeds 0,1,2 --name paper

# the report of what the store holds (reports/generated/ unless REPORT=NAME)
report: $(STAMP)
	$(BIN)/tba stage=report report.name=$(or $(REPORT),generated)

# MLflow's UI on the store, its address printed: experiment tba's runs table (tba/ui.py)
ui: $(STAMP)
	$(BIN)/python -m tba.ui

# an MLflow tracking server on 127.0.0.1:5000 for sweeps to log to (README, "A SLURM cluster")
server: $(STAMP)
	$(BIN)/python -m tba.server --root $(or $(ROOT),mlflow-server) --port $(or $(PORT),5000)

setup: $(STAMP)

# torch first, pinned to the CPU build on this disk: an unpinned torch pulls a CUDA build
$(STAMP): pyproject.toml
	@command -v $(PYTHON) >/dev/null || { echo "needs $(PYTHON) on PATH (or make PYTHON=...)"; exit 1; }
	@ldconfig -p | grep -q libEGL.so.1 || { echo "MuJoCo renders offscreen through EGL (Mesa):"; \
	  echo "  apt-get install -y libegl1 libgl1-mesa-dri"; exit 1; }
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet torch==2.13.0
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

clean-cache:
	rm -rf cache runs outputs multirun
