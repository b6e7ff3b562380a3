# The README's two commands: `make demo` (set up, solve, train, compare) and `make test`.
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

.PHONY: setup demo test test-all docs docs-check experiment pages bench clean clean-jit
setup: $(STAMP)

# the main job, short: solve the trap layout's TTR, train PPO with the TTR and the distance reward, compare
demo: $(STAMP)
	mkdir -p out
	$(VENV)/bin/ttr plot examples/car_trap_ttr.yaml -o out/car_trap_ttr_slices.png --slices=-0.785,0,1.571,2.356
	$(VENV)/bin/ttr experiment examples/experiments/demo.yaml --plot

# TTR_NO_SKIPS=1: a skipped test fails the run (tests/conftest.py), so a missing extra cannot pass untested
test: $(STAMP)
	TTR_NO_SKIPS=1 $(PY) -m pytest -m "not slow and not browser" -n 2 --durations=10
	$(VENV)/bin/lint-imports
	NO_MKDOCS_2_WARNING=1 $(VENV)/bin/mkdocs build --strict

# the documentation site, offline, strict (warnings are errors): out/site/index.html
docs: $(STAMP)
	NO_MKDOCS_2_WARNING=1 $(VENV)/bin/mkdocs build --strict

test-all: $(STAMP)
	TTR_NO_SKIPS=1 $(PY) -m pytest -m "not browser" -n 2
	$(VENV)/bin/lint-imports
	$(MAKE) docs-check

# the docs site in headless Chromium, offline: math, images, links, search (tests/docs/test_site_in_browser.py);
# needs Debian's chromium and chromium-driver (.ci/run installs them)
docs-check: $(STAMP)
	@command -v chromium >/dev/null && command -v chromedriver >/dev/null || \
		{ echo "make docs-check needs Debian's chromium and chromium-driver: apt-get install -y chromium chromium-driver"; exit 1; }
	NO_MKDOCS_2_WARNING=1 $(VENV)/bin/mkdocs build --strict
	TTR_SITE_DIR=out/site TTR_NO_SKIPS=1 $(PY) -m pytest -m browser -p no:xdist tests/docs

# the paper's experiments (hours; resumable: run it again to continue)
experiment: $(STAMP)
	$(VENV)/bin/ttr experiment examples/experiments/paper.yaml --plot

# after new runs are stored and their experiment re-plotted (`ttr experiment plot CONFIG`): the tables and figures
# drawn from several experiments (which reward when, the barrier figure), then every page's generated blocks
pages: $(STAMP)
	$(PY) -m ttr_experiments.recommendation
	$(PY) -m ttr_experiments.barrier_figure
	$(PY) -m ttr_experiments.pages

bench: $(STAMP)
	$(PY) benchmarks/solvers.py --scaling --quad
	$(PY) benchmarks/wrapper_overhead.py
	$(PY) benchmarks/envs.py
	$(PY) benchmarks/batched_env.py --load 2
	$(PY) benchmarks/lookup_floor.py --load 2
	$(PY) benchmarks/plot_statistics.py
	$(PY) benchmarks/ball_controls.py --load 2

clean:
	rm -rf $(VENV) out

# numba's on-disk kernels of this checkout: a kernel that inlines code from another module
# (interpolate.py from multilinear.py) is not recompiled when only that module changes
clean-jit:
	find ttr_core ttr_plugins ttr_adapters ttr_experiments \( -name '*.nbi' -o -name '*.nbc' \) -delete
