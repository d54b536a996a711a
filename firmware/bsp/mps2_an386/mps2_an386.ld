/* QEMU mps2-an386 (Cortex-M4F): code in ZBT SSRAM1 at 0, data in SSRAM2/3 at 0x20000000.
 * The regions are sized like the flight MCU's budget, not the board's 4 MiB, so an image that
 * links here also fits the flight budget. */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 64K
}
STACK_SIZE = 8K;
INCLUDE sections.ld
