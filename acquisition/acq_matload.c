/* acq_matload.c - the .mat reader and writer through the module ambkit-mat.so
 * (acq_matload.h): matio and HDF5 are loaded the first time a .mat file is opened. */
#include "acq_matload.h"

#include "amb_module.h"

static const amb_module_spec MAT_SPEC = {
    "mat", "MATLAB .mat files (matio)", ACQ_MAT_MODULE_SYMBOL, ACQ_MAT_MODULE_ABI
};

/* The table, or NULL with diag filled (AMB_EMODULE). */
static const acq_mat_module *mod(amb_diag *diag)
{
    const void *t;
    return amb_module_get(&MAT_SPEC, &t, diag) == AMB_OK ? t : NULL;
}

int acq_matload_open(const char *path, acq_source **out, amb_diag *diag)
{
    const acq_mat_module *m = mod(diag);
    if (!m) {
        *out = NULL;
        return AMB_EMODULE;
    }
    return m->open(path, out, diag);
}

static int ld_open(const char *tmp_path, const acq_writer_spec *spec, const char *ext,
                   void **impl, amb_diag *diag)
{
    const acq_mat_module *m = mod(diag);
    if (!m) {
        *impl = NULL;
        return AMB_EMODULE;
    }
    return m->writer->open(tmp_path, spec, ext, impl, diag);
}

/* The functions below get the impl ld_open made: the module is loaded. */
static int ld_write(void *impl, const acq_block *b, amb_diag *diag)
{
    return mod(NULL)->writer->write(impl, b, diag);
}

static int ld_sync(void *impl, amb_diag *diag)
{
    return mod(NULL)->writer->sync(impl, diag);
}

static int ld_finish(void *impl, amb_diag *diag)
{
    return mod(NULL)->writer->finish(impl, diag);
}

static void ld_discard(void *impl)
{
    mod(NULL)->writer->discard(impl);
}

const acq_writer_backend acq_matload_writer = {
    "mat", ld_open, ld_write, ld_sync, ld_finish, ld_discard
};
