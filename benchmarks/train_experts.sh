#!/usr/bin/env bash
# Reproduce the committed MuJoCo experts (pcail/experts/weights/, experts.json).
#
# The training commands are exactly the ones recorded in experts.json
# ("command"); each run is then published: its rising checkpoints are copied
# into pcail/experts/weights/<env>/ and evaluated into experts.json. One
# training at a time, one torch thread each, cheapest first. Wall times on
# the 2-core development machine (shared, nice 19) are in experts.json.
#
# Usage: benchmarks/train_experts.sh [ENV ...]   (default: all five)
set -euo pipefail
cd "$(dirname "$0")/.."
export PYTHONPATH="$PWD${PYTHONPATH:+:$PYTHONPATH}"
PY=${PY:-.venv/bin/python}
RUNS=/tmp/experts/runs

declare -A ARGS=(
  [Hopper-v5]="--timesteps=1200000 --checkpoint-every=50000 --stop-return=2800.0"
  [HalfCheetah-v5]="--timesteps=1500000 --checkpoint-every=75000 --stop-return=6300.0"
  [Walker2d-v5]="--timesteps=2000000 --checkpoint-every=100000 --stop-return=3900.0"
  [Ant-v5]="--timesteps=2000000 --checkpoint-every=100000 --stop-return=1600.0"
)

envs=("$@")
[ ${#envs[@]} -gt 0 ] || envs=(Swimmer-v5 Hopper-v5 HalfCheetah-v5 Walker2d-v5 Ant-v5)
for env in "${envs[@]}"; do
  if [ "$env" = Swimmer-v5 ]; then  # a linear policy by random search (ARS)
    $PY -m pcail.experts.ars Swimmer-v5 --timesteps 300000 --seed 0 \
      --out "$RUNS/$env" --checkpoint-every 20000 --stop-return 340
  else
    # shellcheck disable=SC2086  # ARGS values are word lists
    $PY -m pcail.experts.train "$env" --seed=0 --out="$RUNS/$env" ${ARGS[$env]} \
      --n-eval=5
  fi
  $PY -m pcail.experts.publish "$RUNS/$env"
done
