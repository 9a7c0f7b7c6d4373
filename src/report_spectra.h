/* report_spectra.h - the spectra of the logs at one speed (balance runs) on a report page:
 * for each log whose frames all run within 2 % of one speed, a table of every sensor
 * station's full spectrum (`ambkit spectrum --full STATION`: the whirl radii at +-1X and
 * +-2X, the strongest line outside DC's main lobe and DC, averaged over the frames) and
 * the full-spectrum picture of each station (`ambkit plot fullspectrum`). Logs not at one
 * speed (run-ups) are left out. src/ only. */
#ifndef REPORT_SPECTRA_H
#define REPORT_SPECTRA_H

#include <stddef.h>

#include "amb_env.h"
#include "report_page.h"

/* The section "Spectra of the logs at one speed" for logs[0..nlog-1] (with the rig rigp)
 * into pg's body; what cannot be drawn goes to its warnings. */
void report_spectra(report_page *pg, const char *rigp, const char *const *logs, size_t nlog,
                    const amb_env *env);

#endif
