#!/usr/bin/env bash
# Run one named step of `make setup`; on failure say which step failed and where its log is,
# and exit non-zero so make stops (a step's stamp file is only written on success, so the next
# `make setup` retries exactly the steps that did not finish).
# usage: tools/setup_step.sh "STEP NAME" LOGFILE COMMAND...
set -u
name=$1; log=$2; shift 2
mkdir -p "$(dirname "$log")"
printf 'make setup: %s ... ' "$name"
start=$(date +%s)
if "$@" >"$log" 2>&1; then
  printf 'done (%ss)\n' "$(( $(date +%s) - start ))"
else
  rc=$?
  printf 'FAILED\n' >&2
  echo "make setup: step '$name' failed with exit code $rc; last lines of $log:" >&2
  tail -n 25 "$log" >&2
  echo "make setup: fix the cause above and run 'make setup' again (finished steps are kept)." >&2
  exit "$rc"
fi
