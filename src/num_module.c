/* num_module.c - the table of ambkit-num.so (num_module.h): its commands, the code
 * under them linked into the module, every symbol hidden but the table. */
#include "num_module.h"

#include "zdense.h"

/* One BLAS thread, OpenBLAS's idle pool ended (zdense.h): the module brings OpenBLAS. */
static void start(void)
{
    zdense_blas_serial();
}

#define ROW(text, name) { text, cmd_##name, cmd_##name##_help }
static const num_module_cmd cmds[] = {
    ROW("balance", balance),
    ROW("sync", sync),
    ROW("critical", critical),
    ROW("spectrum", spectrum),
    ROW("identify", identify),
    ROW("acquire", acquire),
    ROW("modes", modes),
    ROW("campbell", campbell),
    ROW("critical-map", critical_map),
    ROW("simulate", simulate),
    ROW("plot", plot),
    ROW("stability", stability),
    ROW("response", response),
    ROW("report", report),
};

/* The module's one exported symbol (it is built with -fvisibility=hidden). */
__attribute__((visibility("default"))) extern const num_module ambkit_num_module;
const num_module ambkit_num_module = {
    NUM_MODULE_ABI, start, sizeof cmds / sizeof cmds[0], cmds
};
