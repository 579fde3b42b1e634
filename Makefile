# SoRTS-ROS: one-command set-up, build, test and demo.
#   make demo    set up, build, run the main job with defaults
#   make test    set up, build, run every suite (gtest, pytest, rostest)
#   make build   set up and build only
#   make data    generate the default traffic data set (data/generated)
#   make artefacts  rebuild config/reference_paths.csv and config/cost_map.bin (1000 scenes)
#   make experiments  the paper's self-play table (hours; out/experiments/report.md)
SHELL := /bin/bash
.DEFAULT_GOAL := build
ROOT := $(CURDIR)

# Build with Debian's python3 first on PATH (ROS Python lives there); run with
# the venv first, which is that same python3 plus torch and friends.
BUILD_ENV := PATH=/usr/bin:/bin:$$PATH
RUN_ENV := source $(ROOT)/install/setup.bash && export PATH=$(ROOT)/.venv/bin:$$PATH
COLCON_ARGS := --base-paths . --merge-install --event-handlers console_cohesion- summary- \
	--cmake-args -DCMAKE_BUILD_TYPE=Release -DCATKIN_ENABLE_TESTING=ON

.PHONY: setup build test test-gtest test-pytest test-rostest demo data artefacts experiments clean

setup:
	@tools/setup.sh

build: setup
	@mkdir -p log && echo "[build] colcon build (log: log/colcon-build.txt)"
	@$(BUILD_ENV) colcon --log-base log build $(COLCON_ARGS) > log/colcon-build.txt 2>&1 \
		|| { cat log/colcon-build.txt; echo "[build] colcon build failed"; exit 1; }
	@tools/install_cli.sh
	@echo "[build] ok: install/ (source install/setup.bash), .venv/bin/sorts"

test: build
	@$(RUN_ENV) && tools/run_tests.sh all

test-gtest test-pytest test-rostest: build
	@$(RUN_ENV) && tools/run_tests.sh $(@:test-%=%)

demo: build
	@$(RUN_ENV) && sorts demo --out out/demo

# The paper's self-play table: 100 episodes for each of 2, 3, 4 aircraft and
# each planner, two jobs at once (one ROS master each), then the report.
experiments: build
	@$(RUN_ENV) && sorts experiments run --out out/experiments --episodes 100 --agents 2 3 4 \
		--planners sorts baseline --workers 2 \
		&& sorts report out/experiments/merged --out out/experiments/report.md

# Generated TrajAir-format traffic (see README, "Traffic generator").
# The default data set (deterministic; ~20 s, ~100 MB, not in git; 2000 scenes so
# that the intent model sees enough different pilots) ...
data: build
	@$(RUN_ENV) && sorts data generate --out data/generated --scenes 2000 --seed 1 --overwrite --quiet

# The committed artefacts, reference paths and cost map, from the first 1000
# scenes of the same seed (a scene does not depend on how many are generated).
artefacts: build
	@$(RUN_ENV) && sorts data generate --out data/artefacts --scenes 1000 --seed 1 --overwrite --quiet \
		&& sorts refpaths build --tracks data/artefacts --out config/reference_paths.csv \
		&& sorts costmap build --tracks data/artefacts --out config/cost_map.bin

clean:
	rm -rf build install log out
