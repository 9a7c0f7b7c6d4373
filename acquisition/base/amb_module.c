/* amb_module.c - find, load (dlopen) and remember the modules of amb_module.h. */
#include "amb_module.h"

#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define MOD_PATH 4096

typedef struct mod_slot {
    const char *name;      /* NULL: free */
    int rc;                /* AMB_OK or AMB_EMODULE */
    const void *table;
    amb_diag diag;         /* the failure */
} mod_slot;

/* The load-once cache (amb_module.h): written under the lock, once per module. */
static pthread_mutex_t mod_lock = PTHREAD_MUTEX_INITIALIZER;
static mod_slot mod_slots[AMB_MODULE_MAX];
static int mod_failed = -1;   /* index of the first failed slot, -1: none */

/* The program's folder into dir; 0 if /proc/self/exe cannot be read. */
static int exe_dir(char *dir, size_t cap)
{
    ssize_t n = readlink("/proc/self/exe", dir, cap - 1);
    if (n <= 0)
        return 0;
    dir[n] = '\0';
    char *slash = strrchr(dir, '/');
    if (!slash)
        return 0;
    *slash = '\0';
    return 1;
}

/* The folders to look in, in order, into dirs[0..1]; how many. */
static int search_dirs(char dirs[2][MOD_PATH], const char **why)
{
    const char *env = getenv("AMBKIT_MODULE_DIR");
    if (env && env[0]) {
        snprintf(dirs[0], MOD_PATH, "%s", env);
        *why = "set by AMBKIT_MODULE_DIR";
        return 1;
    }
    *why = "beside the program, then in ../lib/ambkit from there; AMBKIT_MODULE_DIR names "
           "another folder";
    char exe[MOD_PATH];
    if (!exe_dir(exe, sizeof exe)) {
        snprintf(dirs[0], MOD_PATH, ".");
        return 1;
    }
    snprintf(dirs[0], MOD_PATH, "%s", exe);
    int room = snprintf(dirs[1], MOD_PATH, "%s/../lib/ambkit", exe);
    return room > 0 && room < MOD_PATH ? 2 : 1;
}

/* Open the module file of spec in the first folder that has one; the handle or NULL
 * with d saying what went wrong. */
static void *open_module(const amb_module_spec *spec, char *path, size_t cap, amb_diag *d)
{
    char dirs[2][MOD_PATH];
    const char *why = "";
    int nd = search_dirs(dirs, &why);
    for (int i = 0; i < nd; i++) {
        snprintf(path, cap, "%s/ambkit-%s.so", dirs[i], spec->name);
        if (access(path, F_OK) != 0 && i + 1 < nd)
            continue;   /* not here: the next folder */
        void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
        if (h)
            return h;
        const char *err = dlerror();
        amb_diag_init(d, path);
        amb_diag_set(d, 0, 0, "cannot load the module for %s: %s; looked in %s%s%s (%s)",
                     spec->purpose, err ? err : "unknown error", dirs[0], nd > 1 ? " and " : "",
                     nd > 1 ? dirs[1] : "", why);
        return NULL;
    }
    amb_diag_init(d, spec->name);
    amb_diag_set(d, 0, 0, "no folder to look for the module for %s in", spec->purpose);
    return NULL;
}

/* Load spec into s (under the lock). */
static void load_slot(const amb_module_spec *spec, mod_slot *s)
{
    s->name = spec->name;
    s->rc = AMB_EMODULE;
    char path[MOD_PATH + 64];
    void *h = open_module(spec, path, sizeof path, &s->diag);
    if (!h)
        return;
    dlerror();
    const unsigned *t = dlsym(h, spec->symbol);
    if (!t) {
        const char *err = dlerror();
        amb_diag_init(&s->diag, path);
        amb_diag_set(&s->diag, 0, 0, "the module for %s has no table %s: %s", spec->purpose,
                     spec->symbol, err ? err : "unknown error");
        return;   /* the handle stays open: dlclose of half-checked code gains nothing */
    }
    if (*t != spec->abi) {
        amb_diag_init(&s->diag, path);
        amb_diag_set(&s->diag, 0, 0, "the module for %s is from another build of ambkit "
                     "(table version %u, this program needs %u)", spec->purpose, *t, spec->abi);
        return;
    }
    s->table = t;
    s->rc = AMB_OK;
}

int amb_module_get(const amb_module_spec *spec, const void **table, amb_diag *d)
{
    *table = NULL;
    pthread_mutex_lock(&mod_lock);
    int i = 0;
    while (i < AMB_MODULE_MAX && mod_slots[i].name && strcmp(mod_slots[i].name, spec->name) != 0)
        i++;
    if (i == AMB_MODULE_MAX) {
        pthread_mutex_unlock(&mod_lock);
        amb_diag_init(d, spec->name);
        amb_diag_set(d, 0, 0, "more than %d modules asked for", AMB_MODULE_MAX);
        return AMB_EINTERNAL;
    }
    mod_slot *s = &mod_slots[i];
    if (!s->name) {
        load_slot(spec, s);
        if (s->rc != AMB_OK && mod_failed < 0)
            mod_failed = i;
    }
    int rc = s->rc;
    if (rc == AMB_OK)
        *table = s->table;
    else if (d)
        *d = s->diag;
    pthread_mutex_unlock(&mod_lock);
    return rc;
}

int amb_module_failure(amb_diag *d)
{
    pthread_mutex_lock(&mod_lock);
    int failed = mod_failed >= 0;
    if (failed && d)
        *d = mod_slots[mod_failed].diag;
    pthread_mutex_unlock(&mod_lock);
    return failed;
}
