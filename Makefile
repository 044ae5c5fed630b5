# ltl_locomotion — everything a newcomer needs is behind these targets:
#   make run    set up on first use, then run the default closed-loop demo (headless) and report it
#   make test   set up on first use, then lint (make lint) and run the test suite
#   make lint   ruff over the tree and the import-linter layer contracts (pyproject.toml)
#   make setup  create .venv, install the pinned wheels, build msg_defs/, install this package
# Each setup step leaves a stamp in .venv/.stamps only when it succeeded, so a second `make setup`
# with nothing changed does no work, and an interrupted one resumes at the step that failed.

SHELL := /bin/bash
PYTHON ?= python3
VENV := $(CURDIR)/.venv
PY := $(VENV)/bin/python
STAMPS := $(VENV)/.stamps
LOGS := $(CURDIR)/build/logs
STEP := $(CURDIR)/tools/setup_step.sh
MSG_BUILD := $(CURDIR)/build/msg_defs
MSG_SOURCES := $(wildcard msg_defs/msg/*.msg) msg_defs/CMakeLists.txt msg_defs/package.xml \
               $(wildcard msg_defs/cmake/*.cmake)

# φ1 of config/tasks.yaml, the one source of the paper's tasks; read when `make run` runs, after setup.
PHI1 = $(shell $(PY) -c "from ltl_planner.tasks import load_tasks; print(load_tasks()['phi1'])")
RUN_BAG := runs/$(shell date -u +%Y%m%dT%H%M%SZ).mcap

.PHONY: setup run test lint bench clean distclean

setup: $(STAMPS)/package

$(STAMPS)/venv:
	@$(STEP) "create virtual environment .venv with $(PYTHON) -m venv" $(LOGS)/venv.log \
		$(PYTHON) -m venv $(VENV)
	@mkdir -p $(STAMPS) && touch $@

$(STAMPS)/wheels: requirements/lock.txt $(STAMPS)/venv
	@$(STEP) "install pinned Python wheels from requirements/lock.txt" $(LOGS)/wheels.log \
		$(PY) -m pip install --disable-pip-version-check --no-input -r requirements/lock.txt
	@touch $@

$(STAMPS)/msgs: $(MSG_SOURCES) $(STAMPS)/wheels
	@rm -rf $(MSG_BUILD) && mkdir -p $(MSG_BUILD)
	@$(STEP) "configure msg_defs/ (ltl_locomotion_msgs) with CMake" $(LOGS)/msgs-configure.log \
		env PATH="$(VENV)/bin:$$PATH" cmake -S msg_defs -B $(MSG_BUILD) \
		-DCMAKE_INSTALL_PREFIX=$(VENV) -DCMAKE_PREFIX_PATH=$(VENV) \
		-DPython3_EXECUTABLE=$(PY) -DBUILD_TESTING=OFF
	@$(STEP) "build msg_defs/ (rosidl generators, 2 jobs)" $(LOGS)/msgs-build.log \
		env PATH="$(VENV)/bin:$$PATH" cmake --build $(MSG_BUILD) -j 2
	@$(STEP) "install msg_defs/ into .venv" $(LOGS)/msgs-install.log \
		cmake --install $(MSG_BUILD)
	@$(STEP) "import check: rclpy, pinocchio, proxsuite, pybullet, mcap, ltl_locomotion_msgs" \
		$(LOGS)/import-check.log env -u LD_LIBRARY_PATH -u _ROS_WHEELS_BOOTSTRAP_COMPLETE $(PY) -c \
		"import rclpy, pinocchio, proxsuite, pybullet, mcap; import ltl_locomotion_msgs.msg"
	@touch $@

$(STAMPS)/package: pyproject.toml setup.py setup.cfg package.xml ltl_planner/search/_astar_core.c $(STAMPS)/msgs
	@$(STEP) "install ltl_locomotion (editable, compiles the planner core) and its console scripts" $(LOGS)/package.log \
		$(PY) -m pip install --disable-pip-version-check --no-input --no-deps --no-build-isolation -e .
	@touch $@

# The report is written whatever the run's outcome (a fall is a result worth reading); make run
# then exits with the launcher's status: 0 only when the simulated robot satisfied the task.
run: setup
	@mkdir -p runs
	@status=0; \
	$(VENV)/bin/ltl_launch --env env1 --task "$(PHI1)" --record $(RUN_BAG) --until-done --timeout 90 || status=$$?; \
	$(VENV)/bin/ltl_report $(RUN_BAG) --out $(RUN_BAG:.mcap=)-report || status=$$?; \
	exit $$status

test: setup lint
	$(PY) -m pytest

# A finding fails the target, and so `make test` (docs/architecture.md: the layers and their contracts).
lint: setup
	$(VENV)/bin/ruff check .
	$(VENV)/bin/lint-imports

bench: setup
	$(PY) -m bench.automaton_bench
	$(PY) -m ltl_planner.bench
	$(PY) -m bench.tick_bench

clean:
	rm -rf build runs

distclean: clean
	rm -rf $(VENV)
