/* bal_problem.c - the --problem YAML file of `ambkit balance`. */
#include "bal_problem.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bal_polar.h"
#include "qty.h"
#include "yaml_doc.h"

#define ROWS_MAX 100000
#define PLANES_MAX 64

bal_problem *bal_problem_free(bal_problem *p)
{
    if (p) {
        amb_free(p->plane);
        amb_free(p->point);
        amb_free(p->row);
        ic_matrix_free(p->beta);
        amb_free(p->v);
        amb_free(p->weight);
        amb_free(p->max_mass);
        amb_free(p);
    }
    return NULL;
}

static const char *skip_ws(const char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    return s;
}

int bal_problem_parse_complex(const char *s, double complex *z, char *err, size_t errlen)
{
    char *end;
    const char *p = skip_ws(s);
    double a = strtod(p, &end);
    if (end == p)
        goto bad;
    p = skip_ws(end);
    if (*p == '@') {                             /* amplitude@degrees */
        const char *q = skip_ws(p + 1);
        double deg = strtod(q, &end);
        if (end == q || *skip_ws(end) != '\0')
            goto bad;
        if (!(a >= 0) || !isfinite(a) || !isfinite(deg)) {
            snprintf(err, errlen, "'%s' has a negative or non-finite amplitude; expected "
                     "an amplitude >= 0 such as '12.5@30'", s);
            return -1;
        }
        *z = bal_polar(a, deg);
        return 0;
    }
    if (*p == 'i' && *skip_ws(p + 1) == '\0') {  /* "yi" */
        *z = a * I;
        return isfinite(a) ? 0 : -1;
    }
    if (*p == '\0') {
        *z = a;
        return isfinite(a) ? 0 : -1;
    }
    if (*p == '+' || *p == '-') {                /* "x+yi" */
        int neg = *p == '-';
        const char *q = skip_ws(p + 1);
        double b = strtod(q, &end);
        if (end == q || *q == '+' || *q == '-')
            goto bad;
        end = (char *)skip_ws(end);
        if (*end != 'i' || *skip_ws(end + 1) != '\0')
            goto bad;
        *z = a + I * (neg ? -b : b);
        return isfinite(a) && isfinite(b) ? 0 : -1;
    }
bad:
    snprintf(err, errlen, "'%s' is not a complex value; expected amplitude@degrees such as "
             "'12.5@30', or re+imi such as '0.0075-0.0028i'", s);
    return -1;
}

static int node_complex(const yaml_doc_node *n, double scale, double complex *z, amb_diag *d)
{
    char err[200];
    const char *t = yaml_doc_text(n);
    if (!t)
        return yaml_doc_expect(n, YAML_DOC_SCALAR, "a complex value such as '12.5@30'", d);
    if (bal_problem_parse_complex(t, z, err, sizeof err) != 0)
        return yaml_doc_fail(n, d, "%s", err);
    *z *= scale;
    return AMB_OK;
}

/* factor of unit text in SI base unit `si` ("m" or "m/kg") */
static int unit_factor(const yaml_doc_node *root, const char *key, const char *def,
                       const char *si, double *f, char *name, size_t namesize, amb_diag *d)
{
    yaml_doc_node n;
    char text[64], err[200];
    int rc = yaml_doc_opt_string(root, key, def, name, namesize, d);
    if (rc != AMB_OK)
        return rc;
    snprintf(text, sizeof text, "1 %s", name);
    if (qty_parse(text, si, f, err, sizeof err) != 0) {
        yaml_doc_map_find(root, key, &n);
        return yaml_doc_fail(&n, d, "unit '%s': %s", name, err);
    }
    return AMB_OK;
}

/* {name, node, holes, radius, hole0_angle, trial_max, correction_max} */
static int plane_map(const yaml_doc_node *item, bal_plane *pl, long *holes, long *node,
                     yaml_doc_node *nn, amb_diag *d)
{
    static const char *const keys[] = { "name", "node", "holes", "radius", "hole0_angle",
                                        "trial_max", "correction_max", NULL };
    int rc;
    if ((rc = yaml_doc_expect(item, YAML_DOC_MAP, "a plane name or a mapping with name, "
                              "holes, radius, hole0_angle", d)) ||
        (rc = yaml_doc_map_check(item, keys, d)) ||
        (rc = yaml_doc_map_need(item, "name", "the plane's name", nn, d)) ||
        (rc = yaml_doc_string(nn, pl->name, sizeof pl->name, d)) ||
        (rc = yaml_doc_opt_integer(item, "node", 0, 100000, 0, node, d)) ||
        (rc = yaml_doc_opt_integer(item, "holes", 0, 360, 0, holes, d)) ||
        (rc = yaml_doc_opt_quantity(item, "radius", "m", YAML_DOC_NONNEG, 0,
                                    &pl->hole_radius, d)) ||
        (rc = yaml_doc_opt_quantity(item, "hole0_angle", "rad", 0, 0, &pl->hole0_angle, d)) ||
        (rc = yaml_doc_opt_quantity(item, "trial_max", "kg", YAML_DOC_NONNEG, 0,
                                    &pl->trial_max, d)) ||
        (rc = yaml_doc_opt_quantity(item, "correction_max", "kg", YAML_DOC_NONNEG, 0,
                                    &pl->corr_max, d)))
        return rc;
    return AMB_OK;
}

static int load_planes(bal_problem *p, const yaml_doc_node *root, amb_diag *d)
{
    yaml_doc_node seq, item, nn;
    int rc = yaml_doc_map_need(root, "planes", "a list of balancing plane names", &seq, d);
    if (rc != AMB_OK || (rc = yaml_doc_expect(&seq, YAML_DOC_SEQ, "a list of plane names",
                                              d)) != AMB_OK)
        return rc;
    size_t n = yaml_doc_count(&seq);
    if (n == 0 || n > PLANES_MAX)
        return yaml_doc_fail(&seq, d, "%zu planes; expected 1 to %d", n, PLANES_MAX);
    p->plane = amb_calloc(n, sizeof *p->plane);
    p->max_mass = amb_calloc(n, sizeof *p->max_mass);
    if (!p->plane || !p->max_mass)
        return AMB_ENOMEM;
    yaml_doc_iter it = { 0 };
    while (yaml_doc_seq_next(&seq, &it, &item)) {
        bal_plane *pl = &p->plane[p->nplane];
        long holes = 0, node = 0;
        if (item.kind == YAML_DOC_SCALAR) {
            nn = item;
            rc = yaml_doc_string(&item, pl->name, sizeof pl->name, d);
        } else
            rc = plane_map(&item, pl, &holes, &node, &nn, d);
        if (rc != AMB_OK)
            return rc;
        for (size_t k = 0; k < p->nplane; k++)
            if (strcmp(p->plane[k].name, pl->name) == 0)
                return yaml_doc_fail(&nn, d, "plane '%s' named twice; expected each plane "
                                     "once", pl->name);
        pl->node = (size_t)node;
        pl->nholes = (size_t)holes;
        p->max_mass[p->nplane] = pl->corr_max;
        p->nplane++;
    }
    return AMB_OK;
}

/* a sequence of exactly n items (n = 0: any count 1..ROWS_MAX, stored in *n) */
static int need_seq(const yaml_doc_node *root, const char *key, const char *what, size_t *n,
                    yaml_doc_node *seq, amb_diag *d)
{
    int rc = yaml_doc_map_need(root, key, what, seq, d);
    if (rc != AMB_OK || (rc = yaml_doc_expect(seq, YAML_DOC_SEQ, what, d)) != AMB_OK)
        return rc;
    size_t c = yaml_doc_count(seq);
    if (*n == 0) {
        if (c == 0 || c > ROWS_MAX)
            return yaml_doc_fail(seq, d, "%zu entries; expected %s", c, what);
        *n = c;
    } else if (c != *n)
        return yaml_doc_fail(seq, d, "%zu entries; expected %zu (%s)", c, *n, what);
    return AMB_OK;
}

static int load_rows(bal_problem *p, const yaml_doc_node *root, double infl_unit, amb_diag *d)
{
    yaml_doc_node seq, item, row, e;
    yaml_doc_iter it = { 0 };
    int rc = need_seq(root, "vibration", "one vibration value per point, such as "
                      "'34.4@-104.5'", &p->nrow, &seq, d);
    if (rc != AMB_OK)
        return rc;
    p->v = amb_alloc(p->nrow, sizeof *p->v);
    p->point = amb_calloc(p->nrow, sizeof *p->point);
    if (!p->v || !p->point)
        return AMB_ENOMEM;
    for (size_t i = 0; yaml_doc_seq_next(&seq, &it, &item); i++)
        if ((rc = node_complex(&item, p->vib_unit, &p->v[i], d)) != AMB_OK)
            return rc;
    for (size_t i = 0; i < p->nrow; i++)
        snprintf(p->point[i], sizeof p->point[i], "row%zu", i + 1);

    if (yaml_doc_map_find(root, "points", &seq)) {
        size_t n = p->nrow;
        if ((rc = need_seq(root, "points", "one name per vibration value", &n, &seq, d)))
            return rc;
        memset(&it, 0, sizeof it);
        for (size_t i = 0; yaml_doc_seq_next(&seq, &it, &item); i++)
            if ((rc = yaml_doc_string(&item, p->point[i], sizeof p->point[i], d)) != AMB_OK)
                return rc;
    }
    if (!(p->row = amb_alloc(p->nrow, sizeof *p->row)))
        return AMB_ENOMEM;
    for (size_t i = 0; i < p->nrow; i++)
        p->row[i] = bal_row_from_name(p->point[i]);
    if (yaml_doc_map_find(root, "weights", &seq)) {
        size_t n = p->nrow;
        if ((rc = need_seq(root, "weights", "one weight >= 0 per point", &n, &seq, d)))
            return rc;
        if (!(p->weight = amb_alloc(p->nrow, sizeof *p->weight)))
            return AMB_ENOMEM;
        memset(&it, 0, sizeof it);
        for (size_t i = 0; yaml_doc_seq_next(&seq, &it, &item); i++)
            if ((rc = yaml_doc_number(&item, YAML_DOC_NONNEG, &p->weight[i], d)) != AMB_OK)
                return rc;
    }
    if (yaml_doc_map_find(root, "influence", &seq)) {
        size_t n = p->nrow;
        if ((rc = need_seq(root, "influence", "one row of influence coefficients per "
                           "vibration value", &n, &seq, d)))
            return rc;
        if ((rc = ic_matrix_create(p->nrow, p->nplane, &p->beta)) != AMB_OK)
            return rc;
        memset(&it, 0, sizeof it);
        for (size_t i = 0; yaml_doc_seq_next(&seq, &it, &row); i++) {
            char what[96];
            snprintf(what, sizeof what, "one influence coefficient per plane (%zu)",
                     p->nplane);
            if ((rc = yaml_doc_expect(&row, YAML_DOC_SEQ, what, d)) != AMB_OK)
                return rc;
            if (yaml_doc_count(&row) != p->nplane)
                return yaml_doc_fail(&row, d, "%zu entries; expected %s",
                                     yaml_doc_count(&row), what);
            yaml_doc_iter jt = { 0 };
            for (size_t j = 0; yaml_doc_seq_next(&row, &jt, &e); j++)
                if ((rc = node_complex(&e, infl_unit, &p->beta->a[j * p->nrow + i], d)))
                    return rc;
        }
    }
    return AMB_OK;
}

static int load_limits(bal_problem *p, const yaml_doc_node *root, amb_diag *d)
{
    yaml_doc_node map, key, val;
    yaml_doc_iter it = { 0 };
    if (!yaml_doc_map_find(root, "max_mass", &map))
        return AMB_OK;
    int rc = yaml_doc_expect(&map, YAML_DOC_MAP, "a mapping of plane name to mass, such as "
                             "{disk1: 10 g}", d);
    if (rc != AMB_OK)
        return rc;
    while (yaml_doc_map_next(&map, &it, &key, &val)) {
        const char *name = yaml_doc_text(&key);
        size_t j = 0;
        while (j < p->nplane && !(name && strcmp(name, p->plane[j].name) == 0))
            j++;
        if (j == p->nplane)
            return yaml_doc_fail(&key, d, "no plane named '%s'; expected one of the planes",
                                 name ? name : "");
        if ((rc = yaml_doc_quantity(&val, "kg", YAML_DOC_POSITIVE, &p->max_mass[j], d)))
            return rc;
    }
    return AMB_OK;
}

static int load_doc(yaml_doc *doc, bal_problem **out, amb_diag *d)
{
    static const char *const keys[] = { "vibration_unit", "influence_unit", "planes", "points",
                                        "influence", "vibration", "weights", "max_mass",
                                        "name", "note", NULL };
    bal_problem *p = amb_calloc(1, sizeof *p);
    yaml_doc_node root = yaml_doc_root(doc);
    char iname[32], idef[32];
    double infl_unit = 0;
    int rc = AMB_ENOMEM;
    if (!p)
        goto done;
    if ((rc = yaml_doc_expect(&root, YAML_DOC_MAP, "a mapping with planes, influence and "
                              "vibration", d)) ||
        (rc = yaml_doc_map_check(&root, keys, d)) ||
        (rc = unit_factor(&root, "vibration_unit", "um", "m", &p->vib_unit, p->vib_unit_name,
                          sizeof p->vib_unit_name, d)))
        goto done;
    snprintf(idef, sizeof idef, "%s/g", p->vib_unit_name);
    if ((rc = unit_factor(&root, "influence_unit", idef, "m/kg", &infl_unit, iname,
                          sizeof iname, d)) ||
        (rc = load_planes(p, &root, d)) || (rc = load_rows(p, &root, infl_unit, d)) ||
        (rc = load_limits(p, &root, d)))
        goto done;
    *out = p;
    p = NULL;
done:
    bal_problem_free(p);
    return rc;
}

int bal_problem_load(const char *path, bal_problem **out, amb_diag *d)
{
    yaml_doc *doc = NULL;
    *out = NULL;
    int rc = yaml_doc_load(path, &doc, d);
    if (rc == AMB_OK)
        rc = load_doc(doc, out, d);
    yaml_doc_free(doc);
    return rc;
}

int bal_problem_load_string(const char *name, const char *text, size_t len,
                            bal_problem **out, amb_diag *d)
{
    yaml_doc *doc = NULL;
    *out = NULL;
    int rc = yaml_doc_load_string(name, text, len, &doc, d);
    if (rc == AMB_OK)
        rc = load_doc(doc, out, d);
    yaml_doc_free(doc);
    return rc;
}
