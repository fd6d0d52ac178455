/* The least a Cortex-M4 program needs before main on QEMU's mps2-an386: a vector table (initial stack
 * pointer and reset handler), the FPU switched on (the float kernel is built for the hard-float ABI), .bss
 * cleared, and an exit through semihosting so that QEMU returns main's status. */
#include <stdint.h>
#include <string.h>

extern uint32_t __stack_top, __bss_start__, __bss_end__;
int main(void);
void lpvfe_reset_handler(void);
extern void _exit(int status); /* newlib's, over semihosting (rdimon) */
extern void initialise_monitor_handles(void);

__attribute__((section(".vectors"), used)) static const void *const vectors[2] = {&__stack_top, (void *)lpvfe_reset_handler};

void lpvfe_reset_handler(void)
{
  volatile uint32_t *const cpacr = (volatile uint32_t *)0xE000ED88u;
  *cpacr |= 0xFu << 20; /* CP10 and CP11: full access to the FPU */
  __asm volatile("dsb\n isb");
  memset(&__bss_start__, 0, (size_t)((char *)&__bss_end__ - (char *)&__bss_start__));
  initialise_monitor_handles();
  _exit(main());
}
