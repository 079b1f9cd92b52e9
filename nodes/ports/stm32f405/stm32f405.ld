/*
 * STM32F405RG (RM0090 table 5; datasheet): 1 MiB flash, 128 KiB SRAM (SRAM1 112 KiB + SRAM2 16 KiB,
 * contiguous at 0x2000 0000), 64 KiB CCM (unused). Flash sector 0 (16 KiB) holds the vector
 * table, sectors 1-2 (2 x 16 KiB, 0x0800 4000) the parameter store (flash_nv.c), the image starts
 * at sector 3 (0x0800 C000). No heap: nothing is allocated; `end` only satisfies newlib's sbrk stub,
 * and the map file shows no malloc.
 */
ENTRY(Reset_Handler)

MEMORY
{
    VECTORS (rx) : ORIGIN = 0x08000000, LENGTH = 16K
    NVSTORE (r)  : ORIGIN = 0x08004000, LENGTH = 32K
    FLASH (rx)   : ORIGIN = 0x0800C000, LENGTH = 1024K - 48K
    RAM   (rwx)  : ORIGIN = 0x20000000, LENGTH = 128K
}

_stack_size = 16K;
_estack = ORIGIN(RAM) + LENGTH(RAM);

SECTIONS
{
    .isr_vector : { KEEP(*(.isr_vector)) } > VECTORS

    .text :
    {
        *(.text*)
        *(.rodata*)
        . = ALIGN(4);
    } > FLASH

    .ARM.exidx : { *(.ARM.exidx*) } > FLASH

    .data :
    {
        _sdata = .;
        *(.data*)
        . = ALIGN(4);
        _edata = .;
    } > RAM AT > FLASH
    _sidata = LOADADDR(.data);

    .bss (NOLOAD) :
    {
        _sbss = .;
        *(.bss*)
        *(COMMON)
        . = ALIGN(4);
        _ebss = .;
    } > RAM

    end = _ebss;
}

/* the stack grows down from _estack; the worst case measured per image (make firmware) must fit */
ASSERT(_ebss + _stack_size <= _estack, "RAM: static data leaves less than _stack_size for the stack")
