/* cmd_report.c - `ambkit report identify|balance ... -o report.html`: one self-contained
 * HTML page per job (report_page.h), from the identify or balance command's own code. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "amb_module.h"
#include "commands.h"
#include "qty.h"
#include "report_page.h"

const char cmd_report_help[] =
    "usage: ambkit report identify RIG RUN... -o PAGE.html [--force] [identify options]\n"
    "       ambkit report balance (RIG --ref ... --trial ... --speeds ... | --problem F)\n"
    "                             -o PAGE.html [--force] [balance options]\n"
    "\n"
    "One page per job: a single self-contained HTML file that opens offline in any\n"
    "browser and prints on A4 (its own print style): the exact command line, ambkit's\n"
    "version and the time, the input files with their sizes and SHA-256 checksums (to\n"
    "tell later which logs the numbers came from), the results as tables, the picture\n"
    "(embedded as PNG), the warnings, and the command's full text report.\n"
    "\n"
    "  identify  takes the arguments of 'ambkit identify' (see 'ambkit help identify');\n"
    "            the picture is the one of 'ambkit plot ident': ke against kp per axis\n"
    "            with the fitted line ke = kp ki - ks and its 95 % band, and each run's\n"
    "            measured 1X against the model's with the identified values.\n"
    "  balance   takes the arguments of 'ambkit balance' (see 'ambkit help balance');\n"
    "            the picture is the one of 'ambkit plot balance'; with rig logs, the\n"
    "            reference run's logs (each at one speed) get their spectra too: per\n"
    "            log a table of each station's full spectrum (+-1X, +-2X, the peak, DC)\n"
    "            and its 'ambkit plot fullspectrum' picture.\n"
    "\n"
    QTY_SPEED_HELP "\n"
    "options:\n"
    "  -o, --output PAGE.html  the page to write (required)\n"
    "  -f, --force             replace an existing page\n"
    "  -h, --help              this text\n"
    "\n"
    "examples:\n"
    "  ambkit report identify samples/bath-rig.yaml samples/runup-kp12400.amb \\\n"
    "      samples/runup-kp15900.amb samples/runup-kp18400.amb -o /tmp/identify.html --force\n"
    "  ambkit report balance samples/bath-rig.yaml \\\n"
    "      --ref samples/balance-ref-2000rpm.amb,samples/balance-ref-2400rpm.amb \\\n"
    "      --trial disk1=7g@0:samples/balance-trial1-2000rpm.amb,samples/balance-trial1-2400rpm.amb \\\n"
    "      --trial disk2=7g@15:samples/balance-trial2-2000rpm.amb,samples/balance-trial2-2400rpm.amb \\\n"
    "      --trial disk3=7g@30:samples/balance-trial3-2000rpm.amb,samples/balance-trial3-2400rpm.amb \\\n"
    "      --speeds 2000rpm,2400rpm -o /tmp/balance.html --force\n";

/* Take -o/--output and --force out of argv (the rest is the command's); -1 if fine,
 * else the exit status. --force stays: it means the same to both commands. */
static int own_options(int *argc, char **argv, const char **out, int *force,
                       const amb_env *env)
{
    int n = 0;
    for (int i = 0; i < *argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-o") || !strcmp(a, "--output")) {
            if (i + 1 == *argc)
                return amb_env_usage(env, "report", "%s needs a file name", a);
            *out = argv[++i];
            continue;
        }
        if (!strncmp(a, "--output=", 9)) {
            *out = a + 9;
            continue;
        }
        if (!strcmp(a, "--force") || !strcmp(a, "-f"))
            *force = 1;
        if (!strcmp(a, "--json"))
            return amb_env_usage(env, "report", "--json: the page is the report; run the "
                                 "command itself for its JSON document");
        argv[n++] = argv[i];
    }
    *argc = n;
    argv[n] = NULL;
    return -1;
}

int cmd_report(int argc, char **argv, const amb_env *env)
{
    if (argc < 2 || (strcmp(argv[1], "identify") && strcmp(argv[1], "balance")))
        return amb_env_usage(env, "report", argc < 2 ? "expected a KIND: identify or balance"
                             : "'%s' is not a KIND; expected identify or balance", argv[1]);
    int full_argc = argc;
    char **full = malloc((size_t)(argc + 2) * sizeof *full), **cmd = malloc((size_t)argc * sizeof *cmd);
    if (!full || !cmd) {
        free(full);
        free(cmd);
        return EXIT_INTERNAL;
    }
    full[0] = (char *)env->argv0;   /* the command line as typed, for the page */
    memcpy(full + 1, argv, (size_t)argc * sizeof *argv);
    int n = argc - 1, force = 0, status;
    memcpy(cmd, argv + 1, (size_t)n * sizeof *cmd);
    const char *out = NULL;
    struct stat sb;
    report_page pg;
    memset(&pg, 0, sizeof pg);
    if ((status = own_options(&n, cmd, &out, &force, env)) >= 0)
        goto done;
    if (!out) {
        status = amb_env_usage(env, "report", "expected -o PAGE.html");
        goto done;
    }
    if (!force && stat(out, &sb) == 0) {
        amb_diag d;
        amb_diag_init(&d, out);
        amb_diag_set(&d, 0, 0, "exists; use --force to replace it");
        status = amb_env_fail(env, AMB_EINPUT, &d);
        goto done;
    }
    if (report_page_init(&pg, out) != 0) {
        status = amb_env_fail(env, AMB_ENOMEM, NULL);
        goto done;
    }
    int ident = !strcmp(cmd[0], "identify");
    status = ident ? report_identify(n, cmd, &pg, env) : report_balance(n, cmd, &pg, env);
    fflush(pg.err);
    if (pg.err_s && pg.err_n)      /* the command's messages also where the user sees them */
        fwrite(pg.err_s, 1, pg.err_n, env->err);
    amb_diag md;   /* a module is missing: no page without its pictures */
    if (status == EXIT_DONE && amb_module_failure(&md))
        status = pg.err_s && strstr(pg.err_s, md.what) ? EXIT_INPUT   /* said above */
                                                       : amb_env_fail(env, AMB_EMODULE, NULL);
    if (status == EXIT_DONE) {
        if (report_page_write(&pg, out, ident ? "ambkit identify: ki and ks of the magnetic "
                              "bearings" : "ambkit balance: influence-coefficient balancing",
                              full_argc + 1, full) != 0) {
            amb_diag d;
            amb_diag_init(&d, out);
            amb_diag_set(&d, 0, 0, "cannot write the page");
            status = amb_env_fail(env, AMB_EIO, &d);
        } else {
            stat(out, &sb);
            fprintf(env->out, "report  %s (%lld bytes, %zu input files)\n", out,
                    (long long)sb.st_size, pg.ninput);
        }
    }
    remove(pg.png);
done:
    report_page_release(&pg);
    free(full);
    free(cmd);
    return status;
}
