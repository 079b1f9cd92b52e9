# C unit tests (ctest), linked with the ASan+UBSan library variant (*_test).
# Each test is one executable on the fake port: no sockets.
function(orac_test name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME ${name} COMMAND ${name})
endfunction()

orac_test(test_kalman_differentiator orac_estimators_test m)
orac_test(test_protocol orac_seat_app_test m)
orac_test(test_stimulus orac_port_host_test)
orac_test(test_boat_conditioning orac_estimators_test m)
orac_test(test_heart_beat orac_estimators_test m)
orac_test(test_vectors orac_seat_app_test m)
orac_test(test_robustness orac_seat_app_test m)

# Fuzz targets for the SDO and PDO parsers. With gcc: a random-input driver, run by ctest under
# ASan + UBSan. With clang and -DORAC_FUZZ=ON: coverage-guided libFuzzer executables
# (build/fuzz/tests/fuzz_sdo -max_total_time=60), see nodes/README.md.
foreach(target sdo pdo)
  if(ORAC_FUZZ)
    add_executable(fuzz_${target} fuzz/fuzz_${target}.c)
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${target} PRIVATE orac_seat_app_test m)
    target_include_directories(fuzz_${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  else()
    add_executable(fuzz_${target}_random fuzz/fuzz_${target}.c fuzz/fuzz_main.c)
    target_link_libraries(fuzz_${target}_random PRIVATE orac_seat_app_test m)
    target_include_directories(fuzz_${target}_random PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    set_target_properties(fuzz_${target}_random PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    add_test(NAME fuzz_${target}_random COMMAND fuzz_${target}_random --runs 20000)
  endif()
endforeach()

# Unsanitised -O2 build of the stack for instruction counts (orac bench, callgrind).
list(TRANSFORM ORAC_CORE_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/ OUTPUT_VARIABLE bench_core_sources)
add_executable(orac-bench-frames bench_frames.c ${bench_core_sources} ${PROJECT_SOURCE_DIR}/apps/seat/generated/od_seat.c)
target_include_directories(orac-bench-frames PRIVATE ${PROJECT_SOURCE_DIR}/core ${PROJECT_SOURCE_DIR}/apps/seat/generated)
target_compile_options(orac-bench-frames PRIVATE -O2)
orac_test(test_oarangle orac_oarangle_app_test m)

# The bxCAN driver of the STM32F405 board against a register-level model of the peripheral.
add_executable(test_bxcan test_bxcan.c bxcan_model.c ${PROJECT_SOURCE_DIR}/ports/stm32f405/bxcan.c)
target_compile_definitions(test_bxcan PRIVATE REG_MODEL)
target_include_directories(test_bxcan PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/ports/stm32f405
                           ${PROJECT_SOURCE_DIR}/core)
target_compile_options(test_bxcan PRIVATE ${ORAC_SANITIZE_TEST})
target_link_options(test_bxcan PRIVATE ${ORAC_SANITIZE_TEST})
set_target_properties(test_bxcan PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_test(NAME test_bxcan COMMAND test_bxcan)

# The pulse input-capture driver (heart-rate beats, impeller pulses) against a timer register model.
add_executable(test_pulse_capture test_pulse_capture.c tim_model.c ${PROJECT_SOURCE_DIR}/ports/stm32f405/pulse_capture.c)
target_compile_definitions(test_pulse_capture PRIVATE REG_MODEL)
target_include_directories(test_pulse_capture PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/ports/stm32f405
                           ${PROJECT_SOURCE_DIR}/core)
target_compile_options(test_pulse_capture PRIVATE ${ORAC_SANITIZE_TEST})
target_link_options(test_pulse_capture PRIVATE ${ORAC_SANITIZE_TEST})
set_target_properties(test_pulse_capture PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_test(NAME test_pulse_capture COMMAND test_pulse_capture)

# The ADS1220 bridge-ADC driver (oarlock, stretcher) against a register model of SPI1 and the converter.
add_executable(test_ads1220 test_ads1220.c ads1220_model.c ${PROJECT_SOURCE_DIR}/ports/stm32f405/ads1220.c)
target_compile_definitions(test_ads1220 PRIVATE REG_MODEL)
target_include_directories(test_ads1220 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/ports/stm32f405
                           ${PROJECT_SOURCE_DIR}/core)
target_compile_options(test_ads1220 PRIVATE ${ORAC_SANITIZE_TEST})
target_link_options(test_ads1220 PRIVATE ${ORAC_SANITIZE_TEST})
set_target_properties(test_ads1220 PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_test(NAME test_ads1220 COMMAND test_ads1220)
