/* ident_match_ringing.c - Method 1: a measured peak that is the ringing after a stronger
 * peak of the same component (ident_match.h, IDENT_PEAK_RINGING).
 *
 * A sweep that passes a sharp resonance fast leaves the mode ringing at its own
 * frequency while the 1X forcing moves on; the two beat, and the 1X component shows
 * further maxima after the peak, a few rad/s on. Such a maximum is no resonance: it is
 * lower than the peak, it comes after it (later in time: above it on a run-up, below it
 * on a run-down), within a few of its half-power widths, and its apparent half-power
 * width is that of the beat, much narrower than the resonance's: its AF several times
 * the peak's. A lightly damped mode of its own near a more heavily damped one could
 * look alike only if it were also weaker and at most RING_WIDTHS of the stronger peak's
 * widths away, where the two would not be resolved as separate peaks anyway. The
 * model's response is swept as the run is (ident_sweep_cache) and rings too, but where
 * its beat maxima fall moves with ke far less smoothly than a resonance does: matched,
 * such a peak stops the run's solver (chi2 in the thousands, no step lowering it). */
#include <math.h>

#include "ident_match_ctx.h"

#define RING_WIDTHS 3.0     /* half-power widths of the stronger peak */
#define RING_AF 2.0         /* apparent AF at least this many times the stronger peak's */

/* half-power width of a measured peak (rad/s): N2 - N1, else Nc / AF; NaN if neither */
static double hp_width(const critspeed_peak *m)
{
    if (isfinite(m->n1) && isfinite(m->n2) && m->n2 > m->n1)
        return m->n2 - m->n1;
    return isfinite(m->af) && m->af > 0 ? m->speed / m->af : NAN;
}

int ident_match_ringing(ident_match_result *res, size_t first)
{
    int marked = 0;
    for (size_t q = first; q < res->npeak; q++) {
        ident_peak *pk = &res->peak[q];
        if (!(isfinite(pk->m.af) && pk->m.af > 0))
            continue;
        for (size_t q1 = first; q1 < res->npeak; q1++) {
            const ident_peak *s = &res->peak[q1];
            if (q1 == q || s->run != pk->run || s->station != pk->station ||
                s->axis != pk->axis || s->m.dir != pk->m.dir || !(s->m.amp > pk->m.amp) ||
                !(pk->m.t > s->m.t) || !(isfinite(s->m.af) && s->m.af > 0))
                continue;
            double w = hp_width(&s->m);
            if (fabs(pk->m.speed - s->m.speed) < RING_WIDTHS * w &&
                pk->m.af > RING_AF * s->m.af) {
                pk->flags |= IDENT_PEAK_RINGING;
                marked++;
                break;
            }
        }
    }
    return marked;
}
