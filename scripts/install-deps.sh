#!/usr/bin/env bash
# Installs the Debian 12 packages ekfslam needs. A quick no-op when all are present;
# runs `apt-get update` once, only when something is missing.
#   scripts/install-deps.sh            build + test dependencies (gcc's ASan/UBSan included)
#   scripts/install-deps.sh --test     also what only the tests run: chromium (headless),
#                                      which renders the HTML report, and pytest for the
#                                      Python module (`make test` uses this)
#   scripts/install-deps.sh fuzz       also clang and its libFuzzer (make fuzz)
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev
  libopencv-dev libopencv-contrib-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libboost-dev libembree-dev
  libceres-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  pybind11-dev python3-dev python3-numpy
)
for arg in "$@"; do
  case "$arg" in
    --test) packages+=(chromium python3-pytest) ;;
    fuzz) packages+=(clang libclang-rt-14-dev) ;;
    *)
      echo "install-deps: unknown argument '$arg' (known: --test, fuzz)" >&2
      exit 1
      ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    sudo_cmd=(sudo)
  else
    echo "install-deps: missing packages (${missing[*]}) and not root; run as root or install them" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
