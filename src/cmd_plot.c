/* cmd_plot.c - ambkit plot <kind>: pictures (PNG, and the numbers behind them as CSV) of
 * rig logs, the rotor model and balancing results. The numbers come from the stages
 * (synchronous vectors, spectra, critical speeds, modes, Campbell branches, unbalance
 * response, balancing JSON); plots/ draws them. One table of kinds, git style. */
#include <string.h>

#include "commands.h"
#include "qty.h"
#include "plot_cmd.h"

const char cmd_plot_help[] =
    "usage: ambkit plot KIND ARGS... [-o FILE.png] [--csv FILE] [--size WxH] [--grid]\n"
    "                   [--title TEXT] [--font FILE.ttf | --hershey] [--force] [--json]\n"
    "\n"
    "Draw a picture off-screen as a PNG file (and with --csv the numbers behind it, to\n"
    "re-plot them elsewhere). KIND and its ARGS:\n"
    "\n"
    "  orbit RIG LOG [--speed S] [--revs N] [--channels A,B]\n"
    "      raw orbit (thin) and 1X orbit (bold) of each sensor station at the vector set\n"
    "      nearest speed S (a speed the log holds, else exit 2; default: where the first\n"
    "      station's"
    " 1X amplitude is largest), on equal x-y scales with the touchdown-bearing\n"
    "      clearance circle, the keyphasor dot and the direction of precession. The 1X\n"
    "      orbit is Re{X e^(i theta)}, Re{Y e^(i theta)} of the averaged vectors, drawn\n"
    "      about the mean position of the raw samples; --revs revolutions (default 10,\n"
    "      not sync's 20: on a run-up a set then spans half the speed) are averaged and\n"
    "      shown raw. --channels picks stations, by name (A) or by a channel (xA);\n"
    "      default: every station (docs/conventions.md lists old spellings).\n"
    "  waterfall RIG LOG --channels NAME [--nfft N] [--overlap F] [--window W] [--fmax HZ]\n"
    "            [--linear] [--db-range DB] [--cascade] [--against speed|time]\n"
    "            [--orders LIST] [--lines N] [--pad N]\n"
    "      spectra of one channel (see 'ambkit help spectrum'; --channel is the\n"
    "      deprecated spelling) against speed (rpm) or time: a viridis colour map in\n"
    "      dB re 1 um (--linear: um) with a colour bar, or --cascade, --lines\n"
    "      (default 40) spectra as lines; order lines (default 1,2) labelled (on a\n"
    "      cascade above the frame, or beside it where a line leaves through a side,\n"
    "      as 2X with --fmax below twice the top speed's frequency). Default\n"
    "      --nfft: a power of two from 256 to 4096 giving about 40 frames in the log;\n"
    "      --overlap 0.75 (not spectrum's 0.5: a picture wants more frames than a\n"
    "      table); --window hann. Default --against: speed, or time if the speed\n"
    "      varies by less than 2% (or is unknown). Default --fmax: 5 times the\n"
    "      highest 1X frequency (at most fs/2). The log streams through twice in\n"
    "      bounded memory: once for the speed range, once for the spectra, each\n"
    "      folded into the picture at once. --pad N (default 4): frames transformed\n"
    "      at N nfft points (zero padding), so the 1X ridge reads the peak of the\n"
    "      interpolated spectrum: Hann's scalloping, a ripple of up to 1.42 dB along\n"
    "      speed as 1X crosses the bins (period one bin), falls to 0.09 dB (--pad 1:\n"
    "      the plain bins).\n"
    "  fullspectrum RIG LOG --channels STATION [--speed S] [--cascade | --map]\n"
    "               [waterfall's --nfft --overlap --window --pad --fmax --orders\n"
    "               --lines --against]\n"
    "      the full spectrum of z = x + i y of a sensor station (by name, A, or a\n"
    "      channel, xA; see 'ambkit help spectrum'): one frame, the one nearest speed S\n"
    "      (default: the strongest), as whirl radius (um 0-pk) against signed frequency,\n"
    "      backward whirl (negative, against the rotation from +x toward +y) to the left,\n"
    "      forward to the right, the order lines 1X, -1X, 2X, -2X dashed. A forward\n"
    "      circular orbit of radius R reads R at 1X and 0 at -1X; a line of amplitude A\n"
    "      reads A/2 at both. --cascade: the full spectra against speed (or time) as\n"
    "      lines, frequency -fmax to fmax across; --map: as the waterfall's colour map.\n"
    "      Amplitudes linear, in um. Default --pad 4 as for the waterfall.\n"
    "  bode RIG LOG [--channels LIST] [--revs N] [--lag] [--wrap] [--no-critical]\n"
    "       [--model-unbalance PLANE:MASS@ANGLE ... [bearing parameters]]\n"
    "      1X amplitude (um 0-pk) and phase (deg, lead unless --lag; unwrapped unless\n"
    "      --wrap) against speed, critical speeds (see 'ambkit help critical') marked with\n"
    "      their amplification factor; with --model-unbalance the rig model's unbalance\n"
    "      response at the same speeds (see 'ambkit help simulate') dashed over it. The\n"
    "      model's bearings: the rig's, with the controller settings the log's metadata\n"
    "      records (kp, kint, kd, fb), then the bearing parameters given (the options\n"
    "      kp, kint, kd, fb, ki, ks, delay, amp-bw as 'ambkit help modes' lists them,\n"
    "      e.g. the identified --ki-r 92 --ks-r 0.29e6); the values used are printed\n"
    "      under the title and in the report.\n"
    "  polar RIG LOG [--channels LIST] [--revs N] [--lag] [--model-unbalance ...]\n"
    "      the tip of the 1X vector over the run, speeds labelled along it. Bode and\n"
    "      polar: --revs default 10, not sync's 20 (as 'ambkit critical': a set spans\n"
    "      half the speed on a run-up); --channels default x and y of every station.\n"
    "  apht RIG LOG [--channels LIST] [--order N] [--against time|speed] [--revs N] [--lag]\n"
    "      the APHT trend (--revs default 10, not sync's 20, as for bode and polar).\n"
    "      Amplitude (um 0-pk) and phase (deg, lead unless --lag) of order N of the\n"
    "      synchronous vectors (default 1: 1X; see 'ambkit help sync')\n"
    "      against speed (rpm) or time (s); default --against: speed, or time if the speed\n"
    "      varies by less than 2%.\n"
    "  centerline RIG LOG [--revs N]\n"
    "      the shaft centreline: the mean position (um) of each station over each\n"
    "      vector set's revolutions, along the run inside its clearance circle, speeds\n"
    "      labelled (rpm).\n"
    "  campbell RIG [--speeds LIST] [--count N] [--free | --stiffness K |\n"
    "           --controller] [--undamped] [--fmax HZ]\n"
    "      natural frequencies (Hz) against speed (rpm), forward whirl solid, backward\n"
    "      dashed, the 1X line and its critical speeds circled (see 'ambkit help\n"
    "      campbell'; default speeds 0:1000:10 rad/s, frequencies up to 1.6 times the\n"
    "      1X line's top).\n"
    "  modes RIG [--speed W] [--count N] [--free | --stiffness K | --controller]\n"
    "        [--undamped]\n"
    "      mode shapes along the shaft (each scaled to 1; the x or y plane, whichever\n"
    "      moves more) above a drawing of the rotor with its disks, magnetic bearings and\n"
    "      sensors (see 'ambkit help modes'; default --count 4, at most 12 drawn;\n"
    "      --speed 0; controller).\n"
    "  balance RESULT.json [--rig RIG]\n"
    "      from the JSON of 'ambkit balance --json': 1X vibration before and predicted\n"
    "      after (with the hole split) per sensor and speed, and each plane's correction\n"
    "      and hole masses on a sketch of the disk (holes from --rig's planes, else\n"
    "      guessed from the split).\n"
    "  ident RIG RUN... [-o F.png] [--csv F] [identify options]\n"
    "      the identification (see 'ambkit help identify', whose options it takes): ke\n"
    "      against kp per axis with the fitted line ke = kp ki - ks, its 95 % band and the\n"
    "      residuals; each run's measured 1X around its critical speeds against the model's\n"
    "      with the identified values (only -o, --csv and --force of the options below).\n"
    "\n"
    QTY_SPEED_HELP "\n"
    "options for every KIND:\n"
    "  -o, --output FILE  the PNG to write (default KIND.png)\n"
    "  --csv FILE         also write the numbers behind the picture (display units)\n"
    "  --size WxH         picture size in pixels (default 1200x900); text and lines scale\n"
    "                     with it\n"
    "  --grid             grid lines at the ticks\n"
    "  --title TEXT       replace the picture's title\n"
    "  --font FILE        a TrueType font (default DejaVu Sans, Hershey if missing)\n"
    "  --hershey          OpenCV's Hershey font instead\n"
    "  -f, --force        replace existing output files\n"
    "  --json             one JSON document instead of the table\n"
    "  -h, --help         this text\n"
    "\n"
    "examples:\n"
    "  ambkit plot orbit samples/bath-rig.yaml samples/runup-kp15900.amb --speed 3600rpm -o orbit.png\n"
    "  ambkit plot waterfall samples/bath-rig.yaml samples/runup-kp15900.amb --channels xA --csv wf.csv\n"
    "  ambkit plot waterfall samples/bath-rig.yaml samples/runup-kp15900.amb --channels xB --cascade --fmax 150 -o cascade.png\n"
    "  ambkit plot bode samples/bath-rig.yaml samples/runup-kp15900.amb --model-unbalance disk1:7g@0\n"
    "  ambkit plot fullspectrum samples/bath-rig.yaml samples/runup-kp15900.amb --channels A --speed 4200rpm -o fullspectrum.png\n"
    "  ambkit plot fullspectrum samples/bath-rig.yaml samples/runup-kp15900.amb --channels A --cascade -o fullspectrum-cascade.png\n"
    "  ambkit balance --problem tests/data/balance-thesis-e26.yaml --json > bal.json; ambkit plot balance bal.json\n";


/* The table of kinds: one handler each (plot_cmd_<kind>.c). */
static const struct kind {
    const char *name;
    int (*fn)(int, char **, const amb_env *);
} kinds[] = {
    { "orbit", plot_cmd_orbit },       { "waterfall", plot_cmd_waterfall },
    { "bode", plot_cmd_bode },         { "polar", plot_cmd_polar },
    { "apht", plot_cmd_apht },         { "centerline", plot_cmd_centerline },
    { "campbell", plot_cmd_campbell }, { "modes", plot_cmd_modes },
    { "balance", plot_cmd_balance },
    { "ident", plot_cmd_ident },
    { "fullspectrum", plot_cmd_fullspectrum },
};

int cmd_plot(int argc, char **argv, const amb_env *env)
{
    if (argc < 2)
        return amb_env_usage(env, "plot", "expected a KIND: orbit, waterfall, bode, polar, apht, centerline, "
                             "campbell, modes, balance, ident or fullspectrum");
    for (size_t k = 0; k < sizeof kinds / sizeof kinds[0]; k++)
        if (!strcmp(argv[1], kinds[k].name))
            return kinds[k].fn(argc - 1, argv + 1, env);
    return amb_env_usage(env, "plot", "'%s' is not a KIND; expected orbit, waterfall, bode, "
                         "polar, apht, centerline, campbell, modes, balance, ident or fullspectrum", argv[1]);
}
