# The two commands: `make book` builds the site, `make test` runs the tests.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: book test lab bench clean

$(STAMP): requirements.txt pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r requirements.txt
	touch $(STAMP)

## book: build the static HTML site into _build/html, executing every notebook
book: $(STAMP)
	$(BIN)/jupyter-book build . --builder html -W --keep-going

## test: unit tests (with the browser test of the built site), then every
## notebook of book/ under nbval; builds the site first if it is missing
test: $(STAMP)
	test -f _build/html/index.html || $(MAKE) book
	$(BIN)/python -m pytest tests
	$(BIN)/python -m pytest --nbval-lax -p no:cacheprovider book

## lab: open the notebooks interactively in JupyterLab
lab: $(STAMP)
	$(BIN)/python -m pip install --quiet jupyterlab
	$(BIN)/jupyter lab book

## bench: run the benchmarks (prints ratios against python-control)
bench: $(STAMP)
	$(BIN)/python benchmarks/bench_freqresp.py
	$(BIN)/python benchmarks/bench_stewart_sweep.py

clean:
	rm -rf _build
