/* Memory map of QEMU's mps2-an386 (Arm MPS2 FPGA image AN386: Cortex-M4F),
 * as QEMU models it (hw/arm/mps2.c): 4 MiB SSRAM1 at 0 (code; the vector
 * table is read from address 0 at reset) and 4 MiB SSRAM2/3 at 0x20000000
 * (data, heap, stack). QEMU's -kernel loads every section of the ELF at its
 * load address; startup.c still copies .data and zeroes .bss, as on a chip. */
MEMORY
{
  CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  DATA (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

ENTRY(swp_reset_handler)
__stack_size = 64K;

SECTIONS
{
  .text :
  {
    KEEP(*(.vectors))
    *(.text .text.*)
    *(.rodata .rodata.*)
    KEEP(*(.init)) KEEP(*(.fini))
    . = ALIGN(4);
  } > CODE

  /* C++ static constructors (__libc_init_array runs them). */
  .init_array : ALIGN(4)
  {
    PROVIDE_HIDDEN(__preinit_array_start = .);
    KEEP(*(.preinit_array))
    PROVIDE_HIDDEN(__preinit_array_end = .);
    PROVIDE_HIDDEN(__init_array_start = .);
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    PROVIDE_HIDDEN(__init_array_end = .);
    PROVIDE_HIDDEN(__fini_array_start = .);
    KEEP(*(SORT(.fini_array.*)))
    KEEP(*(.fini_array))
    PROVIDE_HIDDEN(__fini_array_end = .);
  } > CODE

  /* Unwind tables (the toolchain's libstdc++ has them; nothing here throws). */
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > CODE
  .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*) __exidx_end = .; } > CODE

  .data : ALIGN(4)
  {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
  } > DATA AT > CODE
  __data_load = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(4)
  {
    __bss_start = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > DATA

  /* The heap (newlib's _sbrk grows from `end`) up to the stack. */
  . = ALIGN(8);
  end = .;
  PROVIDE(_end = .);
  __stack_top = ORIGIN(DATA) + LENGTH(DATA);
  __stack_limit = __stack_top - __stack_size;
  ASSERT(end <= __stack_limit, "m4bench: data, bss and stack exceed the 4 MiB of SSRAM2/3")
}
