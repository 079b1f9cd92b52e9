# ORAC node firmware: the portable core, the applications and the ports.
#
#   host:       cmake -S nodes -B build/host -G Ninja && ninja -C build/host && ctest --test-dir build/host
#   Cortex-M4F: cmake -S nodes -B build/m4f -G Ninja -DCMAKE_TOOLCHAIN_FILE=nodes/ports/cortex-m4f/toolchain.cmake
#               ninja -C build/m4f            (prints text/data/bss; `ninja -C build/m4f size` again)
cmake_minimum_required(VERSION 3.20)

# The documented command runs from the repository root with a root-relative
# toolchain path (nodes/ports/...); CMake would look for it relative to the
# build and source directories only.
if(DEFINED CMAKE_TOOLCHAIN_FILE AND NOT IS_ABSOLUTE "${CMAKE_TOOLCHAIN_FILE}"
   AND NOT EXISTS "${CMAKE_BINARY_DIR}/${CMAKE_TOOLCHAIN_FILE}"
   AND NOT EXISTS "${CMAKE_SOURCE_DIR}/${CMAKE_TOOLCHAIN_FILE}")
  get_filename_component(ORAC_TOOLCHAIN "${CMAKE_SOURCE_DIR}/../${CMAKE_TOOLCHAIN_FILE}" ABSOLUTE)
  if(EXISTS "${ORAC_TOOLCHAIN}")
    set(CMAKE_TOOLCHAIN_FILE "${ORAC_TOOLCHAIN}" CACHE FILEPATH "Toolchain file" FORCE)
  endif()
endif()

project(orac_nodes LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

if(CMAKE_CROSSCOMPILING)
  set(ORAC_HOST OFF)
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE MinSizeRel CACHE STRING "Build type" FORCE)
  endif()
else()
  set(ORAC_HOST ON)
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Debug CACHE STRING "Build type" FORCE)
  endif()
endif()

option(ORAC_SANITIZE "Build host code with AddressSanitizer and UndefinedBehaviorSanitizer" ${ORAC_HOST})

# Warnings as errors everywhere; doubles are allowed only where written explicitly.
set(ORAC_WARNINGS
    -Wall -Wextra -Werror -pedantic -Wdouble-promotion -Wswitch-enum -Wshadow
    -Wstrict-prototypes -Wmissing-prototypes -Wcast-qual -Wformat=2 -Wundef)
add_compile_options(${ORAC_WARNINGS})

# Sanitizers (host): the ctest executables get ASan + UBSan. The bin/ executables get UBSan
# only by default, because they must also run under User-Mode Linux (DESIGN.md §9), where
# ASan cannot map its shadow memory ("Shadow memory range interleaves with an existing
# memory mapping"); ORAC_SANITIZE_ADDRESS_EXECUTABLES=ON adds ASan to them on a native vcan host.
option(ORAC_SANITIZE_ADDRESS_EXECUTABLES "Also build bin/ executables with ASan (not usable under UML)" OFF)
set(ORAC_SANITIZE_FULL -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
set(ORAC_SANITIZE_UB -fsanitize=undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
if(ORAC_HOST AND ORAC_SANITIZE)
  if(ORAC_SANITIZE_ADDRESS_EXECUTABLES)
    set(ORAC_SANITIZE_BIN ${ORAC_SANITIZE_FULL})
  else()
    set(ORAC_SANITIZE_BIN ${ORAC_SANITIZE_UB})
  endif()
  set(ORAC_SANITIZE_TEST ${ORAC_SANITIZE_FULL})
else()
  set(ORAC_SANITIZE_BIN "")
  set(ORAC_SANITIZE_TEST "")
endif()

# --- libraries, built once per sanitizer variant: "" for bin/ and firmware, "_test" for ctest ---
function(orac_libraries variant)
  set(flags ${ARGN})
  # portable core: CiA 301 slave stack (no port, no vendor header)
  add_library(orac_core${variant} STATIC
      core/co_od.c
      core/co_nmt.c
      core/co_heartbeat.c
      core/co_sdo_server.c
      core/co_sync.c
      core/co_tpdo.c
      core/co_node.c)
  target_include_directories(orac_core${variant} PUBLIC core)

  add_library(orac_estimators${variant} STATIC core/estimators/kalman_differentiator.c)
  target_include_directories(orac_estimators${variant} PUBLIC core)

  # seat application (portable) on its generated dictionary
  add_library(orac_seat_app${variant} STATIC apps/seat/seat_app.c apps/seat/generated/od_seat.c)
  target_include_directories(orac_seat_app${variant} PUBLIC apps/seat apps/seat/generated)
  target_link_libraries(orac_seat_app${variant} PUBLIC orac_core${variant} orac_estimators${variant})

  set(targets orac_core${variant} orac_estimators${variant} orac_seat_app${variant})
  if(ORAC_HOST)
    add_library(orac_port_host${variant} STATIC
        ports/host/host_can.c
        ports/host/host_loop.c
        ports/host/host_nv.c
        ports/host/host_port.c
        ports/host/host_stimulus.c)
    target_include_directories(orac_port_host${variant} PUBLIC ports/host)
    target_link_libraries(orac_port_host${variant} PUBLIC orac_core${variant})
    # POSIX/Linux APIs (sockets, poll, clock_gettime) in the host port only
    target_compile_definitions(orac_port_host${variant} PRIVATE _GNU_SOURCE)
    list(APPEND targets orac_port_host${variant})
  endif()
  if(flags)
    foreach(target IN LISTS targets)
      target_compile_options(${target} PUBLIC ${flags})
      target_link_options(${target} PUBLIC ${flags})
    endforeach()
  endif()
endfunction()

orac_libraries("" ${ORAC_SANITIZE_BIN})

if(ORAC_HOST)
  orac_libraries(_test ${ORAC_SANITIZE_TEST})

  add_executable(orac-node-seat apps/seat/main_host.c)
  target_link_libraries(orac-node-seat PRIVATE orac_seat_app orac_port_host)

  add_executable(orac-seat-filter apps/seat/seat_filter_tool.c)
  target_link_libraries(orac-seat-filter PRIVATE orac_estimators m)

  enable_testing()
  add_subdirectory(tests)
else()
  add_subdirectory(ports/cortex-m4f)
endif()
