# The two commands a newcomer runs: `make demo` and `make test`. Both set up first.
PY := .venv/bin/python -P
DEMO_DIR ?= demo_output

.PHONY: setup demo test clean

setup:
	@bash scripts/setup.sh

demo: setup
	$(PY) -m urban_ground sample --type street --seed 1 --output-dir $(DEMO_DIR)

test: setup
	QT_QPA_PLATFORM=offscreen .venv/bin/pytest

clean:
	rm -rf .qgis-profile build $(DEMO_DIR) .pytest_cache
