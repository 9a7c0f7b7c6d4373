/* rig_channels.c - the `channels:` section of a rig description, logs opened through
 * it, and the map suggested for a log whose names the rig does not know. */
#include "rig_channels.h"

#include <ctype.h>
#include <string.h>

#include "acq_chmap.h"
#include "acq_writer.h"

/* Append a role (its rig name target) to r->chmap; the pattern is the name itself. */
static void add_role(acq_chmap *m, const char *role, const char *target, acq_role_kind k)
{
    acq_chmap_role *e = &m->role[m->n++];
    memset(e, 0, sizeof *e);
    snprintf(e->role, sizeof e->role, "%s", role);
    snprintf(e->target, sizeof e->target, "%s", target);
    snprintf(e->pattern, sizeof e->pattern, "%s", target);
    e->kind = k;
}

/* One entry of channels: "log name" or {name: "log name", unit: mm}. */
static int load_entry(const yaml_doc_node *v, acq_chmap_role *e, amb_diag *d)
{
    static const char *const keys[] = { "name", "unit", NULL };
    yaml_doc_node n = *v, u;
    int rc;
    if (v->kind == YAML_DOC_MAP) {
        if ((rc = yaml_doc_map_check(v, keys, d)) != AMB_OK ||
            (rc = yaml_doc_map_need(v, "name", "the log's channel name or a pattern such as "
                                    "'*Sensors/xA'", &n, d)) != AMB_OK)
            return rc;
    } else if (v->kind != YAML_DOC_SCALAR) {
        return yaml_doc_fail(v, d, "found %s; expected the log's channel name, a pattern, or "
                             "{name: ..., unit: ...}", yaml_doc_kind_name(v->kind));
    }
    if ((rc = yaml_doc_string(&n, e->pattern, sizeof e->pattern, d)) != AMB_OK)
        return rc;
    if (!e->pattern[0])
        return yaml_doc_fail(&n, d, "empty channel name; expected the log's name for %s",
                             e->role);
    e->line = n.line;
    e->col = n.col;
    if (v->kind == YAML_DOC_MAP && yaml_doc_map_find(v, "unit", &u)) {
        if ((rc = yaml_doc_string(&u, e->unit, sizeof e->unit, d)) != AMB_OK)
            return rc;
        if (!e->unit[0] || !acq_chmap_unit_fits(e->kind, e->unit))
            return yaml_doc_fail(&u, d, "unit '%s' for %s; expected %s", e->unit, e->role,
                                 acq_chmap_kind_units(e->kind));
    }
    e->given = 1;
    return AMB_OK;
}

int rig_channels_load(const yaml_doc_node *root, rig *r, amb_diag *d)
{
    const acq_map *am = &r->map;
    acq_chmap *m = &r->chmap;
    m->role = amb_calloc(2 * am->nstation + 2, sizeof *m->role);
    if (!m->role)
        return AMB_ENOMEM;
    char role[40];
    for (size_t s = 0; s < am->nstation; s++) {
        snprintf(role, sizeof role, "%.31s.x", am->station[s].name);
        add_role(m, role, am->station[s].xchan, ACQ_ROLE_SENSOR);
        snprintf(role, sizeof role, "%.31s.y", am->station[s].name);
        add_role(m, role, am->station[s].ychan, ACQ_ROLE_SENSOR);
    }
    if (am->keychan[0])
        add_role(m, "key", am->keychan, ACQ_ROLE_KEY);
    if (am->speedchan[0])
        add_role(m, "speed", am->speedchan, ACQ_ROLE_SPEED);
    yaml_doc_node sec, k, v;
    if (!yaml_doc_map_find(root, "channels", &sec))
        return AMB_OK;
    int rc = yaml_doc_expect(&sec, YAML_DOC_MAP, "a mapping of roles (A.x, A.y, key, speed) "
                             "to the log's channel names", d);
    if (rc != AMB_OK)
        return rc;
    yaml_doc_iter it = { 0 };
    while (yaml_doc_map_next(&sec, &it, &k, &v)) {
        const char *key = yaml_doc_text(&k);
        acq_chmap_role *e = key ? acq_chmap_find(m, key) : NULL;
        if (!e) {
            char list[400] = "";
            size_t n = 0;
            for (size_t i = 0; i < m->n && n + 48 < sizeof list; i++)
                n += (size_t)snprintf(list + n, sizeof list - n, "%s%s", i ? ", " : "",
                                      m->role[i].role);
            return yaml_doc_fail(&k, d, "unknown role '%s'; expected one of this rig's roles: "
                                 "%s", key ? key : "?", m->n ? list : "(none: the rig has no "
                                 "sensors, keyphasor or speed)");
        }
        if (e->given)
            return yaml_doc_fail(&k, d, "role '%s' given twice; expected each once", key);
        snprintf(e->file, sizeof e->file, "%s", yaml_doc_name(root->doc));
        if ((rc = load_entry(&v, e, d)) != AMB_OK)
            return rc;
    }
    return AMB_OK;
}

int rig_open_log(const rig *r, const char *path, acq_source **out, int *unplaced,
                 amb_diag *d)
{
    acq_source *s = NULL;
    int rc = acq_source_open(path, &s, d);
    *out = NULL;
    if (rc != AMB_OK)
        return rc;
    if (unplaced) {
        *unplaced = 0;
        const acq_info *in = acq_source_info(s);
        for (size_t k = 0; k < r->chmap.n; k++) {
            int a, b;
            *unplaced += acq_chmap_match(&r->chmap.role[k], in, NULL, &a, &b) < 0;
        }
        if (*unplaced) {
            *out = s;
            return AMB_OK;
        }
    }
    return acq_chmap_open(&r->chmap, s, path, out, d);
}

/* Lower-case letters and digits of s. */
static void norm(const char *s, char *out, size_t cap)
{
    size_t k = 0;
    for (; *s && k + 1 < cap; s++)
        if (isalnum((unsigned char)*s))
            out[k++] = (char)tolower((unsigned char)*s);
    out[k] = '\0';
}

/* How well log channel ch fits role e: 3 same name (letters and digits), 2 the name
 * ends with the rig's, 1 the unit's kind fits and the name hints at the role, 0 not. */
static int fit(const acq_chmap_role *e, const acq_channel *ch)
{
    char a[ACQ_NAME_MAX], b[ACQ_NAME_MAX];
    norm(ch->name, a, sizeof a);
    norm(e->target, b, sizeof b);
    size_t la = strlen(a), lb = strlen(b);
    int kind_ok = acq_chmap_unit_fits(e->kind, ch->unit);
    if (!kind_ok || !la)
        return 0;
    if (strcmp(a, b) == 0)
        return 3;
    if (lb && la > lb && strcmp(a + la - lb, b) == 0)
        return 2;
    static const char *const hint[][4] = {
        { "", "", "", "" },
        { "key", "trig", "phasor", "tacho" },
        { "speed", "rpm", "omega", "drehzahl" },
    };
    if (e->kind != ACQ_ROLE_SENSOR)
        for (int i = 0; i < 4; i++)
            if (strstr(a, hint[e->kind][i]))
                return 1;
    if (e->kind == ACQ_ROLE_SPEED && ch->quantity == ACQ_Q_SPEED)
        return 1;
    return 0;
}

void rig_channels_suggest(const rig *r, const acq_info *in, FILE *f)
{
    const acq_chmap *m = &r->chmap;
    int pick[2 * 64 + 2], taken[ACQ_CHAN_MAX];
    if (m->n > sizeof pick / sizeof pick[0])
        return;
    memset(taken, 0, sizeof taken);
    size_t missing = 0;
    for (size_t k = 0; k < m->n; k++) {
        int b;
        pick[k] = acq_chmap_match(&m->role[k], in, NULL, &b, &b);
        if (pick[k] >= 0)
            taken[pick[k]] = 1;
        else
            missing++;
    }
    for (int level = 3; level >= 1; level--)    /* by name first, then by hints */
        for (size_t k = 0; k < m->n; k++)
            for (size_t c = 0; c < in->nchan && pick[k] < 0; c++)
                if (!taken[c] && (int)c != in->time_chan && fit(&m->role[k], &in->chan[c]) == level) {
                    pick[k] = (int)c;
                    taken[c] = 1;
                }
    for (int pass = 0; pass < 2; pass++)         /* sensors: lengths left, then unitless */
        for (size_t k = 0; k < m->n; k++)
            for (size_t c = 0; c < in->nchan && pick[k] < 0; c++)
                if (m->role[k].kind == ACQ_ROLE_SENSOR && !taken[c] && (int)c != in->time_chan
                    && in->chan[c].quantity == (pass ? ACQ_Q_NONE : ACQ_Q_LENGTH)) {
                    pick[k] = (int)c;
                    taken[c] = 1;
                }
    fprintf(f, "roles       %zu of %zu not found in the log by the rig's names:", missing, m->n);
    for (size_t k = 0, i = 0; k < m->n; k++) {
        int a, b;
        if (acq_chmap_match(&m->role[k], in, NULL, &a, &b) < 0)
            fprintf(f, "%s %s ('%s')", i++ ? "," : "", m->role[k].role, m->role[k].pattern);
    }
    fprintf(f, "\nsuggested   channels: block for the rig (check each line; it replaces a "
            "channels: section the rig has):\n\nchannels:\n");
    for (size_t k = 0; k < m->n; k++) {
        const acq_chmap_role *e = &m->role[k];
        if (pick[k] < 0) {
            fprintf(f, "  # %s: \"?\"   # no channel of the log fits %s\n", e->role,
                    acq_chmap_kind_units(e->kind));
            continue;
        }
        const acq_channel *ch = &in->chan[pick[k]];
        if (ch->quantity == ACQ_Q_NONE)
            fprintf(f, "  %s: {name: \"%s\", unit: \"?\"}   # the log gives no unit: %s\n",
                    e->role, ch->name, acq_chmap_kind_units(e->kind));
        else
            fprintf(f, "  %s: \"%s\"\n", e->role, ch->name);
    }
    fputc('\n', f);
}
