# The README's two commands: `make demo` (set up, solve, plot) and `make test`.
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

$(STAMP): pyproject.toml
	python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	# the pinned torch is a local CPU build here; an unpinned torch pulls a multi-GB CUDA build
	$(PY) -m pip install -q torch==2.13.0
	$(PY) -m pip install -q -e ".[all]"
	touch $(STAMP)

.PHONY: setup demo test bench clean
setup: $(STAMP)

demo: $(STAMP)
	mkdir -p out
	$(VENV)/bin/ttr solve examples/dubins.yaml
	$(VENV)/bin/ttr plot examples/dubins.yaml -o out/dubins_slices.png

test: $(STAMP)
	$(PY) -m pytest -m "not slow"

bench: $(STAMP)
	$(PY) benchmarks/solvers.py --scaling --quad
	$(PY) benchmarks/wrapper_overhead.py
	$(PY) benchmarks/envs.py

clean:
	rm -rf $(VENV) out
