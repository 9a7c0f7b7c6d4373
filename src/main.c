/* main.c - ambkit's entry point: one table of subcommands, git style. */
#include <stdio.h>
#include <string.h>

#include "ambkit_version.h"
#include "commands.h"
#include "num_load.h"

static const struct cmd {
    const char *name;
    const char *summary;
    cmd_fn fn;
    const char *help;
} cmds[] = {
    /* rows: { "name", "one-line summary", cmd_name, cmd_name_help }, or NULL, NULL for a
     * command of the numerics module (num_module.c's table, loaded when it is asked for:
     * the program itself needs no numerical library) */
    { "rig", "check a rig description and show what it describes", cmd_rig, cmd_rig_help },
    { "info", "what a rig log holds: channels, ranges, rate, revolutions, speed", cmd_info, cmd_info_help },
    { "convert", "convert a rig log between CSV, .mat and .amb", cmd_convert, cmd_convert_help },
    { "balance", "influence-coefficient balancing corrections, plane ranking, holes", NULL, NULL },
    { "sync", "synchronous 1X/nX vectors per revolution: amplitude-phase-time table", NULL, NULL },
    { "critical", "critical speeds, amplification factors and separation margins of a run", NULL, NULL },
    { "spectrum", "short-time spectra of a channel (waterfall data) with order lines", NULL, NULL },
    { "identify", "AMB current gain ki and negative stiffness ks per axis from run-ups", NULL, NULL },
    { "acquire", "record a live rig (TCP stream or Comedi board) to an .amb log", NULL, NULL },
    { "serve", "a virtual rig: stream a log over TCP in real time or faster", cmd_serve, cmd_serve_help },
    { "modes", "natural frequencies, damping, whirl and shapes of the FE rotor model", NULL, NULL },
    { "campbell", "Campbell diagram (frequencies vs speed, tracked) and 1X critical speeds", NULL, NULL },
    { "critical-map", "undamped critical speeds vs bearing stiffness (thesis Fig. 3.7)", NULL, NULL },
    { "simulate", "simulated rig log: run-up or constant speed with unbalance, PID bearings", NULL, NULL },
    { "plot", "pictures as PNG: orbit, waterfall, Bode, polar, APHT, centerline, Campbell, modes, balance, ident", NULL, NULL },
    { "stability", "ISO 14839-3 stability margin: sensitivity function per bearing axis, zones", NULL, NULL },
    { "response", "the model's steady 1X unbalance response at every station: table, CSV, Bode, polar", NULL, NULL },
    { "report", "one self-contained HTML page per job (identify, balance): tables, pictures, inputs", NULL, NULL },
    { NULL, NULL, NULL, NULL }
};

static const size_t ncmds = sizeof cmds / sizeof cmds[0] - 1;

static const struct cmd *find_cmd(const char *name)
{
    for (size_t i = 0; i < ncmds; i++)
        if (strcmp(cmds[i].name, name) == 0)
            return &cmds[i];
    return NULL;
}

static void print_overview(FILE *f)
{
    fprintf(f,
        "usage: ambkit <command> [options]\n"
        "       ambkit help <command>     the options of one command\n"
        "       ambkit --version\n\n"
        "ambkit identifies active-magnetic-bearing parameters (current gain ki, negative\n"
        "stiffness ks) from run-up logs, computes influence-coefficient balancing\n"
        "corrections, and draws orbit, waterfall, Bode, polar and Campbell pictures.\n"
        "Most commands take a rig description (RIG, YAML: see docs/rig.md) and rig logs\n"
        "(LOG: .csv, .mat or .amb). Every command prints a table, or JSON with --json.\n"
        "Exit status: 0 done, 1 usage error, 2 bad input, 3 internal failure.\n\n"
        "commands:\n");
    for (size_t i = 0; i < ncmds; i++)
        fprintf(f, "  %-14s %s\n", cmds[i].name, cmds[i].summary);
}

static int wants_help(int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--") == 0)
            return 0;
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0)
            return 1;
    }
    return 0;
}

/* The help text of c (from the numerics module for its commands) on stdout. */
static int print_help(const struct cmd *c, const amb_env *env)
{
    const char *help = c->help;
    int status = help ? EXIT_DONE : num_load_help(env, c->name, &help);
    if (status != EXIT_DONE)
        return status;
    fputs(help, stdout);
    return EXIT_DONE;
}

static int finish(int status)
{
    /* A full disk or a closed pipe must not pass as success (git's run_builtin). */
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "ambkit: error writing to standard output\n");
        return status ? status : EXIT_INPUT;
    }
    return status;
}

int main(int argc, char **argv)
{
    amb_env env = { "ambkit", stdout, stderr, NULL };

    if (argc < 2) {
        print_overview(stderr);
        return EXIT_USAGE;
    }
    const char *name = argv[1];
    if (strcmp(name, "--version") == 0 || strcmp(name, "version") == 0) {
        printf("ambkit %s\n", AMBKIT_VERSION);
        return finish(EXIT_DONE);
    }
    if (strcmp(name, "--help") == 0 || strcmp(name, "-h") == 0) {
        print_overview(stdout);
        return finish(EXIT_DONE);
    }
    if (strcmp(name, "help") == 0) {
        if (argc < 3) {
            print_overview(stdout);
            return finish(EXIT_DONE);
        }
        const struct cmd *c = find_cmd(argv[2]);
        if (!c) {
            fprintf(stderr, "ambkit: '%s' is not an ambkit command. See 'ambkit help'.\n", argv[2]);
            return EXIT_USAGE;
        }
        return finish(print_help(c, &env));
    }
    const struct cmd *c = find_cmd(name);
    if (!c) {
        fprintf(stderr, "ambkit: '%s' is not an ambkit command. See 'ambkit help'.\n", name);
        return EXIT_USAGE;
    }
    if (wants_help(argc - 1, argv + 1))
        return finish(print_help(c, &env));
    if (!c->fn)
        return finish(num_load_run(&env, argc - 1, argv + 1));
    return finish(c->fn(argc - 1, argv + 1, &env));
}
