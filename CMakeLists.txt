# spurdyn — build of the library, the CLI and the tests.
cmake_minimum_required(VERSION 3.18)
project(spurdyn VERSION 0.2.0 LANGUAGES C)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
# The optimised build with debug information at -O3, as Release is, not
# CMake's -O2: the solver's hot path is 8 % fewer instructions there
# (bench/RESULTS.md §2b, eleventh session), and `make`, `make test` and
# `make bench` build this type. Results are the same bits (no -ffast-math:
# no reassociation, no contraction in ISO C; tests/compare_outputs). Only
# CMake's own default is raised; flags a user gave are kept.
if(CMAKE_C_FLAGS_RELWITHDEBINFO STREQUAL "-O2 -g -DNDEBUG")
  set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O3 -g -DNDEBUG")
endif()
add_compile_definitions(_XOPEN_SOURCE=700)
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes)
option(SPURDYN_WERROR "Treat warnings as errors" OFF)
if(SPURDYN_WERROR)
  add_compile_options(-Werror)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
# POSIX threads for the one thread pool (src/analysis/pool.c).
set(THREADS_PREFER_PTHREAD_FLAG ON)
find_package(Threads REQUIRED)

configure_file(include/spurdyn/version.h.in ${CMAKE_BINARY_DIR}/include/spurdyn/version.h @ONLY)

# Library sources, one folder per layer (docs/ARCHITECTURE.md).  The CLI
# lives in src/cli, the paper's reproduction in app/paper.
file(GLOB SPURDYN_LIB_SOURCES CONFIGURE_DEPENDS
  src/util/*.c src/config/*.c src/geometry/*.c src/stiffness/*.c src/friction/*.c src/model/*.c
  src/solver/*.c src/analysis/*.c src/pair/*.c src/output/*.c)

add_library(spurdyn_obj OBJECT ${SPURDYN_LIB_SOURCES})
set_target_properties(spurdyn_obj PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(spurdyn_obj PUBLIC include ${CMAKE_BINARY_DIR}/include)
target_link_libraries(spurdyn_obj PUBLIC PkgConfig::INIH PkgConfig::GSL Threads::Threads m)

add_library(spurdyn_static STATIC $<TARGET_OBJECTS:spurdyn_obj>)
set_target_properties(spurdyn_static PROPERTIES OUTPUT_NAME spurdyn)
add_library(spurdyn_shared SHARED $<TARGET_OBJECTS:spurdyn_obj>)
# The soname names the interface: the major version, and in 0.x, where a
# minor version may change the interface, the minor too (libspurdyn.so.0.2).
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(SPURDYN_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
else()
  set(SPURDYN_SOVERSION ${PROJECT_VERSION_MAJOR})
endif()
set_target_properties(spurdyn_shared PROPERTIES OUTPUT_NAME spurdyn
  VERSION ${PROJECT_VERSION} SOVERSION ${SPURDYN_SOVERSION})
# The installed targets (the install block below) name the headers by the
# install tree's include directory, the build's by the source tree's.
include(GNUInstallDirs)
foreach(t spurdyn_static spurdyn_shared)
  target_include_directories(${t} PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${t} PUBLIC PkgConfig::INIH PkgConfig::GSL Threads::Threads m)
endforeach()

# ---- Figures and HDF5 output (src/plot/, src/output/h5out.c, src/plot/report.c) ----
# cairo draws PNG/SVG/PDF (spurdyn/plot.h says why not PLplot); the serial
# HDF5 library writes sweep.h5 and timeseries.h5 (spurdyn/h5out.h). Debian:
# libcairo2-dev, fonts-dejavu-core, libhdf5-dev (scripts/install-deps.sh).
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)
file(GLOB SPURDYN_PLOT_SOURCES CONFIGURE_DEPENDS src/plot/*.c)
target_sources(spurdyn_obj PRIVATE ${SPURDYN_PLOT_SOURCES})
# The executable links Debian's static HDF5 archive where it exists: the
# shared libhdf5_serial pulls in ~35 libraries (curl, ssl, krb5, ...) whose
# symbol lookups cost the dynamic loader ~12 M instructions at every start,
# more than a whole short sweep (bench/RESULTS.md §2b). A target that sets
# the property SPURDYN_HDF5_STATIC gets the archive; libspurdyn.so, the
# installed package and every other target keep the shared library.
option(SPURDYN_STATIC_HDF5 "Link the spurdyn executable against the static HDF5 archive when it exists" ON)
set(SPURDYN_HDF5_LINK PkgConfig::HDF5)
find_library(SPURDYN_HDF5_ARCHIVE NAMES libhdf5.a HINTS ${HDF5_LIBRARY_DIRS} NO_DEFAULT_PATH)
find_library(SPURDYN_SZ_LIBRARY sz)
find_library(SPURDYN_Z_LIBRARY z)
if(SPURDYN_STATIC_HDF5 AND SPURDYN_HDF5_ARCHIVE AND SPURDYN_SZ_LIBRARY AND SPURDYN_Z_LIBRARY)
  add_library(spurdyn_hdf5_static INTERFACE IMPORTED)
  set_target_properties(spurdyn_hdf5_static PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${HDF5_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${SPURDYN_HDF5_ARCHIVE};${SPURDYN_SZ_LIBRARY};${SPURDYN_Z_LIBRARY};m;${CMAKE_DL_LIBS}")
  set(SPURDYN_HDF5_LINK "$<BUILD_INTERFACE:$<IF:$<BOOL:$<TARGET_PROPERTY:SPURDYN_HDF5_STATIC>>,spurdyn_hdf5_static,PkgConfig::HDF5>>"
    "$<INSTALL_INTERFACE:PkgConfig::HDF5>")
endif()
message(STATUS "spurdyn: executable's HDF5 ${SPURDYN_HDF5_LINK}")
foreach(t spurdyn_obj spurdyn_static spurdyn_shared)
  target_link_libraries(${t} PUBLIC PkgConfig::CAIRO ${SPURDYN_HDF5_LINK})
endforeach()
# ---- end of figures and HDF5 block ---------------------------------------------

file(GLOB SPURDYN_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.c)
list(APPEND SPURDYN_CLI_SOURCES app/paper/cmd_paper.c app/paper/cmd_paper_score.c app/paper/paper_job.c)
list(FILTER SPURDYN_CLI_SOURCES EXCLUDE REGEX "/dist_(mpi|none)\\.c$")

# ---- MPI (optional): `mpirun -np N spurdyn sweep|map|basins` (src/cli/dist.h) ----
# AUTO uses MPI when found (Debian: libopenmpi-dev openmpi-bin, installed by
# scripts/install-deps.sh --ci); OFF builds dist_none.c; ON requires MPI.
# Only the spurdyn executable links MPI; the library never does.
set(SPURDYN_MPI AUTO CACHE STRING "Distributed runs over MPI: AUTO, ON or OFF")
set_property(CACHE SPURDYN_MPI PROPERTY STRINGS AUTO ON OFF)
set(SPURDYN_HAVE_MPI OFF)
if(NOT SPURDYN_MPI STREQUAL "OFF")
  if(SPURDYN_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS C)
  else()
    find_package(MPI QUIET COMPONENTS C)
  endif()
  if(MPI_C_FOUND)
    set(SPURDYN_HAVE_MPI ON)
  endif()
endif()
if(SPURDYN_HAVE_MPI)
  list(APPEND SPURDYN_CLI_SOURCES src/cli/dist_mpi.c)
  find_program(SPURDYN_MPIEXEC NAMES mpirun mpiexec HINTS ${MPIEXEC_EXECUTABLE})
else()
  list(APPEND SPURDYN_CLI_SOURCES src/cli/dist_none.c)
endif()
message(STATUS "spurdyn: MPI ${SPURDYN_HAVE_MPI}")
# ---- end of MPI block ----------------------------------------------------------

# The paper's reproduction (app/paper): an application over the library,
# in the spurdyn executable (`spurdyn paper`) and tests/test_reproduction.c,
# not in libspurdyn or its public headers.
add_library(spurdyn_paper STATIC app/paper/paper.c app/paper/paper_variants.c app/paper/paper_figs.c app/paper/paper_report.c)
target_link_libraries(spurdyn_paper PUBLIC spurdyn_static)

add_executable(spurdyn ${SPURDYN_CLI_SOURCES})
target_link_libraries(spurdyn PRIVATE spurdyn_paper spurdyn_static)
if(SPURDYN_HAVE_MPI)
  target_link_libraries(spurdyn PRIVATE MPI::MPI_C)
endif()
set_target_properties(spurdyn PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR} SPURDYN_HDF5_STATIC ON)

# Tests: every tests/test_*.c is one ctest executable.
enable_testing()
file(GLOB SPURDYN_TESTS CONFIGURE_DEPENDS tests/test_*.c)
foreach(src ${SPURDYN_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE tests)
  target_link_libraries(${name} PRIVATE spurdyn_static)
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endforeach()
# Shell-level tests of the CLI: tests/cli_*.sh, run with the built binary.
file(GLOB SPURDYN_CLI_TESTS CONFIGURE_DEPENDS tests/cli_*.sh)
foreach(src ${SPURDYN_CLI_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_test(NAME ${name} COMMAND bash ${src} $<TARGET_FILE:spurdyn>
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endforeach()

# Every gear output against the checksum manifest made before the analyses
# moved onto the family engine (scripts/compare-outputs.sh, issue 10).
add_test(NAME compare_outputs COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/compare-outputs.sh $<TARGET_FILE:spurdyn>
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})

# The 2-rank comparison with the serial run (tests/mpi_compare.sh): only when
# the executable has MPI and a launcher exists.
if(SPURDYN_HAVE_MPI AND SPURDYN_MPIEXEC)
  add_test(NAME mpi_compare COMMAND bash ${CMAKE_SOURCE_DIR}/tests/mpi_compare.sh $<TARGET_FILE:spurdyn>
           ${SPURDYN_MPIEXEC} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endif()

# ---- HDF5 files read back with h5py (tests/test_h5.py) ----------------------------
# Debian's python3-h5py belongs to /usr/bin/python3 (not to a pyenv or venv
# python3 earlier in PATH), so that interpreter is preferred.
find_program(SPURDYN_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SPURDYN_PYTHON3)
  find_program(SPURDYN_PYTHON3 NAMES python3)
endif()
if(SPURDYN_PYTHON3)
  add_test(NAME test_h5 COMMAND ${SPURDYN_PYTHON3} ${CMAKE_SOURCE_DIR}/tests/test_h5.py $<TARGET_FILE:spurdyn>
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endif()
# ---- end of h5py test block ----------------------------------------------------------

# ---- Fuzzing (robustness: fuzz/, scripts/ci-checks.sh) ----------------------
# cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DSPURDYN_FUZZ=ON
# cmake --build build-fuzz --target fuzz_config fuzz_cli
# The library is compiled with libFuzzer coverage plus ASan/UBSan; needs
# clang and Debian's libclang-rt-14-dev (scripts/install-deps.sh --ci).
option(SPURDYN_FUZZ "Build the libFuzzer targets fuzz/fuzz_config and fuzz/fuzz_cli (clang only)" OFF)
if(SPURDYN_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SPURDYN_FUZZ=ON needs clang: add -DCMAKE_C_COMPILER=clang")
  endif()
  set(SPURDYN_FUZZ_SAN -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_compile_options(spurdyn_obj PRIVATE -fsanitize=fuzzer-no-link ${SPURDYN_FUZZ_SAN})
  target_compile_options(spurdyn_paper PRIVATE -fsanitize=fuzzer-no-link ${SPURDYN_FUZZ_SAN})
  target_link_options(spurdyn_static INTERFACE ${SPURDYN_FUZZ_SAN})
  target_link_options(spurdyn_shared PRIVATE ${SPURDYN_FUZZ_SAN})
  add_executable(fuzz_config fuzz/fuzz_config.c)
  target_compile_options(fuzz_config PRIVATE -fsanitize=fuzzer ${SPURDYN_FUZZ_SAN})
  target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer ${SPURDYN_FUZZ_SAN})
  target_link_libraries(fuzz_config PRIVATE spurdyn_static)
  # fuzz_cli drives the command line through cli_run (dispatch.c): every CLI
  # source but main.c, serial (dist_none.c), with the same instrumentation.
  file(GLOB SPURDYN_FUZZ_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.c)
  list(FILTER SPURDYN_FUZZ_CLI_SOURCES EXCLUDE REGEX "/(main|dist_mpi)\\.c$")
  add_executable(fuzz_cli fuzz/fuzz_cli.c ${SPURDYN_FUZZ_CLI_SOURCES} app/paper/cmd_paper.c app/paper/cmd_paper_score.c app/paper/paper_job.c)
  target_compile_options(fuzz_cli PRIVATE -fsanitize=fuzzer ${SPURDYN_FUZZ_SAN})
  target_link_options(fuzz_cli PRIVATE -fsanitize=fuzzer ${SPURDYN_FUZZ_SAN})
  target_link_libraries(fuzz_cli PRIVATE spurdyn_paper spurdyn_static)
endif()
# ---- end of fuzzing block ------------------------------------------------------

# ---- User-defined systems (examples/user/*.c): built and run as tests -------
file(GLOB SPURDYN_USER_EXAMPLES CONFIGURE_DEPENDS examples/user/*.c)
foreach(src ${SPURDYN_USER_EXAMPLES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(example_${name} ${src})
  target_link_libraries(example_${name} PRIVATE spurdyn_static)
  add_test(NAME example_${name} COMMAND example_${name})
endforeach()
# ---- end of user-defined systems block ----------------------------------------

# ---- Install (cmake --install build [--prefix P], make install PREFIX=P) -----
# The libraries (shared with its soname, static), the headers, spurdyn.pc,
# the CMake package (find_package(spurdyn): spurdyn::spurdyn, the shared
# library, and spurdyn::spurdyn_static), the executable and spurdyn(1).
# tests/cli_install.sh builds examples/user/*.c against the installed tree.
include(CMakePackageConfigHelpers)
set_target_properties(spurdyn_shared PROPERTIES EXPORT_NAME spurdyn)
set_target_properties(spurdyn_static PROPERTIES EXPORT_NAME spurdyn_static)
install(TARGETS spurdyn_shared spurdyn_static EXPORT spurdynTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS spurdyn RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
file(GLOB SPURDYN_PUBLIC_HEADERS CONFIGURE_DEPENDS include/spurdyn/*.h)
install(FILES ${SPURDYN_PUBLIC_HEADERS} ${CMAKE_BINARY_DIR}/include/spurdyn/version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/spurdyn)
set(SPURDYN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/spurdyn)
install(EXPORT spurdynTargets NAMESPACE spurdyn:: DESTINATION ${SPURDYN_CMAKE_DIR})
configure_package_config_file(cmake/spurdynConfig.cmake.in ${CMAKE_BINARY_DIR}/spurdynConfig.cmake
  INSTALL_DESTINATION ${SPURDYN_CMAKE_DIR})
# 0.x: a minor version may change the interface (so the soname carries it).
write_basic_package_version_file(${CMAKE_BINARY_DIR}/spurdynConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/spurdynConfig.cmake ${CMAKE_BINARY_DIR}/spurdynConfigVersion.cmake
  DESTINATION ${SPURDYN_CMAKE_DIR})
# spurdyn.pc finds its prefix from its own place (${pcfiledir}), so it is
# right for any --prefix given at install time, not only the configured one.
# (Absolute directories given with -DCMAKE_INSTALL_LIBDIR=... stay absolute.)
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(SPURDYN_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
else()
  file(RELATIVE_PATH SPURDYN_PC_UP "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
  string(REGEX REPLACE "/$" "" SPURDYN_PC_UP "${SPURDYN_PC_UP}")
  set(SPURDYN_PC_PREFIX "\${pcfiledir}/${SPURDYN_PC_UP}")
endif()
foreach(d LIBDIR INCLUDEDIR)
  if(IS_ABSOLUTE "${CMAKE_INSTALL_${d}}")
    set(SPURDYN_PC_${d} "${CMAKE_INSTALL_${d}}")
  else()
    set(SPURDYN_PC_${d} "\${prefix}/${CMAKE_INSTALL_${d}}")
  endif()
endforeach()
configure_file(cmake/spurdyn.pc.in ${CMAKE_BINARY_DIR}/spurdyn.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/spurdyn.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
# spurdyn(1) from the help texts of the built executable (scripts/man-page.sh).
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/spurdyn.1
  COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/man-page.sh $<TARGET_FILE:spurdyn> ${CMAKE_BINARY_DIR}/spurdyn.1
  DEPENDS spurdyn ${CMAKE_SOURCE_DIR}/scripts/man-page.sh VERBATIM)
add_custom_target(man ALL DEPENDS ${CMAKE_BINARY_DIR}/spurdyn.1)
install(FILES ${CMAKE_BINARY_DIR}/spurdyn.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
# (The Python module's install rule goes here.)
# ---- end of install block -------------------------------------------------------
# ---- Python module (python/spurdyn over libspurdyn.so, tests/python) --------
# The module is copied into build/python/spurdyn (importable with
# PYTHONPATH=build/python) with a generated _location.py naming the build
# tree's library; the installed copy gets one that finds the library relative
# to its own place (<prefix>/lib/python3/dist-packages/spurdyn, the Debian
# layout). Debian: python3-numpy, python3-pytest, python3-matplotlib (the
# example); scripts/install-deps.sh.
include(GNUInstallDirs)
set(SPURDYN_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Directory (relative to the prefix) the Python module spurdyn is installed in")
file(GLOB SPURDYN_PY_SOURCES CONFIGURE_DEPENDS python/spurdyn/*.py)
foreach(f ${SPURDYN_PY_SOURCES})
  get_filename_component(n ${f} NAME)
  configure_file(${f} ${CMAKE_BINARY_DIR}/python/spurdyn/${n} COPYONLY)
endforeach()
file(RELATIVE_PATH SPURDYN_PY_TO_PREFIX "/p/${SPURDYN_PYTHON_INSTALL_DIR}/spurdyn" "/p")
set(SPURDYN_PY_BUILD_LIBRARY "\"$<TARGET_FILE:spurdyn_shared>\"")
configure_file(python/_location.py.in ${CMAKE_BINARY_DIR}/python/location_build.py.in @ONLY)
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/python/spurdyn/_location.py
     INPUT ${CMAKE_BINARY_DIR}/python/location_build.py.in)
set(SPURDYN_PY_BUILD_LIBRARY "None")
configure_file(python/_location.py.in ${CMAKE_BINARY_DIR}/python/install/_location.py @ONLY)
install(FILES ${SPURDYN_PY_SOURCES} ${CMAKE_BINARY_DIR}/python/install/_location.py
        DESTINATION ${SPURDYN_PYTHON_INSTALL_DIR}/spurdyn)
# tests/test_embed.c also builds results itself (src/output/embed_result.h).
target_include_directories(test_embed PRIVATE src/output)
# tests/test_reproduction.c checks the paper's cases and rules (app/paper).
target_link_libraries(test_reproduction PRIVATE spurdyn_paper)
target_link_libraries(test_paper_variants PRIVATE spurdyn_paper)
target_link_libraries(test_fig8 PRIVATE spurdyn_paper)
if(SPURDYN_PYTHON3)
  set(SPURDYN_PY_ENV "PYTHONPATH=${CMAKE_BINARY_DIR}/python" "PYTHONDONTWRITEBYTECODE=1" "MPLBACKEND=Agg"
      "SPURDYN_CLI=$<TARGET_FILE:spurdyn>" "SPURDYN_BUILD_DIR=${CMAKE_BINARY_DIR}")
  # A sanitizer build: python3 itself is not instrumented, so the runtimes
  # must be loaded first; python's own allocations are no leaks of ours
  # (tests/test_embed.c checks the embed layer's under LeakSanitizer).
  if(CMAKE_C_FLAGS MATCHES "-fsanitize=[a-z,]*address")
    execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan_rt
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    set(preload ${asan_rt})
    if(CMAKE_C_FLAGS MATCHES "-fsanitize=[a-z,]*undefined")
      execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE ubsan_rt
                      OUTPUT_STRIP_TRAILING_WHITESPACE)
      string(APPEND preload ":${ubsan_rt}")
    endif()
    list(APPEND SPURDYN_PY_ENV "LD_PRELOAD=${preload}" "ASAN_OPTIONS=detect_leaks=0")
  endif()
  add_test(NAME python_module
           COMMAND ${SPURDYN_PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/tests/python
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(python_module PROPERTIES ENVIRONMENT "${SPURDYN_PY_ENV}")
endif()
# ---- end of Python module block ---------------------------------------------------
# ---- The layering (scripts/check-layers.py, docs/ARCHITECTURE.md) ------------
# Includes between the files of src/, include/ and app/, and the calls
# between the compiled objects named by layers-objects.txt; the negative
# test plants violations in a copy of the tree (tests/check_layers.sh).
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/layers-objects.txt
     CONTENT "$<JOIN:$<TARGET_OBJECTS:spurdyn_obj>,\n>\n$<JOIN:$<TARGET_OBJECTS:spurdyn_paper>,\n>\n$<JOIN:$<TARGET_OBJECTS:spurdyn>,\n>\n")
if(SPURDYN_PYTHON3)
  add_test(NAME check_layers COMMAND ${SPURDYN_PYTHON3} ${CMAKE_SOURCE_DIR}/scripts/check-layers.py
           --root ${CMAKE_SOURCE_DIR} --objects ${CMAKE_BINARY_DIR}/layers-objects.txt)
  add_test(NAME check_layers_negative COMMAND bash ${CMAKE_SOURCE_DIR}/tests/check_layers.sh ${SPURDYN_PYTHON3}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endif()
# ---- end of layering block -----------------------------------------------------
