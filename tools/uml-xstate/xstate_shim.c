/*
 * xstate_shim: lets Debian's User-Mode Linux 6.1 run on hosts whose XSAVE area is larger than
 * the one it makes room for (AMX: Sapphire Rapids and later Xeons).
 *
 * The problem. UML keeps each guest thread's FPU state in a buffer sized for x87, SSE, AVX and
 * AVX-512 (2696 bytes) and moves it with ptrace(PTRACE_GETREGSET / PTRACE_SETREGSET,
 * NT_X86_XSTATE). The host kernel truncates a short GETREGSET but refuses a SETREGSET that is
 * not exactly its whole XSAVE size (arch/x86/kernel/fpu/regset.c: -EFAULT); with AMX that is
 * 11008 bytes, so the first guest process dies ("userspace - ptrace set fp regs failed,
 * errno = 14") and UML panics. The upstream fix (UML moving to the regset API with the host's
 * size, 2024) is not in Debian 12's UML.
 *
 * What this does (LD_PRELOAD into linux.uml only; orac.sandbox sets it). It wraps ptrace():
 * a NT_X86_XSTATE request whose buffer is shorter than the host's area moves the whole area;
 * a set takes UML's part from UML's buffer and the rest (AMX tile state, which a guest process
 * cannot use without asking the kernel for it) from the tracee as it is. Every other request,
 * and every request on a host whose area fits UML's buffer, passes straight through.
 * tools/uml-xstate/xstate_check.c checks in the guest that threads keep their own AVX-512
 * registers. Hand-written: no library does this.
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <elf.h>
#include <errno.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ptrace.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

#ifndef NT_X86_XSTATE
#define NT_X86_XSTATE 0x202
#endif

#define PROBE_BYTES (64u * 1024u) /* larger than any XSAVE area so far (AMX: 11008 bytes) */

typedef long (*ptrace_fn)(enum __ptrace_request, ...);

static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;
static ptrace_fn real_ptrace;
static size_t host_size; /* the host's XSAVE size; 0 until known */
static unsigned char *scratch;

static ptrace_fn next_ptrace(void)
{
    if (real_ptrace == NULL) {
        real_ptrace = (ptrace_fn)dlsym(RTLD_NEXT, "ptrace");
        if (real_ptrace == NULL) {
            fprintf(stderr, "xstate_shim: no ptrace() to wrap: %s\n", dlerror());
            abort();
        }
    }
    return real_ptrace;
}

/* The host's XSAVE size, read once from a tracee (the kernel shortens iov_len to it). */
static int learn_size(pid_t pid)
{
    if (host_size != 0) {
        return 0;
    }
    if (scratch == NULL) {
        scratch = malloc(PROBE_BYTES);
    }
    if (scratch == NULL) {
        errno = ENOMEM;
        return -1;
    }
    struct iovec iov = { scratch, PROBE_BYTES };
    if (next_ptrace()(PTRACE_GETREGSET, pid, (void *)(uintptr_t)NT_X86_XSTATE, &iov) != 0) {
        return -1;
    }
    host_size = iov.iov_len;
    return 0;
}

static long get_xstate(pid_t pid, struct iovec *iov)
{
    struct iovec whole = { scratch, host_size };
    long rc = next_ptrace()(PTRACE_GETREGSET, pid, (void *)(uintptr_t)NT_X86_XSTATE, &whole);
    if (rc != 0) {
        return rc;
    }
    size_t n = iov->iov_len < whole.iov_len ? iov->iov_len : whole.iov_len;
    memcpy(iov->iov_base, scratch, n);
    iov->iov_len = n;
    return 0;
}

static long set_xstate(pid_t pid, const struct iovec *iov)
{
    struct iovec cur = { scratch, host_size };
    long rc = next_ptrace()(PTRACE_GETREGSET, pid, (void *)(uintptr_t)NT_X86_XSTATE, &cur);
    if (rc != 0) {
        return rc;
    }
    memcpy(scratch, iov->iov_base, iov->iov_len); /* UML's part is UML's */
    struct iovec whole = { scratch, host_size };
    return next_ptrace()(PTRACE_SETREGSET, pid, (void *)(uintptr_t)NT_X86_XSTATE, &whole);
}

long ptrace(enum __ptrace_request request, ...)
{
    va_list ap;
    va_start(ap, request);
    pid_t pid = va_arg(ap, pid_t);
    void *addr = va_arg(ap, void *);
    void *data = va_arg(ap, void *);
    va_end(ap);

    int xstate = (request == PTRACE_GETREGSET || request == PTRACE_SETREGSET) &&
                 (uintptr_t)addr == NT_X86_XSTATE && data != NULL;
    if (!xstate) {
        return next_ptrace()(request, pid, addr, data);
    }
    pthread_mutex_lock(&lock);
    long rc = learn_size(pid);
    struct iovec *iov = data;
    if (rc == 0 && iov->iov_len >= host_size) {
        rc = next_ptrace()(request, pid, addr, data); /* the buffer holds it all: nothing to do */
    } else if (rc == 0) {
        rc = request == PTRACE_GETREGSET ? get_xstate(pid, iov) : set_xstate(pid, iov);
    }
    int saved = errno;
    pthread_mutex_unlock(&lock);
    errno = saved;
    return rc;
}
