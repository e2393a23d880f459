/* Reset code and vector table of the auvmpc test image (Cortex-M4F on QEMU mps2-an386).
 *
 * At reset: enable the FPU (CPACR, full access to CP10 and CP11) before any floating-point
 * instruction can run, copy .data from its load address, zero .bss, open newlib's semihosting
 * handles, run main() and exit() with its status (semihosting SYS_EXIT, so QEMU's exit status
 * is the image's). Every fault prints its name through semihosting and stops QEMU with a
 * run-time-error exit. No interrupt is enabled: the image is single-threaded and deterministic.
 *
 * Linked with -nostartfiles --specs=rdimon.specs against mps2_an386.ld. */
#include <stdint.h>
#include <stdlib.h>

/* Symbols of mps2_an386.ld. */
extern uint32_t __stack_top__;
extern uint32_t __data_load__;
extern uint32_t __data_start__;
extern uint32_t __data_end__;
extern uint32_t __bss_start__;
extern uint32_t __bss_end__;

extern int main(void);
extern void initialise_monitor_handles(void); /* librdimon */

void Reset_Handler(void);
void NMI_Handler(void);
void HardFault_Handler(void);
void MemManage_Handler(void);
void BusFault_Handler(void);
void UsageFault_Handler(void);
void Default_Handler(void);

#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)

/* Semihosting call (BKPT 0xAB on M-profile): operation in r0, argument in r1. */
static void semihost(uint32_t operation, uint32_t argument)
{
    register uint32_t r0 __asm__("r0") = operation;
    register uint32_t r1 __asm__("r1") = argument;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
}

/* Prints @p what (SYS_WRITE0) and stops QEMU (SYS_EXIT with the reason
 * ADP_Stopped_RunTimeErrorUnknown: QEMU exits with status 1). */
static void fault_stop(const char *what)
{
    semihost(0x04u, (uint32_t)(uintptr_t)what);
    semihost(0x18u, 0x20023u);
    for (;;) {
    }
}

void NMI_Handler(void) { fault_stop("auvmpc image: NMI\n"); }
void HardFault_Handler(void) { fault_stop("auvmpc image: HardFault\n"); }
void MemManage_Handler(void) { fault_stop("auvmpc image: MemManage fault\n"); }
void BusFault_Handler(void) { fault_stop("auvmpc image: BusFault\n"); }
void UsageFault_Handler(void) { fault_stop("auvmpc image: UsageFault\n"); }
void Default_Handler(void) { fault_stop("auvmpc image: unexpected exception\n"); }

/* The core vector table: initial stack pointer, then the handlers (Thumb addresses). */
__attribute__((section(".isr_vector"), used)) const uintptr_t auvmpc_vector_table[16] = {
    (uintptr_t)&__stack_top__,
    (uintptr_t)Reset_Handler,
    (uintptr_t)NMI_Handler,
    (uintptr_t)HardFault_Handler,
    (uintptr_t)MemManage_Handler,
    (uintptr_t)BusFault_Handler,
    (uintptr_t)UsageFault_Handler,
    0u, 0u, 0u, 0u,
    (uintptr_t)Default_Handler, /* SVCall */
    (uintptr_t)Default_Handler, /* DebugMonitor */
    0u,
    (uintptr_t)Default_Handler, /* PendSV */
    (uintptr_t)Default_Handler, /* SysTick */
};

void Reset_Handler(void)
{
    const uint32_t *from = &__data_load__;
    uint32_t *to;
    /* CP10 and CP11 (the FPU) full access, then wait for it to take effect. */
    SCB_CPACR |= (0xFu << 20);
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    for (to = &__data_start__; to < &__data_end__; ++to, ++from) {
        *to = *from;
    }
    for (to = &__bss_start__; to < &__bss_end__; ++to) {
        *to = 0u;
    }
    initialise_monitor_handles();
    exit(main());
}
