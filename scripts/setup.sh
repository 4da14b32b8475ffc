#!/usr/bin/env bash
# Installs the system packages gvdeploy needs on a fresh Debian or Ubuntu machine (idempotent;
# `--tests` adds what only the tests need):
# OpenBLAS/LAPACK for Clarabel's semidefinite cones (gfortran for its libgfortran-N-dev, whichever
# N the release has), fontconfig/freetype and a font for figures,
# iproute2 and util-linux for the transport tests' private network namespace (ip, unshare), procps
# for the launcher's SIGSTOP/SIGCONT (kill).
set -euo pipefail
pkgs=(libopenblas-dev gfortran libfontconfig1-dev libfreetype-dev fonts-dejavu-core pkg-config iproute2 util-linux procps)
missing=()
for p in "${pkgs[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}"
fi
# the Python package's tests need venv (Debian's system python3 keeps it in python3-venv)
if ! python3 -m venv --help >/dev/null 2>&1; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq python3-venv
fi
# the sweep's cluster check (scripts/clusters_check.sh, `--tests`): Debian's Slurm and munge
if [ "${1:-}" = --tests ] && ! { dpkg -s slurm-wlm >/dev/null 2>&1 && dpkg -s munge >/dev/null 2>&1; }; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends slurm-wlm munge
fi
# the replay page's browser test (`setup.sh --tests`, as test.sh calls it; run.sh does not need
# it): Debian's Chromium, headless (without its recommends)
if [ "${1:-}" = --tests ] && ! dpkg -s chromium >/dev/null 2>&1; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends chromium
fi
