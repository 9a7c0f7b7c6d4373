/* acq_matload.h - the .mat reader and writer as the rest of acquisition/ calls them: a
 * loader (acq_matload.c) over the module ambkit-mat.so, which holds acq_mat.c and
 * acq_mat_writer.c over matio (and so HDF5), loaded the first time a .mat file is read
 * or written (amb_module.h). A module that cannot be loaded: AMB_EMODULE with the diag
 * saying which file, where it was looked for and dlerror's text. */
#ifndef ACQ_MATLOAD_H
#define ACQ_MATLOAD_H

#include "acq_source.h"
#include "acq_writer.h"

#ifdef __cplusplus
extern "C" {
#endif

#define ACQ_MAT_MODULE_ABI 1u
#define ACQ_MAT_MODULE_SYMBOL "ambkit_mat_module"

/* The table ambkit-mat.so exports (acq_mat_module.c). */
typedef struct acq_mat_module {
    unsigned abi;   /* ACQ_MAT_MODULE_ABI */
    int (*open)(const char *path, acq_source **out, amb_diag *diag);   /* acq_mat_open */
    const acq_writer_backend *writer;                                 /* acq_mat_writer */
} acq_mat_module;

/* acq_mat_open through the module. */
int acq_matload_open(const char *path, acq_source **out, amb_diag *diag);
/* acq_mat_writer through the module (its open loads it). */
extern const acq_writer_backend acq_matload_writer;

#ifdef __cplusplus
}
#endif
#endif
