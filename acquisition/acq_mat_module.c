/* acq_mat_module.c - the one exported symbol of the module ambkit-mat.so (built with
 * -fvisibility=hidden): the table acq_matload.c fetches. */
#include "acq_mat.h"
#include "acq_matload.h"

__attribute__((visibility("default"))) extern const acq_mat_module ambkit_mat_module;
const acq_mat_module ambkit_mat_module = {
    .abi = ACQ_MAT_MODULE_ABI,
    .open = acq_mat_open,
    .writer = &acq_mat_writer,
};
