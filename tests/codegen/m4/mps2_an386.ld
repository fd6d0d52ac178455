/* Memory map of QEMU's mps2-an386 (a Cortex-M4 on the MPS2 board, ARM AN386): 4 MB of code SRAM at 0, 4 MB of
 * data SRAM at 0x20000000. QEMU loads the ELF's segments where they are linked, so .data needs no copy from
 * flash: the harness runs as a program, not as a flashed image (docs/embedded.md, "Instructions per step"). */
MEMORY {
  CODE (rx) : ORIGIN = 0x00000000, LENGTH = 4M
  RAM (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
ENTRY(lpvfe_reset_handler)
SECTIONS {
  .vectors : { KEEP(*(.vectors)) } > CODE
  .text : { *(.text*) *(.rodata*) KEEP(*(.init)) KEEP(*(.fini)) } > CODE
  .ARM.exidx : { *(.ARM.exidx*) } > CODE
  .data : { *(.data*) } > RAM
  .bss (NOLOAD) : { __bss_start__ = .; *(.bss*) *(COMMON) __bss_end__ = .; } > RAM
  end = .;  /* newlib's heap starts here */
  __stack_top = ORIGIN(RAM) + LENGTH(RAM);
}
