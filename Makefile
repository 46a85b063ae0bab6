# stirtank-orchestrator: one command per job. Everything is idempotent.
PYTHON ?= python3
PIP    ?= $(PYTHON) -m pip

.PHONY: all toolchain python solver test test-fast lint verify bench clean help demo

help:
	@echo "make test       install everything, build the solver, run all tests (CI does this)"
	@echo "make demo       mesh and run the demo stirred tank (coupled, ~8 min on 2 cores), then demo/report/report.html"
	@echo "make verify     run every verification scene and print its verdict"
	@echo "make toolchain  Debian packages + OpenFOAM v1912 headers (needs root or sudo)"
	@echo "make solver     build build/bin/stirtankDemFoam"
	@echo "make lint       ruff"

all: toolchain python solver

toolchain:
	bash scripts/toolchain.sh

python:
	$(PIP) install -q -e '.[test]'

solver: toolchain
	bash scripts/build_solver.sh

test: all
	$(PYTHON) -m pytest tests -q
	$(PYTHON) -m ruff check stirtank_orchestrator tests

test-fast: python
	$(PYTHON) -m pytest tests -q -m "not slow"

lint: python
	$(PYTHON) -m ruff check stirtank_orchestrator tests

verify: all
	stirtank verify --all

demo: all
	rm -rf demo && stirtank init --preset demo demo && stirtank run demo --np 2 && stirtank report demo --post

bench: all
	stirtank bench  # --quick: demo only, one repeat; --thesis-run DIR: a real run's scenes

clean:
	rm -rf build/bin build/lib openfoam_solver/*/Make/linux64* openfoam_solver/*/lnInclude
