/* The BBC micro:bit's nRF51822 (QEMU machine `microbit`): 256K of flash,
   16K of RAM. The other boards in EMBEDDED.md (lm3s6965evb, mps2-an385,
   mps2-an386, mps2-an500) have at least as much at the same addresses, so
   this layout runs on each of them. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 256K
  RAM : ORIGIN = 0x20000000, LENGTH = 16K
}
