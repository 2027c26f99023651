/* QEMU's mps2-an386 (Cortex-M4F, Arm AN386 FPGA image): ZBT SSRAM1 at 0x0 holds the code (the
   board boots from it, so it plays the part of flash), ZBT SSRAM2&3 at 0x2000_0000 is the data
   RAM; 4 MiB each. cortex-m-rt places the stack at the top of RAM, growing down. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
