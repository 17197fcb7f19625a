# Every target sets itself up: a fresh clone needs only python3 (>= 3.10) and make.
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: install demo test bench peers clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev,robot]'
	@# byte-compile once: with PYTHONDONTWRITEBYTECODE set, every start would compile the sources again
	$(BIN)/python -m compileall -q tampcli
	touch $(STAMP)

install: $(STAMP)

DEMO := examples/kitchen-symbolic
demo: $(STAMP)
	@mkdir -p runs
	$(BIN)/tamp check $(DEMO)/domain.pddl $(DEMO)/problem.pddl
	$(BIN)/tamp plan $(DEMO)/domain.pddl $(DEMO)/problem.pddl --planner lama-first --plan-file runs/kitchen.plan
	$(BIN)/tamp validate $(DEMO)/domain.pddl $(DEMO)/problem.pddl runs/kitchen.plan

test: $(STAMP)
	$(BIN)/python -m pytest -q

# Peers are benchmark-only: never runtime dependencies of tamp.
$(VENV)/.peers: $(STAMP)
	$(BIN)/python -m pip install --quiet pddl up-fast-downward pyperplan || true
	touch $(VENV)/.peers

peers: $(VENV)/.peers

# Each script prints its own figures and ratios against the peers measured in the same run.
BENCHES := bench_frontend bench_ground bench_search bench_htn bench_streams bench_geometry
bench: $(VENV)/.peers
	@for b in $(BENCHES); do echo "== $$b"; $(BIN)/python benchmarks/$$b.py || exit 1; done

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache
