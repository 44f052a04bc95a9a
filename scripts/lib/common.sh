# Shared by scripts/run, scripts/test and friends. Source it; do not run it.
# shellcheck shell=bash

ADRC_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
ADRC_JOBS="${ADRC_JOBS:-$(nproc 2>/dev/null || echo 2)}"

# Debian/Ubuntu packages the project needs to build, test and run.
ADRC_PACKAGES=(
  build-essential cmake pkg-config clang libclang-rt-14-dev
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  cyclonedds-dev cyclonedds-tools openssl libssl-dev
  can-utils libsocketcan-dev iproute2 kmod user-mode-linux
  python3-matplotlib python3-numpy python3-can
  rt-tests
  parallel chromium
)

log() { printf '\033[1m[adrc]\033[0m %s\n' "$*" >&2; }
die() { printf '\033[1;31m[adrc] error:\033[0m %s\n' "$*" >&2; exit 1; }

# Installs missing packages with apt-get (as root), or prints the exact command and fails.
ensure_packages() {
  local missing=() p
  for p in "${ADRC_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  if ! command -v apt-get >/dev/null 2>&1; then
    die "missing packages (${missing[*]}) and no apt-get: install their equivalents by hand"
  fi
  if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
      log "installing: ${missing[*]}"
      sudo apt-get update -qq && sudo DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" \
        || die "apt-get failed"
      return 0
    fi
    die "missing packages; run: sudo apt-get install -y ${missing[*]}"
  fi
  log "installing: ${missing[*]}"
  apt-get update -qq || die "apt-get update failed"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null || die "apt-get install failed"
}

# configure_build DIR [cmake args...] [-- TARGET...]: configures and builds DIR (all targets, or
# only the TARGETs given after --).
configure_build() {
  local dir="$1"; shift
  local args=() targets=()
  while [ $# -gt 0 ]; do
    if [ "$1" = "--" ]; then shift; targets=("$@"); break; fi
    args+=("$1"); shift
  done
  cmake -S "$ADRC_ROOT" -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo "${args[@]}" >/dev/null \
    || die "cmake configure failed for $dir"
  if [ ${#targets[@]} -gt 0 ]; then
    cmake --build "$dir" -j "$ADRC_JOBS" --target "${targets[@]}" || die "build failed in $dir"
  else
    cmake --build "$dir" -j "$ADRC_JOBS" || die "build failed in $dir"
  fi
}
