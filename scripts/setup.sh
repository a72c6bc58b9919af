#!/usr/bin/env bash
# Install soilcal's build and test dependencies on Debian 12 (run as root). Idempotent: packages
# already present are left alone, and nothing is fetched when all of them are installed.
set -euo pipefail

packages=(
  build-essential cmake pkg-config clang-format
  libeigen3-dev libnlopt-cxx-dev libgsl-dev libsqlite3-dev
  libcpp-httplib-dev nlohmann-json3-dev libgtest-dev
)
# Extra groups a caller can ask for: SOILCAL_EXTRA="web browser peers slurm"
#   web      node and npm, to vendor the page's charting library (skipped if node is on PATH)
#   browser  web + Debian's chromium, for the page test
#   peers    LAMMPS and LIGGGHTS, the engines our benchmark compares against
#   slurm    Slurm and munge, for the distributed executor
need_node() { command -v node >/dev/null 2>&1 && command -v npm >/dev/null 2>&1 || packages+=(nodejs npm); }
for group in ${SOILCAL_EXTRA:-}; do
  case "$group" in
    web)     need_node ;;
    browser) need_node; packages+=(chromium) ;;
    peers)   packages+=(lammps liggghts) ;;
    slurm)   packages+=(slurm-wlm munge) ;;
    *) echo "setup.sh: unknown extra group '$group' (allowed: web browser peers slurm)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup.sh: all ${#packages[@]} packages already installed"
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "setup.sh: need root to install: ${missing[*]}" >&2
  exit 1
fi
echo "setup.sh: installing ${missing[*]}"
apt-get update -qq
DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
