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
