# Cortex-M4F firmware image (stub board) and its size report.
add_executable(orac-seat-m4f.elf startup.c port_m4f.c main_seat.c)
target_include_directories(orac-seat-m4f.elf PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(orac-seat-m4f.elf PRIVATE orac_seat_app)
target_link_options(orac-seat-m4f.elf PRIVATE
    -T${CMAKE_CURRENT_SOURCE_DIR}/stm32f4_256k.ld
    -Wl,-Map=${CMAKE_BINARY_DIR}/bin/orac-seat-m4f.map -Wl,--print-memory-usage)
set_target_properties(orac-seat-m4f.elf PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stm32f4_256k.ld)

# `ninja size`: the firmware image, then the core library object by object.
add_custom_target(size ALL
    COMMAND ${ORAC_SIZE_TOOL} $<TARGET_FILE:orac-seat-m4f.elf>
    COMMAND ${ORAC_SIZE_TOOL} -t $<TARGET_FILE:orac_core>
    COMMAND ${ORAC_SIZE_TOOL} -t $<TARGET_FILE:orac_estimators> $<TARGET_FILE:orac_seat_app>
    DEPENDS orac-seat-m4f.elf orac_core orac_estimators orac_seat_app
    COMMENT "Cortex-M4F sizes (text = flash code+const, data = initialised RAM (also in flash), bss = zeroed RAM)"
    VERBATIM)

# The stack alone (co_node on the seat dictionary, no application): `orac bench` sizes it.
add_executable(orac-stack-m4f.elf startup.c port_m4f.c main_stack.c ${PROJECT_SOURCE_DIR}/apps/seat/generated/od_seat.c)
target_include_directories(orac-stack-m4f.elf PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/apps/seat/generated)
target_link_libraries(orac-stack-m4f.elf PRIVATE orac_core)
target_link_options(orac-stack-m4f.elf PRIVATE
    -T${CMAKE_CURRENT_SOURCE_DIR}/stm32f4_256k.ld -Wl,-Map=${CMAKE_BINARY_DIR}/bin/orac-stack-m4f.map)
