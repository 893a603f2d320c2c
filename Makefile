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

# The real FlightGear, headless (fgfs, Xvfb, dbus-run-session, xwd: installed from Debian's
# packages where missing, about 3 GB with its data); it remakes the README's screenshot
# docs/flightgear.png. SESSIONS=10 flies ten 10-minute hand flights one after another (one by
# default), INS_SIM_FLIGHTGEAR_BEFORE=1 as before the pause and the shader hint; PYTEST_ARGS="-k
# survive" runs only those.
SESSIONS ?= 1
FG_TOOLS := flightgear xvfb dbus x11-apps
test-flightgear: $(STAMP)
	@if ! { command -v fgfs || test -x /usr/games/fgfs; } >/dev/null 2>&1 \
	  || ! command -v Xvfb >/dev/null || ! command -v xwd >/dev/null \
	  || ! command -v dbus-run-session >/dev/null; then \
	  sudo=""; if [ "$$(id -u)" -ne 0 ]; then sudo="sudo"; fi; \
	  $$sudo apt-get update -qq && $$sudo apt-get install -y -qq $(FG_TOOLS) >/dev/null; fi
	INS_SIM_FLIGHTGEAR=1 INS_SIM_FLIGHTGEAR_SESSIONS=$(SESSIONS) INS_SIM_SCREENSHOT=docs/flightgear.png \
	  $(BIN)/python -m pytest -q -rs -s tests/test_flightgear.py $(PYTEST_ARGS)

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
