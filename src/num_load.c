/* num_load.c - the commands of ambkit-num.so, for main.c (num_load.h). */
#include "num_load.h"

#include <string.h>

#include "amb_module.h"
#include "num_module.h"

static const amb_module_spec NUM_SPEC = {
    "num", "the numerical commands (BLAS, LAPACK, SuiteSparse, ARPACK, FFTW)",
    NUM_MODULE_SYMBOL, NUM_MODULE_ABI
};

/* The module's table and its row for name into *m, *c: EXIT_DONE or the failure's
 * exit status, printed. */
static int find(const amb_env *env, const char *name, const num_module **m,
                const num_module_cmd **c)
{
    const void *t;
    amb_diag d;
    int rc = amb_module_get(&NUM_SPEC, &t, &d);
    if (rc != AMB_OK)
        return amb_env_fail(env, rc, &d);
    *m = t;
    for (size_t i = 0; i < (*m)->ncmds; i++) {
        if (strcmp((*m)->cmds[i].name, name) == 0) {
            *c = &(*m)->cmds[i];
            return EXIT_DONE;
        }
    }
    amb_diag_init(&d, "ambkit-num.so");
    amb_diag_set(&d, 0, 0, "the module for %s has no command '%s' (another build of ambkit?)",
                 NUM_SPEC.purpose, name);
    return amb_env_fail(env, AMB_EINTERNAL, &d);
}

int num_load_help(const amb_env *env, const char *name, const char **help)
{
    const num_module *m;
    const num_module_cmd *c;
    int status = find(env, name, &m, &c);
    *help = status == EXIT_DONE ? c->help : NULL;
    return status;
}

int num_load_run(const amb_env *env, int argc, char **argv)
{
    const num_module *m;
    const num_module_cmd *c;
    int status = find(env, argv[0], &m, &c);
    if (status != EXIT_DONE)
        return status;
    m->start();
    return c->fn(argc, argv, env);
}
