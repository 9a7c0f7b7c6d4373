/* bal_cli.c - small helpers of the balance command (bal_cli.h). */
#include "bal_cli.h"

#include <stdlib.h>
#include <string.h>

void *bal_cli_xcalloc(size_t n, size_t size)
{
    void *p = calloc(n ? n : 1, size);
    if (!p) {
        fprintf(stderr, "ambkit: out of memory\n");
        exit(EXIT_INTERNAL);
    }
    return p;
}

size_t bal_cli_split_list(char *s, char **item, size_t max)
{
    size_t n = 0;
    for (char *tok = strtok(s, ","); tok && n < max; tok = strtok(NULL, ","))
        item[n++] = tok;
    return n;
}

int bal_cli_bad_option(const amb_env *env, const char *opt, const char *fmt, const char *what)
{
    fprintf(env->err, "%s balance: %s: ", env->argv0, opt);
    fprintf(env->err, fmt, what);
    fprintf(env->err, "\n");
    return EXIT_INPUT;
}
