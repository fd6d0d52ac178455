/* Runs the generated estimator on the samples of m4_inputs.h (written by the test) on an emulated
 * Cortex-M4 and prints, over semihosting, every alpha_hat as its float's bits (so the host compares them
 * exactly) and the cost of a step counted with SysTick (docs/embedded.md, "Instructions per step").
 *
 * The count: with `-icount shift=0` QEMU advances its virtual clock by 1 ns per instruction, and SysTick
 * counts the 25 MHz processor clock of that virtual time. Ticks are turned into instructions by a loop of
 * known length timed the same way, so the figure does not rest on QEMU's clock rates. It is an instruction
 * count on an emulator, not cycles on silicon (no wait states, no pipeline). */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "lpvfe_observer.h"
#include "m4_inputs.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)

static uint32_t ticks_between(uint32_t before, uint32_t after) { return (before - after) & 0xFFFFFFu; } /* counts down */

/* 2 x iterations instructions (subs, bne), plus a handful to enter */
static uint32_t known_loop_ticks(uint32_t iterations)
{
  uint32_t before = SYST_CVR, after;
  __asm volatile("1: subs %0, %0, #1\n bne 1b" : "+r"(iterations) : : "cc");
  after = SYST_CVR;
  return ticks_between(before, after);
}

static lpvfe_observer observer;

int main(void)
{
  lpvfe_observer_input in;
  lpvfe_observer_output out;
  uint64_t step_ticks = 0;
  uint32_t k, calibration_ticks, empty_ticks = 0;
  SYST_RVR = 0xFFFFFFu;
  SYST_CVR = 0u;
  SYST_CSR = 5u; /* enabled, processor clock, no interrupt */
  calibration_ticks = known_loop_ticks(1000000u);
  for (k = 0; k < 1000u; ++k) {
    const uint32_t before = SYST_CVR;
    empty_ticks += ticks_between(before, SYST_CVR);
  }
  memset(&in, 0, sizeof in);
  lpvfe_observer_init(&observer);
  for (k = 0; k < LPVFE_M4_SAMPLES; ++k) {
    uint32_t before, after, bits;
    in.z_def = lpvfe_m4_inputs[k][0];
    in.zs_ddot = lpvfe_m4_inputs[k][1];
    in.d_c = lpvfe_m4_inputs[k][2];
    before = SYST_CVR;
    lpvfe_observer_step(&observer, &in, &out);
    after = SYST_CVR;
    step_ticks += ticks_between(before, after);
    memcpy(&bits, &out.alpha_hat, sizeof bits);
    printf("alpha %lu %08lx %d\n", (unsigned long)k, (unsigned long)bits, (int)out.verdict);
  }
  /* per-step ticks without the two reads, and instructions per tick from the known loop */
  printf("ticks %llu empty %lu/1000 calibration %lu/2000000 samples %lu\n", (unsigned long long)step_ticks,
         (unsigned long)empty_ticks, (unsigned long)calibration_ticks, (unsigned long)LPVFE_M4_SAMPLES);
  return 0;
}
