# Every target sets itself up: a fresh clone needs only python3 (>= 3.10) and make.
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: install demo test bench peers clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

install: $(STAMP)

demo: $(STAMP)
	$(BIN)/tamp check examples/kitchen-symbolic/domain.pddl examples/kitchen-symbolic/problem.pddl
	$(BIN)/tamp ground examples/kitchen-symbolic/domain.pddl examples/kitchen-symbolic/problem.pddl

test: $(STAMP)
	$(BIN)/python -m pytest -q

# Peers are benchmark-only: never runtime dependencies of tamp.
$(VENV)/.peers: $(STAMP)
	$(BIN)/python -m pip install --quiet pddl up-fast-downward pyperplan || true
	touch $(VENV)/.peers

peers: $(VENV)/.peers

bench: $(VENV)/.peers
	$(BIN)/python benchmarks/bench_frontend.py

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache
