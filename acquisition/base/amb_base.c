/* amb_base.c - status strings, diagnostics, checked allocation with fault injection. */
#include "amb_base.h"

#include <stdarg.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Fault injection state: see amb_alloc_fail_after(). Tests only. Atomic: stages may
 * allocate from worker threads (ident_match_par.c). */
static _Atomic long fail_after = -1;
static _Atomic long alloc_count = 0;

static int injected_failure(void)
{
    atomic_fetch_add(&alloc_count, 1);
    long f = atomic_load(&fail_after);
    while (f > 0 && !atomic_compare_exchange_weak(&fail_after, &f, f - 1))
        ;
    return f == 0;
}

long amb_alloc_fail_after(long k)
{
    long n = atomic_exchange(&alloc_count, 0);
    atomic_store(&fail_after, k);
    return n;
}

void *amb_alloc(size_t n, size_t size)
{
    if (size != 0 && n > SIZE_MAX / size)
        return NULL;
    if (injected_failure())
        return NULL;
    size_t bytes = n * size;
    return malloc(bytes ? bytes : 1);
}

void *amb_calloc(size_t n, size_t size)
{
    if (size != 0 && n > SIZE_MAX / size)
        return NULL;
    if (injected_failure())
        return NULL;
    if (n == 0 || size == 0)
        return calloc(1, 1);
    return calloc(n, size);
}

void *amb_realloc(void *p, size_t n, size_t size)
{
    if (size != 0 && n > SIZE_MAX / size)
        return NULL;
    if (injected_failure())
        return NULL;
    size_t bytes = n * size;
    return realloc(p, bytes ? bytes : 1);
}

void *amb_free(void *p)
{
    free(p);
    return NULL;
}

char *amb_strdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *c = amb_alloc(n, 1);
    if (c)
        memcpy(c, s, n);
    return c;
}

void amb_diag_init(amb_diag *d, const char *file)
{
    if (!d)
        return;
    memset(d, 0, sizeof *d);
    d->block = -1;
    if (file)
        snprintf(d->file, sizeof d->file, "%s", file);
}

int amb_diag_set(amb_diag *d, long line, long col, const char *fmt, ...)
{
    if (d) {
        va_list ap;
        d->line = line;
        d->col = col;
        va_start(ap, fmt);
        vsnprintf(d->what, sizeof d->what, fmt, ap);
        va_end(ap);
    }
    return AMB_EINPUT;
}

const char *amb_status_str(int rc)
{
    switch (rc) {
    case AMB_OK: return "done";
    case AMB_EOF: return "end of data";
    case AMB_WCOND: return "done with a warning";
    case AMB_ENOMEM: return "out of memory";
    case AMB_EINPUT: return "bad input";
    case AMB_ESINGULAR: return "singular matrix or no convergence";
    case AMB_EIO: return "input/output error";
    case AMB_EINTERNAL: return "internal error";
    case AMB_EMODULE: return "a module of ambkit is missing or broken";
    default: return "unknown status";
    }
}
