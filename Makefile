# The two commands: `make book` builds the site, `make test` runs the tests.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: book test lab bench timings clean

$(STAMP): requirements.txt pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r requirements.txt
	touch $(STAMP)

## book: build the static HTML site into _build/html, executing every notebook
book: $(STAMP)
	$(BIN)/jupyter-book build . --builder html -W --keep-going

## test: unit tests and doctests of src/ (with the browser test of the built
## site and the notebooks run by papermill), then every
## notebook of book/ under nbval; builds the site first if it is missing
test: $(STAMP)
	test -f _build/html/index.html || $(MAKE) book
	$(BIN)/python -m pytest -p no:cacheprovider
	$(BIN)/python -m pytest --nbval-lax -p no:cacheprovider book

## lab: open the notebooks interactively in JupyterLab, with jupyterlab-myst
## (MyST directives, {numref}, {eval}); as root (CI, these machines) it adds
## --allow-root. LAB_ARGS passes more options, e.g. LAB_ARGS=--no-browser.
ROOT_FLAG := $(if $(filter 0,$(shell id -u)),--allow-root)
lab: $(STAMP)
	$(BIN)/python -m pip install --quiet "jupyterlab>=4" "jupyterlab-myst>=2"
	$(BIN)/jupyter lab book $(ROOT_FLAG) $(LAB_ARGS)

## bench: run the benchmarks (prints ratios against python-control)
bench: $(STAMP)
	$(BIN)/python benchmarks/bench_freqresp.py
	$(BIN)/python benchmarks/bench_identify.py
	$(BIN)/python benchmarks/bench_stewart_sweep.py

## timings: build and test times, per notebook (tools/timings.py)
timings: $(STAMP)
	$(BIN)/python tools/timings.py

clean:
	rm -rf _build
