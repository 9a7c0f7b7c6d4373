/* rig_load.c - the rig description (YAML, docs/rig.md) into struct rig.
 *
 * Order matters only for references: materials before the shaft, the shaft (which fixes
 * the node count) before anything placed at a node, sensor stations before the AMBs
 * that read them. Nodes are numbered from 1 in the file and from 0 in the structs.
 */
#include "rig.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rig_channels.h"
#include "rig_gravity.h"
#include "yaml_doc.h"

#define ELEM_MAX 10000          /* more elements than any rotor model needs */
#define LIST_MAX 1000           /* disks, AMBs, sensors, planes, materials */
#define MU0 (4e-7 * M_PI)       /* N/A^2 */

typedef struct material {
    char name[32];
    double E, G, nu, rho;       /* Pa, Pa, -, kg/m^3; 0 (nu: NAN) when not given */
} material;

typedef struct ctx {
    amb_diag *d;
    rig *r;
    material *mat;
    size_t nmat;
    size_t nnodes;
    double axis_angle;          /* rad, default for every AMB */
} ctx;

/* --- small helpers ------------------------------------------------------------------- */

static int check_keys(const yaml_doc_node *n, const char *const *keys, amb_diag *d)
{
    return yaml_doc_map_check(n, keys, d);
}

/* A 1-based node number in the file -> 0-based index. */
static int get_node(ctx *c, const yaml_doc_node *map, const char *key, size_t *node)
{
    yaml_doc_node n;
    long v = 0;
    int rc = yaml_doc_map_need(map, key, "a node number", &n, c->d);
    if (rc == AMB_OK)
        rc = yaml_doc_integer(&n, LONG_MIN, LONG_MAX, &v, c->d);
    if (rc != AMB_OK)
        return rc;
    if (v < 1 || (unsigned long)v > c->nnodes)
        return yaml_doc_fail(&n, c->d, "node %ld out of range; expected a node from 1 to %zu "
                             "(the shaft has %zu elements; nodes count from 1)", v,
                             c->nnodes, c->nnodes - 1);
    *node = (size_t)(v - 1);
    return AMB_OK;
}

/* The list under key: absent is an empty list, anything but a sequence is an error. */
static int get_list(ctx *c, const yaml_doc_node *root, const char *key, const char *what,
                    yaml_doc_node *seq, size_t *count)
{
    *count = 0;
    if (!yaml_doc_map_find(root, key, seq))
        return AMB_OK;
    int rc = yaml_doc_expect(seq, YAML_DOC_SEQ, what, c->d);
    if (rc != AMB_OK)
        return rc;
    *count = yaml_doc_count(seq);
    if (*count > LIST_MAX)
        return yaml_doc_fail(seq, c->d, "%zu items; expected at most %d", *count, LIST_MAX);
    return AMB_OK;
}

/* name into buf (size 32), unique among the first k items of the array at base, whose
 * structs (size stride) all begin with their char name[32]. */
static int get_name(ctx *c, const yaml_doc_node *map, char *buf, const void *base,
                    size_t k, size_t stride, const char *list)
{
    yaml_doc_node n;
    int rc = yaml_doc_map_need(map, "name", "a name", &n, c->d);
    if (rc == AMB_OK)
        rc = yaml_doc_string(&n, buf, 32, c->d);
    if (rc != AMB_OK)
        return rc;
    for (size_t i = 0; i < k; i++)
        if (strcmp((const char *)base + i * stride, buf) == 0)
            return yaml_doc_fail(&n, c->d, "duplicate name '%s' (%s item %zu has it too); "
                                 "expected a name used once", buf, list, i + 1);
    return AMB_OK;
}

/* One item of a list, loaded into elem (its struct begins with its char name[32]). */
typedef int (*item_fn)(ctx *c, const yaml_doc_node *item, void *elem);

/* The list under key (what: for the message): *arr (amb_calloc, one item of size bytes
 * per entry; NULL for an empty list) and its sequence. The caller stores *arr in the rig
 * (which frees it) before list_items, so that an item can see the ones before it. */
static int list_alloc(ctx *c, const yaml_doc_node *root, const char *key, const char *what,
                      size_t size, yaml_doc_node *seq, void **arr)
{
    size_t n;
    *arr = NULL;
    int rc = get_list(c, root, key, what, seq, &n);
    if (rc != AMB_OK || n == 0)
        return rc;
    return (*arr = amb_calloc(n, size)) ? AMB_OK : AMB_ENOMEM;
}

/* Each item of seq into arr: its keys checked, its name unique among the items before
 * it (list: the list's name for the message), the rest loaded by one; *count counts the
 * items loaded. */
static int list_items(ctx *c, const yaml_doc_node *seq, const char *const *keys,
                      const char *list, void *arr, size_t size, size_t *count, item_fn one)
{
    yaml_doc_node item;
    yaml_doc_iter it = { 0 };
    int rc;
    while (arr && yaml_doc_seq_next(seq, &it, &item)) {
        char *e = (char *)arr + *count * size;
        if ((rc = check_keys(&item, keys, c->d)) ||
            (rc = get_name(c, &item, e, arr, *count, size, list)) ||
            (rc = one(c, &item, e)))
            return rc;
        (*count)++;
    }
    return AMB_OK;
}

static const material *find_material(ctx *c, const yaml_doc_node *n, amb_diag *d,
                                     const char *name)
{
    for (size_t i = 0; i < c->nmat; i++)
        if (strcmp(c->mat[i].name, name) == 0)
            return &c->mat[i];
    char list[160] = "";
    size_t used = 0;
    for (size_t i = 0; i < c->nmat && used < sizeof list; i++)
        used += (size_t)snprintf(list + used, sizeof list - used, "%s%s", i ? ", " : "",
                                 c->mat[i].name);
    yaml_doc_fail(n, d, "unknown material '%s'; expected one of the materials: %s", name,
                  c->nmat ? list : "(none defined)");
    return NULL;
}

static int get_material(ctx *c, const yaml_doc_node *map, const char *def,
                        const material **m, yaml_doc_node *where)
{
    yaml_doc_node n;
    char name[32];
    *m = NULL;
    int found = yaml_doc_map_find(map, "material", &n);
    *where = n;                 /* YAML_DOC_ABSENT when the default is used */
    if (found) {
        int rc = yaml_doc_string(&n, name, sizeof name, c->d);
        if (rc != AMB_OK)
            return rc;
    } else if (def && def[0]) {
        snprintf(name, sizeof name, "%s", def);
    } else {
        return AMB_OK;
    }
    *m = find_material(c, &n, c->d, name);
    return *m ? AMB_OK : AMB_EINPUT;
}

/* --- sections -------------------------------------------------------------------------- */

static int load_materials(ctx *c, const yaml_doc_node *root)
{
    static const char *const keys[] = { "E", "G", "nu", "density", NULL };
    yaml_doc_node map, k, v;
    if (!yaml_doc_map_find(root, "materials", &map))
        return AMB_OK;
    int rc = yaml_doc_expect(&map, YAML_DOC_MAP, "a mapping of material names to "
                             "properties", c->d);
    if (rc != AMB_OK)
        return rc;
    size_t n = yaml_doc_count(&map);
    if (n > LIST_MAX)
        return yaml_doc_fail(&map, c->d, "%zu materials; expected at most %d", n, LIST_MAX);
    c->mat = amb_calloc(n, sizeof *c->mat);
    if (!c->mat)
        return AMB_ENOMEM;
    yaml_doc_iter it = { 0 };
    while (yaml_doc_map_next(&map, &it, &k, &v)) {
        material *m = &c->mat[c->nmat];
        if ((rc = yaml_doc_string(&k, m->name, sizeof m->name, c->d)) != AMB_OK ||
            (rc = check_keys(&v, keys, c->d)) != AMB_OK ||
            (rc = yaml_doc_opt_quantity(&v, "E", "Pa", YAML_DOC_POSITIVE, 0, &m->E, c->d)) ||
            (rc = yaml_doc_opt_quantity(&v, "G", "Pa", YAML_DOC_POSITIVE, 0, &m->G, c->d)) ||
            (rc = yaml_doc_opt_number(&v, "nu", 0, NAN, &m->nu, c->d)) ||
            (rc = yaml_doc_opt_quantity(&v, "density", "kg/m^3", YAML_DOC_POSITIVE, 0,
                                        &m->rho, c->d)))
            return rc;
        yaml_doc_node nu;
        if (yaml_doc_map_find(&v, "nu", &nu)) {
            if (!(m->nu > -1.0 && m->nu < 0.5))
                return yaml_doc_fail(&nu, c->d, "Poisson's ratio %g; expected -1 < nu < 0.5",
                                     m->nu);
            if (m->G > 0)
                return yaml_doc_fail(&nu, c->d, "both G and nu given; expected one of them "
                                     "(G = E / (2 (1 + nu)))");
        }
        c->nmat++;
    }
    return AMB_OK;
}

typedef struct shaft_defaults {
    char material[32];
    double od, id, kappa;       /* m, m, - (0: not given / formula) */
    yaml_doc_node matn, idn;    /* where shaft gives material and id, for messages */
} shaft_defaults;

static int get_kappa(ctx *c, const yaml_doc_node *map, double def, double *kappa)
{
    yaml_doc_node n;
    *kappa = def;
    if (!yaml_doc_map_find(map, "kappa", &n) || yaml_doc_is_word(&n, "auto")) {
        if (n.kind != YAML_DOC_ABSENT)
            *kappa = 0.0;
        return AMB_OK;
    }
    int rc = yaml_doc_number(&n, YAML_DOC_POSITIVE, kappa, c->d);
    if (rc == AMB_OK && *kappa > 2.0)
        return yaml_doc_fail(&n, c->d, "shear coefficient %g; expected 0 < kappa <= 2 "
                             "(0.886 for a solid steel circle) or 'auto'", *kappa);
    return rc;
}

/* One element item (repeat times) into elem; returns the number written in *k. */
static int load_element(ctx *c, const yaml_doc_node *item, const shaft_defaults *sd,
                        rotor_element *elem, long repeat)
{
    double len, od = sd->od, id = sd->id, kappa;
    int rc;
    yaml_doc_node odn = *item, mn;
    if ((rc = yaml_doc_get_quantity(item, "length", "m", YAML_DOC_POSITIVE, &len, c->d)) ||
        (rc = yaml_doc_opt_quantity(item, "od", "m", YAML_DOC_POSITIVE, od, &od, c->d)) ||
        (rc = yaml_doc_opt_quantity(item, "id", "m", YAML_DOC_NONNEG, id, &id, c->d)) ||
        (rc = get_kappa(c, item, sd->kappa, &kappa)))
        return rc;
    if (!(od > 0))
        return yaml_doc_fail(item, c->d, "missing key 'od'; expected an outer diameter such "
                             "as '30 mm' here or in shaft");
    if (id >= od) {
        yaml_doc_node idn;
        if (!yaml_doc_map_find(item, "id", &idn))
            idn = yaml_doc_map_find(item, "od", &odn) || sd->idn.kind == YAML_DOC_ABSENT
                      ? odn : sd->idn;
        return yaml_doc_fail(&idn, c->d, "inner diameter %g mm is not below the outer %g mm;"
                             " expected id < od", id * 1e3, od * 1e3);
    }
    const material *m = NULL;
    if ((rc = get_material(c, item, sd->material, &m, &mn)) != AMB_OK)
        return rc;
    if (mn.kind == YAML_DOC_ABSENT)
        mn = sd->matn;          /* named by the shaft */
    if (!m)
        return yaml_doc_fail(item, c->d, "missing key 'material'; expected a material name "
                             "here or in shaft");
    if (!(m->E > 0) || !(m->rho > 0) || (!(m->G > 0) && isnan(m->nu)))
        return yaml_doc_fail(&mn, c->d, "material '%s' lacks %s; expected E, density and G "
                             "or nu for a shaft element", m->name,
                             !(m->E > 0) ? "E" : !(m->rho > 0) ? "density" : "G or nu");
    double G = m->G > 0 ? m->G : m->E / (2.0 * (1.0 + m->nu));
    for (long i = 0; i < repeat; i++)
        elem[i] = (rotor_element){ len, od, id, m->E, G, m->rho, kappa };
    return AMB_OK;
}

static int load_shaft(ctx *c, const yaml_doc_node *root)
{
    static const char *const skeys[] = { "material", "od", "id", "kappa", "elements", NULL };
    static const char *const ekeys[] = { "length", "od", "id", "material", "kappa", "repeat",
                                         NULL };
    yaml_doc_node shaft, elems, item;
    shaft_defaults sd = { "", 0, 0, 0, { 0 }, { 0 } };
    int rc;
    if ((rc = yaml_doc_map_need(root, "shaft", "a shaft mapping with elements", &shaft,
                                c->d)) ||
        (rc = check_keys(&shaft, skeys, c->d)) ||
        (rc = yaml_doc_opt_string(&shaft, "material", "", sd.material, sizeof sd.material,
                                  c->d)) ||
        (rc = yaml_doc_opt_quantity(&shaft, "od", "m", YAML_DOC_POSITIVE, 0, &sd.od, c->d)) ||
        (rc = yaml_doc_opt_quantity(&shaft, "id", "m", YAML_DOC_NONNEG, 0, &sd.id, c->d)) ||
        (rc = get_kappa(c, &shaft, 0, &sd.kappa)) ||
        (rc = yaml_doc_map_need(&shaft, "elements", "a list of elements", &elems, c->d)) ||
        (rc = yaml_doc_expect(&elems, YAML_DOC_SEQ, "a list of elements", c->d)))
        return rc;
    yaml_doc_map_find(&shaft, "id", &sd.idn);
    if (yaml_doc_map_find(&shaft, "material", &sd.matn) &&
        !find_material(c, &sd.matn, c->d, sd.material))
        return AMB_EINPUT;
    /* count first (repeat), then fill */
    size_t total = 0;
    yaml_doc_iter it = { 0 };
    while (yaml_doc_seq_next(&elems, &it, &item)) {
        long rep = 1;
        if ((rc = check_keys(&item, ekeys, c->d)) ||
            (rc = yaml_doc_opt_integer(&item, "repeat", 1, ELEM_MAX, 1, &rep, c->d)))
            return rc;
        total += (size_t)rep;
        if (total > ELEM_MAX)
            return yaml_doc_fail(&item, c->d, "more than %d elements; expected fewer",
                                 ELEM_MAX);
    }
    if (total == 0)
        return yaml_doc_fail(&elems, c->d, "no elements; expected at least one");
    rotor_desc *rd = &c->r->rotor;
    rd->elem = amb_calloc(total, sizeof *rd->elem);
    if (!rd->elem)
        return AMB_ENOMEM;
    memset(&it, 0, sizeof it);
    while (yaml_doc_seq_next(&elems, &it, &item)) {
        long rep = 1;
        yaml_doc_opt_integer(&item, "repeat", 1, ELEM_MAX, 1, &rep, c->d);
        if ((rc = load_element(c, &item, &sd, rd->elem + rd->nelem, rep)) != AMB_OK)
            return rc;
        rd->nelem += (size_t)rep;
    }
    c->nnodes = rd->nelem + 1;
    return AMB_OK;
}

/* Id = m (3 (ro^2 + ri^2) + L^2) / 12, Ip = m (ro^2 + ri^2) / 2: a uniform annulus. */
static int load_disk(ctx *c, const yaml_doc_node *item, rotor_disk *dk)
{
    double od = 0, id = 0, len = 0, mass = 0, rho = 0;
    yaml_doc_node n;
    int rc;
    if ((rc = get_node(c, item, "node", &dk->node)) != AMB_OK)
        return rc;
    int geom = yaml_doc_map_find(item, "od", &n) | yaml_doc_map_find(item, "id", &n) |
               yaml_doc_map_find(item, "length", &n);
    int has_mass = yaml_doc_map_find(item, "mass", &n);
    int has_rho = yaml_doc_map_find(item, "density", &n);
    int has_mat = yaml_doc_map_find(item, "material", &n);
    if ((rc = yaml_doc_opt_quantity(item, "mass", "kg", YAML_DOC_POSITIVE, 0, &mass, c->d)))
        return rc;
    if (!geom) {
        if (has_rho || has_mat) {
            yaml_doc_map_find(item, has_rho ? "density" : "material", &n);
            return yaml_doc_fail(&n, c->d, "a %s without a shape; expected od and length "
                                 "with it, or mass, Id and Ip", has_rho ? "density" :
                                 "material");
        }
        if (!has_mass)
            return yaml_doc_fail(item, c->d, "missing key 'mass'; expected a mass such as "
                                 "'1.08 kg' (with Id and Ip), or od, id and length");
        dk->m = mass;
        if ((rc = yaml_doc_opt_quantity(item, "Id", "kg m^2", YAML_DOC_NONNEG, 0, &dk->Id,
                                        c->d)) ||
            (rc = yaml_doc_opt_quantity(item, "Ip", "kg m^2", YAML_DOC_NONNEG, 0, &dk->Ip,
                                        c->d)))
            return rc;
        return AMB_OK;
    }
    if (yaml_doc_map_find(item, "Id", &n) || yaml_doc_map_find(item, "Ip", &n))
        return yaml_doc_fail(&n, c->d, "inertia given with a shape; expected either od, id "
                             "and length (inertias computed) or Id and Ip, not both");
    if ((rc = yaml_doc_get_quantity(item, "od", "m", YAML_DOC_POSITIVE, &od, c->d)) ||
        (rc = yaml_doc_opt_quantity(item, "id", "m", YAML_DOC_NONNEG, 0, &id, c->d)) ||
        (rc = yaml_doc_get_quantity(item, "length", "m", YAML_DOC_POSITIVE, &len, c->d)))
        return rc;
    if (id >= od) {
        yaml_doc_map_find(item, "id", &n);
        return yaml_doc_fail(&n, c->d, "inner diameter %g mm is not below the outer %g mm; "
                             "expected id < od", id * 1e3, od * 1e3);
    }
    if (has_mass + has_rho + has_mat != 1) {
        if (has_mass + has_rho + has_mat == 0)
            return yaml_doc_fail(item, c->d, "missing key 'mass'; expected a mass, a density "
                                 "or a material with the shape");
        yaml_doc_map_find(item, has_mass && has_rho ? "density" : "material", &n);
        return yaml_doc_fail(&n, c->d, "more than one of mass, density and material; "
                             "expected one");
    }
    if (has_rho &&
        (rc = yaml_doc_get_quantity(item, "density", "kg/m^3", YAML_DOC_POSITIVE, &rho, c->d)))
        return rc;
    if (has_mat) {
        const material *m = NULL;
        if ((rc = get_material(c, item, NULL, &m, &n)) != AMB_OK)
            return rc;
        if (!(m->rho > 0))
            return yaml_doc_fail(&n, c->d, "material '%s' has no density; expected one for "
                                 "a disk", m->name);
        rho = m->rho;
    }
    double ro = od / 2, ri = id / 2, r2 = ro * ro + ri * ri;
    dk->m = has_mass ? mass : rho * M_PI * (ro * ro - ri * ri) * len;
    dk->Id = dk->m * (3.0 * r2 + len * len) / 12.0;
    dk->Ip = dk->m * r2 / 2.0;
    if (!isfinite(dk->m) || !isfinite(dk->Id) || !isfinite(dk->Ip) || dk->m > 1e6)
        return yaml_doc_fail(item, c->d, "the shape gives a mass of %g kg and inertias %g, "
                             "%g kg m^2; expected a rotor attachment (at most 1e6 kg)",
                             dk->m, dk->Id, dk->Ip);
    return AMB_OK;
}

static int disk_item(ctx *c, const yaml_doc_node *item, void *elem)
{
    return load_disk(c, item, elem);
}

static int load_disks(ctx *c, const yaml_doc_node *root)
{
    static const char *const keys[] = { "name", "node", "mass", "Id", "Ip", "od", "id",
                                        "length", "density", "material", NULL };
    rotor_desc *rd = &c->r->rotor;
    yaml_doc_node seq;
    void *a;
    int rc = list_alloc(c, root, "disks", "a list of disks", sizeof *rd->disk, &seq, &a);
    rd->disk = a;
    if (rc == AMB_OK)
        rc = list_items(c, &seq, keys, "disks", a, sizeof *rd->disk, &rd->ndisk, disk_item);
    return rc;
}

/* Calibration of one channel: absent or 'none' (identity), or c0, c1, ... with c_k in
 * length/V^k (y = c0 + c1 u + c2 u^2 ..., u in V, y in m). */
static int load_cal(ctx *c, const yaml_doc_node *map, const char *key, acq_poly *p)
{
    yaml_doc_node n, item;
    p->ncoef = 0;
    if (!yaml_doc_map_find(map, key, &n) || yaml_doc_is_word(&n, "none"))
        return AMB_OK;
    int rc = yaml_doc_expect(&n, YAML_DOC_SEQ, "'none' or a list of coefficients such as "
                             "[0 mm, 0.127 mm/V]", c->d);
    if (rc != AMB_OK)
        return rc;
    size_t k = yaml_doc_count(&n);
    if (k < 1 || k > ACQ_POLY_MAX)
        return yaml_doc_fail(&n, c->d, "%zu coefficients; expected 1 to %d", k, ACQ_POLY_MAX);
    yaml_doc_iter it = { 0 };
    while (yaml_doc_seq_next(&n, &it, &item)) {
        char unit[32];
        size_t j = p->ncoef;
        if (j == 0)
            snprintf(unit, sizeof unit, "m");
        else if (j == 1)
            snprintf(unit, sizeof unit, "m/V");
        else
            snprintf(unit, sizeof unit, "m/V^%zu", j);
        if ((rc = yaml_doc_quantity(&item, unit, 0, &p->c[j], c->d)) != AMB_OK)
            return rc;
        p->ncoef++;
    }
    return AMB_OK;
}

/* A log channel name into buf (ACQ_NAME_MAX), not used already by another role: the
 * stations before this one, this station's x (other, may be NULL), key and speed. */
static int get_channel(ctx *c, const yaml_doc_node *map, const char *key, char *buf,
                       const char *other)
{
    yaml_doc_node n;
    int rc = yaml_doc_map_need(map, key, "a log channel name", &n, c->d);
    if (rc == AMB_OK)
        rc = yaml_doc_string(&n, buf, ACQ_NAME_MAX, c->d);
    if (rc != AMB_OK)
        return rc;
    const acq_map *am = &c->r->map;
    char role[64] = "";
    for (size_t i = 0; i < am->nstation && !role[0]; i++) {
        const acq_station *s = &am->station[i];
        if (strcmp(s->xchan, buf) == 0 || strcmp(s->ychan, buf) == 0)
            snprintf(role, sizeof role, "station %s's %s", s->name,
                     strcmp(s->xchan, buf) == 0 ? "x" : "y");
    }
    if (!role[0] && other && strcmp(other, buf) == 0)
        snprintf(role, sizeof role, "this station's x");
    if (!role[0] && am->keychan != buf && strcmp(am->keychan, buf) == 0)
        snprintf(role, sizeof role, "the keyphasor channel");
    if (!role[0] && am->speedchan != buf && strcmp(am->speedchan, buf) == 0)
        snprintf(role, sizeof role, "the speed channel");
    if (role[0])
        return yaml_doc_fail(&n, c->d, "channel '%s' is already %s; expected a channel used "
                             "once", buf, role);
    return AMB_OK;
}

static int sensor_item(ctx *c, const yaml_doc_node *item, void *elem)
{
    acq_station *st = elem;
    int rc;
    if ((rc = get_node(c, item, "node", &st->node)) ||
        (rc = get_channel(c, item, "x", st->xchan, NULL)) ||
        (rc = get_channel(c, item, "y", st->ychan, st->xchan)) ||
        (rc = load_cal(c, item, "x_cal", &st->xcal)) ||
        (rc = load_cal(c, item, "y_cal", &st->ycal)) ||
        (rc = yaml_doc_opt_quantity(item, "clearance", "m", YAML_DOC_NONNEG, 0,
                                    &st->clearance, c->d)))
        return rc;
    rotor_sensor *rs = &c->r->rotor.sensor[c->r->rotor.nsensor++];
    snprintf(rs->name, sizeof rs->name, "%s", st->name);
    rs->node = st->node;
    return AMB_OK;
}

/* The stations of the map, and with each the rotor's sensor (its name and node). */
static int load_sensors(ctx *c, const yaml_doc_node *root)
{
    static const char *const keys[] = { "name", "node", "x", "y", "x_cal", "y_cal",
                                        "clearance", NULL };
    rotor_desc *rd = &c->r->rotor;
    acq_map *am = &c->r->map;
    yaml_doc_node seq;
    void *a;
    int rc = list_alloc(c, root, "sensors", "a list of sensor stations", sizeof *am->station,
                        &seq, &a);
    am->station = a;
    if (rc != AMB_OK || !a)
        return rc;
    if (!(rd->sensor = amb_calloc(yaml_doc_count(&seq), sizeof *rd->sensor)))
        return AMB_ENOMEM;
    return list_items(c, &seq, keys, "sensors", a, sizeof *am->station, &am->nstation,
                      sensor_item);
}

static const struct axis_field {
    const char *key, *unit;
    unsigned flags;
    int required;               /* 0: default 0 */
} pid_fields[] = {
    { "kp", "A/m", YAML_DOC_NONNEG, 1 },
    { "kint", "A/(m s)", YAML_DOC_NONNEG, 0 },
    { "kd", "A s/m", YAML_DOC_NONNEG, 1 },
    { "fb", "rad/s", YAML_DOC_POSITIVE, 1 },
};

static double *pid_slot(rotor_pid *p, size_t i)
{
    double *slot[] = { &p->kp, &p->kint, &p->kd, &p->fb };
    return slot[i];
}

static int load_amb_axes(ctx *c, const yaml_doc_node *item, rotor_amb *a, double ki,
                         double ks)
{
    static const char *const pkeys[] = { "kp", "kint", "kd", "fb", NULL };
    static const char *const akeys[] = { "ki", "ks", "kp", "kint", "kd", "fb", NULL };
    static const char *const axis_name[2] = { "r", "s" };
    yaml_doc_node pid, ax;
    int rc, has_pid = yaml_doc_map_find(item, "pid", &pid);
    if (has_pid && (rc = check_keys(&pid, pkeys, c->d)) != AMB_OK)
        return rc;
    for (int k = 0; k < 2; k++) {
        int has_ax = yaml_doc_map_find(item, axis_name[k], &ax);
        if (has_ax && (rc = check_keys(&ax, akeys, c->d)) != AMB_OK)
            return rc;
        if ((rc = yaml_doc_opt_quantity(&ax, "ki", "N/A", YAML_DOC_POSITIVE, ki, &a->ki[k],
                                        c->d)) ||
            (rc = yaml_doc_opt_quantity(&ax, "ks", "N/m", YAML_DOC_NONNEG, ks, &a->ks[k],
                                        c->d)))
            return rc;
        if (!(a->ki[k] > 0))
            return yaml_doc_fail(item, c->d, "missing key 'ki'; expected a current gain such "
                                 "as '97.95 N/A', or k, i0 and s0 to compute it");
        if (isnan(a->ks[k]))
            return yaml_doc_fail(item, c->d, "missing key 'ks'; expected a negative "
                                 "stiffness such as '0.306 MN/m', or k, i0 and s0");
        for (size_t f = 0; f < sizeof pid_fields / sizeof pid_fields[0]; f++) {
            const struct axis_field *pf = &pid_fields[f];
            double *v = pid_slot(&a->pid[k], f);
            yaml_doc_node n;
            if (has_ax && yaml_doc_map_find(&ax, pf->key, &n))
                rc = yaml_doc_quantity(&n, pf->unit, pf->flags, v, c->d);
            else if (has_pid && yaml_doc_map_find(&pid, pf->key, &n))
                rc = yaml_doc_quantity(&n, pf->unit, pf->flags, v, c->d);
            else if (pf->required)
                rc = yaml_doc_fail(has_pid ? &pid : item, c->d, "missing key '%s' for axis "
                                   "%s; expected it in pid or in %s", pf->key, axis_name[k],
                                   axis_name[k]);
            else
                *v = 0.0;
            if (rc != AMB_OK)
                return rc;
        }
    }
    return AMB_OK;
}

static int load_amb(ctx *c, const yaml_doc_node *item, rotor_amb *a)
{
    yaml_doc_node n;
    double ki = 0, ks = NAN, turns = 0;
    int rc;
    if ((rc = get_node(c, item, "node", &a->node)) ||
        (rc = yaml_doc_opt_quantity(item, "i0", "A", YAML_DOC_POSITIVE, 0, &a->i0, c->d)) ||
        (rc = yaml_doc_opt_quantity(item, "s0", "m", YAML_DOC_POSITIVE, 0, &a->s0, c->d)) ||
        (rc = yaml_doc_opt_quantity(item, "pole_angle", "rad", YAML_DOC_NONNEG, 0,
                                    &a->pole_angle, c->d)) ||
        (rc = yaml_doc_opt_number(item, "turns", YAML_DOC_POSITIVE, 0, &turns, c->d)) ||
        (rc = yaml_doc_opt_quantity(item, "pole_area", "m^2", YAML_DOC_POSITIVE, 0,
                                    &a->pole_area, c->d)) ||
        (rc = yaml_doc_opt_quantity(item, "k", "N m^2/A^2", YAML_DOC_POSITIVE, 0, &a->kmag,
                                    c->d)) ||
        (rc = yaml_doc_opt_quantity(item, "ki", "N/A", YAML_DOC_POSITIVE, 0, &ki, c->d)) ||
        (rc = yaml_doc_opt_quantity(item, "ks", "N/m", YAML_DOC_NONNEG, NAN, &ks, c->d)) ||
        (rc = yaml_doc_opt_quantity(item, "i_max", "A", YAML_DOC_NONNEG, 0, &a->i_max,
                                    c->d)) ||
        (rc = yaml_doc_opt_quantity(item, "amp_bandwidth", "rad/s", YAML_DOC_NONNEG, 0,
                                    &a->amp_bw, c->d)) ||
        (rc = yaml_doc_opt_quantity(item, "delay", "s", YAML_DOC_NONNEG, 0, &a->delay,
                                    c->d)) ||
        (rc = yaml_doc_opt_quantity(item, "axis_angle", "rad", 0, c->axis_angle,
                                    &a->axis_angle, c->d)))
        return rc;
    a->turns = turns;
    if (a->pole_angle >= M_PI / 2 && yaml_doc_map_find(item, "pole_angle", &n))
        return yaml_doc_fail(&n, c->d, "pole angle of 90 deg or more; expected an angle "
                             "below 90 deg such as '22.5 deg'");
    if (!(a->kmag > 0)) {
        if (ki > 0 && a->i0 > 0 && a->s0 > 0)
            a->kmag = ki * a->s0 * a->s0 / (4.0 * a->i0);        /* eq. 2.10 */
        else if (turns > 0 && a->pole_area > 0)
            a->kmag = MU0 * turns * turns * a->pole_area * cos(a->pole_angle) / 4.0; /* 2.5 */
    }
    if (a->kmag > 0 && a->i0 > 0 && a->s0 > 0) {
        if (!(ki > 0))
            ki = 4.0 * a->kmag * a->i0 / (a->s0 * a->s0);                   /* eq. 2.10 */
        if (isnan(ks))
            ks = 4.0 * a->kmag * a->i0 * a->i0 / (a->s0 * a->s0 * a->s0);   /* eq. 2.10 */
    }
    if (yaml_doc_map_find(item, "sensor", &n)) {
        char name[32];
        if ((rc = yaml_doc_string(&n, name, sizeof name, c->d)) != AMB_OK)
            return rc;
        const acq_map *am = &c->r->map;
        size_t i = 0;
        while (i < am->nstation && strcmp(am->station[i].name, name) != 0)
            i++;
        if (i == am->nstation)
            return yaml_doc_fail(&n, c->d, "unknown sensor station '%s'; expected the name "
                                 "of one of the sensors", name);
        a->sensor_node = am->station[i].node;
    } else {
        a->sensor_node = a->node;           /* collocated */
    }
    return load_amb_axes(c, item, a, ki, ks);
}

static int amb_item(ctx *c, const yaml_doc_node *item, void *elem)
{
    return load_amb(c, item, elem);
}

static int load_ambs(ctx *c, const yaml_doc_node *root)
{
    static const char *const keys[] = { "name", "node", "sensor", "ki", "ks", "i0", "s0",
                                        "pole_angle", "turns", "pole_area", "k", "i_max",
                                        "amp_bandwidth", "delay", "axis_angle", "pid", "r",
                                        "s", NULL };
    rotor_desc *rd = &c->r->rotor;
    yaml_doc_node seq;
    void *a;
    int rc = list_alloc(c, root, "ambs", "a list of magnetic bearings", sizeof *rd->amb, &seq,
                        &a);
    rd->amb = a;
    if (rc == AMB_OK)
        rc = list_items(c, &seq, keys, "ambs", a, sizeof *rd->amb, &rd->namb, amb_item);
    return rc;
}

static int load_channels(ctx *c, const yaml_doc_node *root)
{
    static const char *const kkeys[] = { "channel", "threshold", "hysteresis", NULL };
    static const char *const skeys[] = { "channel", NULL };
    acq_map *am = &c->r->map;
    yaml_doc_node n;
    int rc;
    if (yaml_doc_map_find(root, "keyphasor", &n)) {
        if ((rc = check_keys(&n, kkeys, c->d)) ||
            (rc = get_channel(c, &n, "channel", am->keychan, NULL)) ||
            (rc = yaml_doc_get_quantity(&n, "threshold", "V", 0, &am->key_threshold, c->d)) ||
            (rc = yaml_doc_opt_quantity(&n, "hysteresis", "V", YAML_DOC_NONNEG, 0,
                                        &am->key_hysteresis, c->d)))
            return rc;
    }
    if (yaml_doc_map_find(root, "speed", &n)) {
        if ((rc = check_keys(&n, skeys, c->d)) ||
            (rc = get_channel(c, &n, "channel", am->speedchan, NULL)))
            return rc;
    }
    return AMB_OK;
}

static int plane_item(ctx *c, const yaml_doc_node *item, void *elem)
{
    bal_plane *p = elem;
    long holes = 0;
    int rc;
    if ((rc = get_node(c, item, "node", &p->node)) ||
        (rc = yaml_doc_opt_integer(item, "holes", 0, 360, 0, &holes, c->d)) ||
        (rc = yaml_doc_get_quantity(item, "radius", "m", YAML_DOC_POSITIVE, &p->hole_radius,
                                    c->d)) ||
        (rc = yaml_doc_opt_quantity(item, "hole0_angle", "rad", 0, 0, &p->hole0_angle, c->d)) ||
        (rc = yaml_doc_opt_quantity(item, "trial_max", "kg", YAML_DOC_NONNEG, 0,
                                    &p->trial_max, c->d)) ||
        (rc = yaml_doc_opt_quantity(item, "correction_max", "kg", YAML_DOC_NONNEG, 0,
                                    &p->corr_max, c->d)))
        return rc;
    p->nholes = (size_t)holes;
    return AMB_OK;
}

static int load_planes(ctx *c, const yaml_doc_node *root)
{
    static const char *const keys[] = { "name", "node", "holes", "radius", "hole0_angle",
                                        "trial_max", "correction_max", NULL };
    rig *r = c->r;
    yaml_doc_node seq;
    void *a;
    int rc = list_alloc(c, root, "planes", "a list of balancing planes", sizeof *r->plane,
                        &seq, &a);
    r->plane = a;
    if (rc == AMB_OK)
        rc = list_items(c, &seq, keys, "planes", a, sizeof *r->plane, &r->nplane, plane_item);
    return rc;
}

static int load_damping(ctx *c, const yaml_doc_node *root)
{
    static const char *const keys[] = { "modal_ratio", "eta_v", "eta_h", NULL };
    rotor_damping *dm = &c->r->rotor.damping;
    yaml_doc_node n, v;
    int rc;
    dm->modal_ratio = 0.005;
    if (!yaml_doc_map_find(root, "damping", &n))
        return AMB_OK;
    if ((rc = check_keys(&n, keys, c->d)) ||
        (rc = yaml_doc_opt_quantity(&n, "modal_ratio", "", YAML_DOC_NONNEG, 0.005,
                                    &dm->modal_ratio, c->d)) ||
        (rc = yaml_doc_opt_quantity(&n, "eta_v", "s", YAML_DOC_NONNEG, 0, &dm->eta_v, c->d)) ||
        (rc = yaml_doc_opt_number(&n, "eta_h", YAML_DOC_NONNEG, 0, &dm->eta_h, c->d)))
        return rc;
    if (dm->modal_ratio >= 1.0 && yaml_doc_map_find(&n, "modal_ratio", &v))
        return yaml_doc_fail(&v, c->d, "damping ratio %g; expected a ratio below 1 such as "
                             "0.005", dm->modal_ratio);
    return AMB_OK;
}

static int load_doc(const yaml_doc *doc, rig *r, amb_diag *d)
{
    static const char *const keys[] = { "version", "name", "sample_rate", "axis_angle",
                                        "materials", "shaft", "disks", "ambs", "sensors",
                                        "keyphasor", "speed", "planes", "damping",
                                        "daq", "channels", "gravity", NULL };   /* daq: read by cli_daq.c */
    ctx c = { d, r, NULL, 0, 0, M_PI / 4 };
    yaml_doc_node root = yaml_doc_root(doc);
    long version = 1;
    int rc;
    if ((rc = yaml_doc_expect(&root, YAML_DOC_MAP, "a mapping of rig sections (shaft, "
                              "disks, ambs, ...)", d)) ||
        (rc = check_keys(&root, keys, d)) ||
        (rc = yaml_doc_opt_integer(&root, "version", 1, 1, 1, &version, d)) ||
        (rc = yaml_doc_opt_string(&root, "name", "", r->name, sizeof r->name, d)) ||
        (rc = yaml_doc_opt_quantity(&root, "sample_rate", "Hz", YAML_DOC_POSITIVE, 0,
                                    &r->fs_hz, d)) ||
        (rc = yaml_doc_opt_quantity(&root, "axis_angle", "rad", 0, M_PI / 4, &c.axis_angle,
                                    d)) ||
        (rc = load_materials(&c, &root)) ||
        (rc = load_shaft(&c, &root)) ||
        (rc = load_disks(&c, &root)) ||
        (rc = load_sensors(&c, &root)) ||
        (rc = load_ambs(&c, &root)) ||
        (rc = load_channels(&c, &root)) ||
        (rc = load_planes(&c, &root)) ||
        (rc = load_damping(&c, &root)) ||
        (rc = rig_channels_load(&root, r, d)) ||
        (rc = rig_gravity_load(&root, r, d)))
        goto done;
    r->map.axis_angle = c.axis_angle;
done:
    amb_free(c.mat);
    return rc;
}

static int load(const char *name, const char *text, size_t len, int from_file, rig **out,
                amb_diag *d)
{
    yaml_doc *doc = NULL;
    rig *r = NULL;
    *out = NULL;
    int rc = from_file ? yaml_doc_load(name, &doc, d)
                       : yaml_doc_load_string(name, text, len, &doc, d);
    if (rc != AMB_OK)
        goto done;
    rc = AMB_ENOMEM;
    r = amb_calloc(1, sizeof *r);
    if (!r)
        goto done;
    rc = load_doc(doc, r, d);
    if (rc == AMB_OK) {
        *out = r;
        r = NULL;
    }
done:
    rig_free(r);
    yaml_doc_free(doc);
    return rc;
}

int rig_load(const char *path, rig **out, amb_diag *diag)
{
    return load(path, NULL, 0, 1, out, diag);
}

int rig_load_string(const char *name, const char *text, size_t len, rig **out,
                    amb_diag *diag)
{
    return load(name, text, len, 0, out, diag);
}

rig *rig_free(rig *r)
{
    if (!r)
        return NULL;
    amb_free(r->rotor.elem);
    amb_free(r->rotor.disk);
    amb_free(r->rotor.amb);
    amb_free(r->rotor.sensor);
    amb_free(r->map.station);
    acq_chmap_release(&r->chmap);
    amb_free(r->plane);
    amb_free(r);
    return NULL;
}
