/* STM32F405RG: 1 MiB flash at 0x08000000, 128 KiB SRAM1/2 at 0x20000000 (CCM unused).
 * The project's budgets (128 KiB flash: sectors 0-4; 16 KiB static RAM) are checked by
 * tools/adcs_harness/dev/flight_budget.py. */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1024K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}
STACK_SIZE = 8K;
INCLUDE sections.ld
