#!/usr/bin/env bash
# tests/cli_install.sh — spurdyn as a dependency: `cmake --install` of the
# build into a temporary prefix, then every examples/user/*.c built against
# the installed tree only, four ways:
#   pc          cc $(pkg-config --cflags --libs spurdyn) -lm   (the shared
#               library; -lm for the examples' own cos and sqrt)
#   pc-static   the same with pkg-config --static and libspurdyn.a, so
#               Requires.private/Libs.private are enough to link it
#   cmake       a CMake project with find_package(spurdyn MAJOR.MINOR) and spurdyn::spurdyn
#   cmake-static  the same project's spurdyn::spurdyn_static
# Each executable must exit 0 and print byte for byte what the build tree's
# example_NAME prints (the examples check their own numbers against
# analytic values). Also: the installed files (soname, headers, version
# file refusing a newer version), bin/spurdyn, and spurdyn(1), which must
# render with groff -man -ww without a warning and have a section per
# command of `spurdyn --help`.
#
#   bash tests/cli_install.sh path/to/build/spurdyn    (from the repository root)
#
# The consumers use the build's compiler and flags (from its CMakeCache.txt:
# a sanitizer build's library needs its runtime), with the compiler's
# default C dialect as the examples' Build: lines do. Needs cmake, pkg-config
# and the -dev packages of scripts/install-deps.sh; exits 1 naming what is
# missing. One line per check; the last line is "N passed, M failed".
set -u
if [ $# -lt 1 ]; then
  echo "usage: bash tests/cli_install.sh path/to/build/spurdyn" >&2
  exit 2
fi
B=$1
case $B in /*) ;; *) B=$PWD/$B ;; esac
BUILD=$(cd "$(dirname "$B")" && pwd)
SRC=$(cd "$(dirname "$0")/.." && pwd)
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok   - $1"; }
bad() { fail=$((fail + 1)); echo "FAIL - $1${2:+: $2}"; }
# check NAME COMMAND [DETAIL]: COMMAND and, after a failure, DETAIL are eval'ed.
check() { if eval "$2"; then ok "$1"; else bad "$1" "$(eval "${3:-true}" 2>&1)"; fi; }
finish() {
  echo "$pass passed, $fail failed"
  [ $fail -eq 0 ]
  exit
}

for tool in cmake pkg-config; do
  command -v $tool >/dev/null 2>&1 || { bad "$tool found (install it: bash scripts/install-deps.sh)"; finish; }
done
[ -f "$BUILD/CMakeCache.txt" ] || { bad "$BUILD is a CMake build directory"; finish; }
cache() { sed -n "s/^$1:[A-Z]*=//p" "$BUILD/CMakeCache.txt"; }
CC=$(cache CMAKE_C_COMPILER)
TYPE=$(cache CMAKE_BUILD_TYPE)
FLAGS="$(cache CMAKE_C_FLAGS) $(cache "CMAKE_C_FLAGS_$(printf '%s' "$TYPE" | tr '[:lower:]' '[:upper:]')")"
# A compiler given by name (-DCMAKE_C_COMPILER=gcc) is cached as the name.
[ -x "$CC" ] || CC=$(command -v "$CC" || true)
[ -n "$CC" ] && [ -x "$CC" ] || { bad "the build's compiler '$(cache CMAKE_C_COMPILER)' exists"; finish; }

T=$(mktemp -d "${TMPDIR:-/tmp}/spurdyn-cli-install.XXXXXX")
trap 'rm -rf "$T"' EXIT
P=$T/prefix

# ----- the installed tree ---------------------------------------------------------
check "cmake --install into a temporary prefix" 'cmake --install "$BUILD" --prefix "$P" >"$T/install.log" 2>&1' \
  'tail -5 "$T/install.log"' 
LIBDIR=$(dirname "$(find "$P" -name spurdyn.pc -path '*/pkgconfig/*' | head -1)")
LIBDIR=${LIBDIR%/pkgconfig}
check "spurdyn.pc in LIBDIR/pkgconfig" '[ -f "$LIBDIR/pkgconfig/spurdyn.pc" ]'
check "static library and versioned shared library" \
  '[ -f "$LIBDIR/libspurdyn.a" ] && [ -L "$LIBDIR/libspurdyn.so" ] && [ -f "$(readlink -f "$LIBDIR/libspurdyn.so")" ]'
if command -v objdump >/dev/null 2>&1; then
  soname=$(objdump -p "$LIBDIR/libspurdyn.so" | awk '$1 == "SONAME" {print $2}')
  # the major version, and in 0.x the minor too (an interface per 0.x minor)
  major=$("$B" --version | sed 's/^spurdyn \([0-9]*\)\.\([0-9]*\)\..*/\1/')
  minor=$("$B" --version | sed 's/^spurdyn \([0-9]*\)\.\([0-9]*\)\..*/\2/')
  sov=$major
  [ "$major" = 0 ] && sov=$major.$minor
  check "soname libspurdyn.so.$sov, a link of that name" \
    '[ "$soname" = "libspurdyn.so.$sov" ] && [ -e "$LIBDIR/$soname" ]' 'echo "soname=$soname"'
fi
missing=""
for h in "$SRC"/include/spurdyn/*.h "$BUILD"/include/spurdyn/version.h; do
  [ -f "$P/include/spurdyn/$(basename "$h")" ] || missing="$missing $(basename "$h")"
done
check "every public header and the generated version.h" '[ -z "$missing" ]' 'echo "missing:$missing"'
check "bin/spurdyn runs and has the build's version" '[ "$("$P/bin/spurdyn" --version)" = "$("$B" --version)" ]'

# ----- the examples, four ways ----------------------------------------------------
export PKG_CONFIG_PATH=$LIBDIR/pkgconfig
check "pkg-config --modversion spurdyn is the build's version" \
  '[ "spurdyn $(pkg-config --modversion spurdyn)" = "$("$B" --version)" ]'
mkdir -p "$T/pc" "$T/pc-static" "$T/proj" "$T/too-new"
examples=("$SRC"/examples/user/*.c)
names=()
for src in "${examples[@]}"; do
  n=$(basename "$src" .c)
  names+=("$n")
  # shellcheck disable=SC2046,SC2086  # word splitting of the flags is meant
  check "$n: cc with pkg-config --cflags --libs spurdyn" \
    '"$CC" $FLAGS $(pkg-config --cflags spurdyn) "$src" -o "$T/pc/$n" $(pkg-config --libs spurdyn) -lm \
       -Wl,-rpath,"$(pkg-config --variable=libdir spurdyn)" 2>"$T/cc.log"' 'head -5 "$T/cc.log"'
  static_libs=$(pkg-config --static --libs spurdyn)
  # shellcheck disable=SC2086
  check "$n: cc with pkg-config --static --libs spurdyn and libspurdyn.a" \
    '"$CC" $FLAGS $(pkg-config --cflags spurdyn) "$src" -o "$T/pc-static/$n" \
       ${static_libs/-lspurdyn/-l:libspurdyn.a} -lm 2>"$T/cc.log"' 'head -5 "$T/cc.log"'
done
if command -v objdump >/dev/null 2>&1; then
  check "the pkg-config builds: shared links libspurdyn.so.$sov, static does not" \
    'objdump -p "$T/pc/${names[0]}" | grep -q "NEEDED *libspurdyn.so.$sov\$" &&
     ! objdump -p "$T/pc-static/${names[0]}" | grep -q "NEEDED *libspurdyn"'
fi

cat >"$T/proj/CMakeLists.txt" <<EOF
cmake_minimum_required(VERSION 3.18)
project(use_spurdyn LANGUAGES C)
find_package(spurdyn $(pkg-config --modversion spurdyn | cut -d. -f1,2) REQUIRED)
message(STATUS "spurdyn_VERSION=\${spurdyn_VERSION}")
foreach(src \${EXAMPLES})
  get_filename_component(n \${src} NAME_WE)
  add_executable(\${n} \${src})
  target_link_libraries(\${n} PRIVATE spurdyn::spurdyn)
  add_executable(\${n}_static \${src})
  target_link_libraries(\${n}_static PRIVATE spurdyn::spurdyn_static)
endforeach()
EOF
list=$(IFS=';'; echo "${examples[*]}")
check "CMake project with find_package(spurdyn): configure" \
  'cmake -S "$T/proj" -B "$T/proj/build" -DCMAKE_PREFIX_PATH="$P" -DCMAKE_C_COMPILER="$CC" \
     -DCMAKE_BUILD_TYPE="$TYPE" -DCMAKE_C_FLAGS="$(cache CMAKE_C_FLAGS)" -DEXAMPLES="$list" >"$T/cmake.log" 2>&1' \
  'tail -15 "$T/cmake.log"'
check "find_package found the installed package and its version" \
  'grep -q "spurdyn_VERSION=$(pkg-config --modversion spurdyn)" "$T/cmake.log" &&
   grep -q "^spurdyn_DIR:PATH=$LIBDIR/cmake/spurdyn" "$T/proj/build/CMakeCache.txt"'
check "CMake project: build (spurdyn::spurdyn, spurdyn::spurdyn_static)" \
  'cmake --build "$T/proj/build" -j 2 >"$T/build.log" 2>&1' 'grep -E "error|undefined" "$T/build.log" | head -5'
printf 'cmake_minimum_required(VERSION 3.18)\nproject(too_new LANGUAGES C)\nfind_package(spurdyn 1.0 REQUIRED)\n' \
  >"$T/too-new/CMakeLists.txt"
check "find_package(spurdyn 1.0) refuses 0.x (the version file)" \
  '! cmake -S "$T/too-new" -B "$T/too-new/build" -DCMAKE_PREFIX_PATH="$P" >"$T/too-new.log" 2>&1 &&
   grep -q "version" "$T/too-new.log"'

for n in "${names[@]}"; do
  "$BUILD/example_$n" >"$T/$n.ref" 2>&1
  rc=$?
  check "$n: the build tree's example_$n exits 0" '[ $rc -eq 0 ] && [ -s "$T/$n.ref" ]' 'echo "rc=$rc"'
  for way in pc pc-static cmake cmake-static; do
    case $way in
      pc | pc-static) exe=$T/$way/$n ;;
      cmake) exe=$T/proj/build/$n ;;
      cmake-static) exe=$T/proj/build/${n}_static ;;
    esac
    "$exe" >"$T/$n.$way" 2>&1
    rc=$?
    check "$n ($way build): exit 0, the same output as the build tree's" \
      '[ $rc -eq 0 ] && cmp -s "$T/$n.ref" "$T/$n.$way"' 'echo "rc=$rc"; diff "$T/$n.ref" "$T/$n.$way" | head -4'
  done
done

# ----- spurdyn(1) -----------------------------------------------------------------
M=$(find "$P" -name spurdyn.1 -path '*/man1/*' | head -1)
check "spurdyn.1 in share/man/man1" '[ -n "$M" ] && [ -f "$M" ]'
if [ -n "$M" ]; then
  check "spurdyn.1: .TH, NAME, SYNOPSIS, DESCRIPTION, OPTIONS" \
    'grep -q "^\.TH SPURDYN 1 " "$M" && for s in NAME SYNOPSIS DESCRIPTION OPTIONS; do grep -q "^\.SH $s" "$M" || exit 1; done'
  for cmd in $("$B" --help | sed -n '/^commands:$/,/^$/s/^  \([a-z]*\) .*/\1/p'); do
    up=$(printf '%s' "$cmd" | tr '[:lower:]' '[:upper:]')
    check "spurdyn.1 has the section of '$cmd' with its usage line" \
      'grep -q "^\.SH \"SPURDYN $up\"" "$M" && grep -q "^usage: spurdyn $cmd" <(sed "s/\\\\-/-/g" "$M")'
  done
  if command -v groff >/dev/null 2>&1; then
    check "groff -man -ww renders spurdyn.1 without a warning" \
      'groff -man -Tutf8 -ww -z "$M" 2>"$T/groff.log" && [ ! -s "$T/groff.log" ]' 'head -3 "$T/groff.log"'
    check "the rendered page names every common option of spurdyn --help" \
      'groff -man -Tutf8 "$M" 2>/dev/null | sed "s/.\x08//g" >"$T/man.txt" &&
       for o in --set --check --help --version; do grep -q -- "$o" "$T/man.txt" || exit 1; done'
  else
    echo "skip - groff not installed: spurdyn.1 checked for its structure only"
  fi
fi
finish
