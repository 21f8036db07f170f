/* stub.ld: how demo.exe is laid out, as exe packers do it. Its first section is the packed
 * player's memory, uninitialised (no bytes in the file), at the very addresses the player was
 * linked for: the loader reserves them with the exe itself, so they cannot be taken. The
 * stub's code, its constants and the packed data follow in one section, then the imports. */
SECTIONS
{
  . = SIZEOF_HEADERS;
  . = ALIGN(__section_alignment__);
  .bss __image_base__ + __section_alignment__ :
  {
    KEEP (*(.bss$image))    /* packed.win*.c: .space of the player's image */
  }
  .text BLOCK(__section_alignment__) :
  {
    *(.text) *(SORT(.text$*)) *(.text.*)
    *(.rdata) *(SORT(.rdata$*)) *(.data) *(SORT(.data$*)) *(.bss) *(COMMON)
  }
  .idata BLOCK(__section_alignment__) :
  {
    KEEP (SORT(*)(.idata$2))
    KEEP (SORT(*)(.idata$3))
    LONG (0); LONG (0); LONG (0); LONG (0); LONG (0);
    KEEP (SORT(*)(.idata$4))
    __IAT_start__ = .;
    KEEP (SORT(*)(.idata$5))
    __IAT_end__ = .;
    KEEP (SORT(*)(.idata$6))
    KEEP (SORT(*)(.idata$7))
  }
  /DISCARD/ : { *(.debug*) *(.drectve) *(.note.GNU-stack) *(.eh_frame*) *(.pdata*) *(.xdata*) *(.gnu.lto_*) }
}
