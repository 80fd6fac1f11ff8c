# tirelab: every target does its own set-up on a fresh machine (Python 3.11,
# Rust toolchain). The stamp rebuilds the Rust extension only when a source
# changed; Python sources are installed editable.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.tirelab-installed
SOURCES := $(shell find crates -name '*.rs' -o -name Cargo.toml) Cargo.toml Cargo.lock pyproject.toml

.PHONY: demo test bench clean fmu

$(PY):
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip

$(STAMP): $(PY) $(SOURCES)
	$(PY) -m pip install --quiet "maturin>=1.5,<2"
	PIP_QUIET=1 VIRTUAL_ENV=$(abspath $(VENV)) PATH=$(abspath $(VENV))/bin:$$PATH $(VENV)/bin/maturin develop --release --quiet --extras test
	$(MAKE) --no-print-directory fmu
	touch $(STAMP)

# The FMU's native library (crates/tirelab-fmu), where `tirelab fmu export` takes it from
# (cargo's target folder asked of cargo: CARGO_TARGET_DIR may move it).
FMU_LIB := python/tirelab/data/fmu/tirelab_tire.so
fmu:
	cargo build --release --quiet -p tirelab-fmu
	mkdir -p $(dir $(FMU_LIB))
	cp "$$(cargo metadata --format-version 1 --no-deps | $(PYTHON) -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')/release/libtirelab_fmu.so" $(FMU_LIB)

demo: $(STAMP)
	$(VENV)/bin/tirelab demo --out demo-out

test: $(STAMP)
	cargo test --quiet -p tirelab-core -p tirelab-fmu
	$(PY) -m pytest -q

bench: $(STAMP)
	$(PY) benchmarks/thermal_bench.py
	cd benchmarks && ../$(PY) mechanics_bench.py
	$(PY) benchmarks/ride_bench.py
	$(PY) benchmarks/study_bench.py 40
	$(PY) benchmarks/fmu_bench.py
	$(PY) benchmarks/characterization_bench.py

clean:
	rm -rf $(VENV) target demo-out
