/* Semihosting output and exit (startup.c). */
#ifndef SEMIHOSTING_H
#define SEMIHOSTING_H
void semihosting_write0(const char *s);
__attribute__((noreturn)) void semihosting_exit(int status);
#endif
