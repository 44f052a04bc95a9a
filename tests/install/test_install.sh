#!/usr/bin/env bash
# tests/install/test_install.sh BUILD_DIR SOURCE_DIR {prefix|deb}
#
#   prefix  cmake --install BUILD_DIR into a temporary prefix; the usual GNUInstallDirs layout is
#           there; tests/install/consumer configures, builds and runs against it with
#           find_package(adrc_hil); every installed program answers --help; hil-sim and
#           hil-campaign run a shipped scenario by name from a folder that is not the source tree
#           and take it from the prefix.
#   deb     cpack -G DEB in BUILD_DIR into a temporary folder; the package's contents and its
#           Depends; unpacked into a temporary root, the programs run --help and hil-sim runs
#           `paper` from there.
# Prints what it checks; exits 1 with the reason at the first failure.
set -uo pipefail
build="$(cd "$1" && pwd)"
source_dir="$(cd "$2" && pwd)"
what="$3"
tmp="$(mktemp -d /tmp/adrc-install-test.XXXXXX)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
check() { echo "check: $*"; }

programs=(hil-campaign hil-can hil-controller hil-plant hil-reference hil-run hil-sim hil-telemetry
          hil-verdict rt-latency hil-dds-security)

# run_from_elsewhere BIN_DIR SHARE_DIR: the programs of BIN_DIR with the data of SHARE_DIR.
run_from_elsewhere() {
  local bin="$1" share="$2"
  for p in "${programs[@]}"; do
    [ -x "$bin/$p" ] || fail "$bin/$p is not installed"
    "$bin/$p" --help >"$tmp/help.txt" 2>&1 || fail "$p --help exited $? ($(head -c 300 "$tmp/help.txt"))"
    grep -qi "usage\|options" "$tmp/help.txt" || fail "$p --help printed no usage"
  done
  check "${#programs[@]} programs answer --help from $bin"
  mkdir -p "$tmp/elsewhere"
  ( cd "$tmp/elsewhere" &&
    "$bin/hil-sim" paper --out run --quiet \
      >"$tmp/sim.txt" 2>&1 ) || fail "hil-sim paper from $tmp/elsewhere exited $?: $(tail -5 "$tmp/sim.txt")"
  [ -s "$tmp/elsewhere/run/log.csv" ] || fail "hil-sim wrote no log.csv"
  grep -q "$share/scenarios/paper.yaml" "$tmp/elsewhere/run/metrics.json" ||
    fail "hil-sim did not take paper.yaml from $share/scenarios ($(grep -o '"source"[^,]*' "$tmp/elsewhere/run/metrics.json" | head -1))"
  grep -q "$source_dir" "$tmp/elsewhere/run/metrics.json" && fail "hil-sim read the source tree"
  check "hil-sim runs 'paper' from a foreign folder with $share/scenarios/paper.yaml"
  ( cd "$tmp/elsewhere" && "$bin/hil-sim" no-such-scenario --out run2 >"$tmp/nosuch.txt" 2>&1 )
  local rc=$?
  [ "$rc" -ne 0 ] || fail "hil-sim no-such-scenario exited 0"
  grep -q "no-such-scenario" "$tmp/nosuch.txt" || fail "the error does not name the scenario: $(cat "$tmp/nosuch.txt")"
  check "an unknown scenario name is an error naming it (exit $rc)"
}

case "$what" in
  prefix)
    prefix="$tmp/prefix"
    cmake --install "$build" --prefix "$prefix" >"$tmp/install.txt" 2>&1 ||
      fail "cmake --install: $(tail -5 "$tmp/install.txt")"
    libdir="$(ls -d "$prefix"/lib*/cmake/adrc_hil 2>/dev/null | head -1)"
    for f in share/adrc-hil/scenarios/paper.yaml share/adrc-hil/scenarios/campaigns/paper-robustness.yaml \
             share/adrc-hil/dds/config/cyclonedds-loopback.xml share/adrc-hil/dds/config/cyclonedds-secure.xml \
             share/adrc-hil/dds/idl/adrc_hil.idl share/adrc-hil/can/adrc-hil.dbc \
             share/adrc-hil/scripts/report.py share/adrc-hil/scripts/plot_run.py \
             share/doc/adrc-hil/README.md share/doc/adrc-hil/docs/architecture.md \
             include/adrc_hil/control/attitude_controller.hpp include/adrc_hil/can/dronecan/messages.hpp \
             include/adrc_hil/common/config_error.hpp; do
      [ -e "$prefix/$f" ] || fail "$f is not installed"
    done
    [ -n "$libdir" ] && [ -f "$libdir/adrc_hilConfig.cmake" ] || fail "no CMake package config installed"
    [ -e "$prefix/include/adrc_hil/can/socketcan.hpp" ] && fail "the SocketCAN adapter's header is installed without its library"
    check "the GNUInstallDirs layout under $prefix ($(find "$prefix" -type f | wc -l) files)"
    cmake -S "$source_dir/tests/install/consumer" -B "$tmp/consumer" -DCMAKE_PREFIX_PATH="$prefix" \
      >"$tmp/consumer-cfg.txt" 2>&1 || fail "consumer configure: $(tail -10 "$tmp/consumer-cfg.txt")"
    cmake --build "$tmp/consumer" >"$tmp/consumer-build.txt" 2>&1 ||
      fail "consumer build: $(tail -20 "$tmp/consumer-build.txt")"
    grep -q "^adrc_hil_DIR:PATH=$prefix/" "$tmp/consumer/CMakeCache.txt" ||
      fail "the consumer did not take adrc_hil from the prefix: $(grep adrc_hil_DIR "$tmp/consumer/CMakeCache.txt")"
    "$tmp/consumer/consumer" || fail "the consumer program failed"
    check "a project with find_package(adrc_hil) builds and runs against the prefix"
    run_from_elsewhere "$prefix/bin" "$prefix/share/adrc-hil"
    ( cd "$tmp/elsewhere" &&
      "$prefix/bin/hil-campaign" paper-robustness --shard 1/48 --jobs 1 --no-plots --no-report --quiet --out camp >"$tmp/campaign.txt" 2>&1 ) ||
      fail "hil-campaign paper-robustness --shard 1/48: $(tail -5 "$tmp/campaign.txt")"
    [ -s "$tmp/elsewhere/camp/campaign.csv" ] || fail "hil-campaign wrote no campaign.csv"
    check "hil-campaign runs the shipped campaign by name (one shard)"
    ;;
  deb)
    ( cd "$build" && cpack -G DEB -B "$tmp/pkg" >"$tmp/cpack.txt" 2>&1 ) ||
      fail "cpack: $(tail -10 "$tmp/cpack.txt")"
    deb="$(ls "$tmp"/pkg/*.deb 2>/dev/null | head -1)"
    [ -n "$deb" ] || fail "cpack made no .deb"
    check "package $(basename "$deb"), $(du -k "$deb" | cut -f1) KiB"
    dpkg-deb -c "$deb" >"$tmp/contents.txt" || fail "dpkg-deb -c failed"
    for f in ./usr/bin/hil-run ./usr/bin/hil-sim ./usr/bin/hil-controller ./usr/bin/hil-plant \
             ./usr/share/adrc-hil/scenarios/paper.yaml ./usr/share/adrc-hil/can/adrc-hil.dbc \
             ./usr/share/adrc-hil/dds/idl/adrc_hil.idl ./usr/share/doc/adrc-hil/README.md \
             ./usr/include/adrc_hil/control/eso.hpp; do
      grep -q " $f\$" "$tmp/contents.txt" || fail "$f is not in the package"
    done
    grep -q "/cmake/adrc_hil/adrc_hilConfig.cmake" "$tmp/contents.txt" || fail "no CMake package in the .deb"
    depends="$(dpkg-deb -f "$deb" Depends)"
    for d in libddsc0debian libyaml-cpp libsocketcan libssl python3-matplotlib python3-numpy; do
      grep -q "$d" <<<"$depends" || fail "Depends lacks $d: $depends"
    done
    check "contents and Depends: $depends"
    dpkg-deb -x "$deb" "$tmp/root" || fail "dpkg-deb -x failed"
    run_from_elsewhere "$tmp/root/usr/bin" "$tmp/root/usr/share/adrc-hil"
    ;;
  *) fail "usage: test_install.sh BUILD_DIR SOURCE_DIR prefix|deb" ;;
esac
echo "PASS: $what"
