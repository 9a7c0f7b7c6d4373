/* workers.c - the number of worker threads (workers.h). */
#include "workers.h"

#include <stdlib.h>
#include <unistd.h>

size_t workers_count(size_t want, size_t njobs)
{
    if (!want) {
        long np = sysconf(_SC_NPROCESSORS_ONLN);
        want = np > 0 ? (size_t)np : 1;
    }
    if (want > njobs)
        want = njobs;
    if (want > 8)
        want = 8;
    return want ? want : 1;
}

size_t workers_parse(const char *text)
{
    if (!text)
        return 0;
    char *end;
    unsigned long v = strtoul(text, &end, 10);
    return end != text && *end == 0 && v > 0 ? (size_t)v : 0;
}
