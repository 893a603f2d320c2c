# Every target creates .venv and installs the project into it when missing.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
WARM := $(VENV)/.warm

.PHONY: demo test test-flightgear lint bench studies clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -e '.[test]'
	touch $(STAMP)

# numba's cache filled ahead of time, once per install (a later change recompiles on demand)
$(WARM): $(STAMP)
	$(BIN)/python -m ins_sim warmup
	touch $(WARM)

demo: $(WARM)
	$(BIN)/python -m ins_sim fly scenarios/takeoff.yaml
	$(BIN)/python -m ins_sim navigate runs/takeoff --gravity jsbsim
	$(BIN)/python -m ins_sim export runs/takeoff --kml runs/takeoff/takeoff.kml --gpx runs/takeoff/takeoff.gpx
	cp runs/takeoff/report.png docs/report-takeoff.png

test: $(STAMP)
	$(BIN)/python -m pytest -n 2 --dist loadgroup -q

# The real FlightGear, headless (needs fgfs, Xvfb, dbus-run-session, xwd); it remakes the
# README's screenshot docs/flightgear.png.
test-flightgear: $(STAMP)
	INS_SIM_FLIGHTGEAR=1 INS_SIM_SCREENSHOT=docs/flightgear.png $(BIN)/python -m pytest -q -rs -s tests/test_flightgear.py

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

bench: $(STAMP)
	$(BIN)/python benchmarks/run_all.py

studies: $(STAMP)
	$(BIN)/python -m ins_sim fly scenarios/cruise-1h.yaml --quiet
	for name in alignment latitude vertical; do $(BIN)/python -m ins_sim study $$name || exit 1; done
	$(BIN)/python -m ins_sim study attitude runs/cruise-1h
	$(BIN)/python -m ins_sim study position runs/cruise-1h
	$(BIN)/python -m ins_sim study budget runs/cruise-1h --preset tactical
	$(BIN)/python -m ins_sim navigate runs/cruise-1h --gravity jsbsim
	cp runs/cruise-1h/report.png docs/report-cruise-1h.png
	$(BIN)/python -m ins_sim corrupt runs/cruise-1h --preset tactical --seed 4 --name tactical15 \
	  --gyro-scale-factor-ppm 0,0,0 --gyro-misalignment-rad 0,0,0,0,0,0,0,0,0 \
	  --accel-scale-factor-ppm 0,0,0 --accel-misalignment-rad 0,0,0,0,0,0,0,0,0
	$(BIN)/python -m ins_sim study outage runs/cruise-1h --imu imu-tactical15.txt

clean:
	rm -rf $(VENV) runs build *.egg-info
