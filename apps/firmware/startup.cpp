// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// Bare-metal start of the Cortex-M4F image on QEMU's mps2-an386 (apps/firmware/mps2_an386.ld):
/// vector table, FPU on (CPACR) before any float code, .data/.bss, newlib's semihosting
/// handles, constructors, the command line from the host (SYS_GET_CMDLINE), main, and the exit
/// status back to QEMU (SYS_EXIT_EXTENDED). Any fault ends the run with status 3.

#include <cstdint>

extern "C" {
extern std::uint32_t __data_load, __data_start, __data_end;    // NOLINT: linker symbols
extern std::uint32_t __bss_start__, __bss_end__, __stack_top;  // NOLINT
void initialise_monitor_handles();
void __libc_init_array();
int vpf_fw_main(int argc, char** argv);

void _init() {}  // NOLINT: no crti.o with -nostartfiles; __libc_init_array calls it

void _fini() {}  // NOLINT
}

namespace {

int semihost(int op, void* arg) {
  register int r0 asm("r0") = op;
  register void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

[[noreturn]] void semihost_exit(std::uint32_t code) {
  std::uint32_t block[2] = {0x20026u, code};  // ADP_Stopped_ApplicationExit, status
  for (;;) {
    (void)semihost(0x20, block);  // SYS_EXIT_EXTENDED
  }
}

char g_cmdline[512];  // NOLINT
char* g_argv[8];      // NOLINT

int split_cmdline() {
  struct {
    char* buf;
    int len;
  } block = {g_cmdline, sizeof(g_cmdline)};

  if (semihost(0x15, &block) != 0) {  // SYS_GET_CMDLINE: "image arg1 arg2"
    return 0;
  }
  int argc = 0;
  char* p = g_cmdline;
  while (*p != '\0' && argc < 8) {
    while (*p == ' ') {
      *p++ = '\0';
    }
    if (*p == '\0') {
      break;
    }
    g_argv[argc++] = p;
    while (*p != '\0' && *p != ' ') {
      ++p;
    }
  }
  return argc;
}

}  // namespace

extern "C" [[noreturn]] void vpf_reset() {
  // CP10/CP11 full access: the FPU, before any float instruction
  *reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u) |= (0xFu << 20u);
  asm volatile("dsb\n\tisb" ::: "memory");
  for (std::uint32_t *s = &__data_load, *d = &__data_start; d < &__data_end;) {
    *d++ = *s++;
  }
  for (std::uint32_t* d = &__bss_start__; d < &__bss_end__;) {
    *d++ = 0;
  }
  initialise_monitor_handles();
  __libc_init_array();
  const int argc = split_cmdline();
  semihost_exit(static_cast<std::uint32_t>(vpf_fw_main(argc, g_argv)));
}

extern "C" [[noreturn]] void vpf_fault() {
  semihost_exit(3);
}

extern "C" {
// initial stack pointer, reset, NMI, HardFault, MemManage, BusFault, UsageFault
__attribute__((section(".vectors"), used)) const void* const vpf_vectors[16] = {
    &__stack_top,
    reinterpret_cast<const void*>(&vpf_reset),
    reinterpret_cast<const void*>(&vpf_fault),
    reinterpret_cast<const void*>(&vpf_fault),
    reinterpret_cast<const void*>(&vpf_fault),
    reinterpret_cast<const void*>(&vpf_fault),
    reinterpret_cast<const void*>(&vpf_fault),
};
}
