/* amb_env.c - turning stage status codes into messages and exit statuses. */
#include "amb_env.h"

#include <stdarg.h>

#include "amb_module.h"

int amb_env_fail(const amb_env *env, int rc, const amb_diag *d)
{
    FILE *e = env->err;
    amb_diag md;
    if (rc == AMB_EMODULE && amb_module_failure(&md)) {
        d = &md;   /* the canvas has no diag: the loader remembers what failed */
        rc = AMB_EINPUT;
    }
    fprintf(e, "%s: ", env->argv0);
    if (d && d->file[0]) {
        fprintf(e, "%s", d->file);
        if (d->block >= 0)
            fprintf(e, ": block %ld", d->block);
        else if (d->line > 0) {
            fprintf(e, ":%ld", d->line);
            if (d->col > 0)
                fprintf(e, ":%ld", d->col);
        }
        fprintf(e, ": ");
    }
    if (d && d->what[0])
        fprintf(e, "%s\n", d->what);
    else
        fprintf(e, "%s\n", amb_status_str(rc));
    if (rc == AMB_EINPUT || rc == AMB_EIO)
        return EXIT_INPUT;
    return EXIT_INTERNAL;
}

int amb_env_usage(const amb_env *env, const char *cmd, const char *fmt, ...)
{
    va_list ap;
    fprintf(env->err, "%s %s: ", env->argv0, cmd);
    va_start(ap, fmt);
    vfprintf(env->err, fmt, ap);
    va_end(ap);
    fprintf(env->err, "\nTry '%s %s --help'.\n", env->argv0, cmd);
    return EXIT_USAGE;
}
