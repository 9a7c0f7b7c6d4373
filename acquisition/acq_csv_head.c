/* acq_csv_head.c - the CSV header row's pieces (acq_csv_head.h): the separator, where
 * a cell's unit is, a pandas index column. */
#include "acq_csv_head.h"

#include <string.h>
#include <strings.h>

#include "acq_writer.h"

/* Choose the separator the header row uses: the most frequent of , \t ; outside
 * brackets and parentheses (ties in that order); a single column reads as comma
 * separated. */
char acq_csv_head_sep(const char *ls, const char *le)
{
    size_t n[3] = { 0, 0, 0 };
    int depth = 0;
    for (const char *p = ls; p < le; p++) {
        if (*p == '[' || *p == '(')
            depth++;
        else if ((*p == ']' || *p == ')') && depth > 0)
            depth--;
        else if (!depth) {
            n[0] += *p == ',';
            n[1] += *p == '\t';
            n[2] += *p == ';';
        }
    }
    static const char seps[3] = { ',', '\t', ';' };
    int best = 0;
    for (int i = 1; i < 3; i++)
        if (n[i] > n[best])
            best = i;
    return seps[best];
}

/* [s, e) is a unit of the table (blanks around it allowed)? */
static int known_unit(const char *s, const char *e)
{
    while (s < e && *s == ' ')
        s++;
    while (e > s && e[-1] == ' ')
        e--;
    char u[ACQ_UNIT_MAX];
    acq_quantity q;
    double f;
    if (e - s >= ACQ_UNIT_MAX)
        return 0;
    memcpy(u, s, (size_t)(e - s));
    u[e - s] = '\0';
    return acq_channel_unit(u, &q, &f) == AMB_OK;
}

/* Where the unit of header cell [s, e) is: name [unit], name (unit) (the unit must be
 * one of the table), or name/unit and name in unit (only when it is one: otherwise the
 * '/' or the word belongs to the name). Sets *ne (end of the name), *us, *ue (the unit,
 * us == ue: none) and returns the bracket that opens it ('[', '(', or 0). */
char acq_csv_head_unit(const char *s, const char *e, const char **ne, const char **us,
                       const char **ue)
{
    *ne = e;
    *us = *ue = e;
    if (e > s && (e[-1] == ']' || e[-1] == ')')) {
        char open = e[-1] == ']' ? '[' : '(';
        const char *br = NULL;
        for (const char *q = s; q < e - 1; q++)
            if (*q == open)
                br = q;                     /* the last one: "speed[rad/s]" */
        if (br) {
            *ne = br;
            *us = br + 1;
            *ue = e - 1;
            return open;
        }
    }
    for (const char *q = s; q + 3 < e; q++)  /* "time in ms" */
        if (q > s && q[0] == ' ' && q[1] == 'i' && q[2] == 'n' && q[3] == ' '
            && known_unit(q + 4, e)) {
            *ne = q;
            *us = q + 4;
            *ue = e;
            return 0;
        }
    for (const char *q = s; q < e; q++)      /* "xA/um", "speed/rad/s" */
        if (*q == '/' && q > s && known_unit(q + 1, e)) {
            *ne = q;
            *us = q + 1;
            *ue = e;
            return 0;
        }
    return 0;
}

/* A pandas index column: the first column, unnamed, "index" or "Unnamed: 0", no unit. */
int acq_csv_head_is_index(size_t i, const char *s, const char *ne, const char *us,
                          const char *ue)
{
    size_t n = (size_t)(ne - s);
    return i == 0 && us == ue && (n == 0 || (n == 5 && strncasecmp(s, "index", 5) == 0)
                                  || (n == 10 && memcmp(s, "Unnamed: 0", 10) == 0));
}
