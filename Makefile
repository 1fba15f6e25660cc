# make demo: create .venv, install, run the headline scenario (plot + CSV in out/)
# make test: create .venv if missing, install (with the ray extra: its tests are in the default suite), run the
#            default test suite (no slow tests)
PYTHON ?= python3
VENV ?= .venv
TORCH ?= torch==2.13.0
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: demo test bench install clean

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet $(TORCH)
	$(PY) -m pip install --quiet -e ".[train,dev,ray]"
	touch $(STAMP)

install: $(STAMP)

demo: $(STAMP)
	mkdir -p out
	$(VENV)/bin/artic simulate brake-bend --set brake_on=tractor --csv out/brake-bend.csv --summary out/brake-bend.json --plot out/brake-bend.png
	@echo "wrote out/brake-bend.csv, out/brake-bend.json and out/brake-bend.png"

test: $(STAMP)
	$(PY) -m pytest -q

bench: $(STAMP)
	$(PY) benchmarks/step_throughput.py --markdown

clean:
	rm -rf $(VENV) out
