/* ARM semihosting: the program asks the debugger (here QEMU, started with
 * `-semihosting-config enable=on`) to do I/O for it by executing `bkpt 0xAB`
 * with an operation number in r0 and an argument in r1.  Only the three
 * operations the firmware needs are wrapped. */
#ifndef PNC_SEMIHOST_H
#define PNC_SEMIHOST_H

/* Write a NUL-terminated string to the host's console (SYS_WRITE0). */
void semihost_write0(const char *text);

/* Write one character to the host's console (SYS_WRITEC). */
void semihost_writec(char c);

/* End the program (SYS_EXIT).  Status 0 reports ADP_Stopped_ApplicationExit,
 * which makes QEMU exit with status 0; any other status is passed to QEMU as
 * the exit code via SYS_EXIT_EXTENDED.  Never returns. */
void semihost_exit(int status) __attribute__((noreturn));

#endif
