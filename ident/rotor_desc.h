/* rotor_desc.h - the rotor-bearing system as the FE model sees it: plain data, SI units.
 *
 * src/ fills it from the rig description (YAML); ident/ builds matrices from it.
 * Nodes are numbered from 0 here (the rig file numbers them from 1); node i sits at
 * z_i = sum of the lengths of elements 0..i-1, z from the drive end (docs/conventions.md).
 * DOF order per node: x, y, rotation about x (phi_x), rotation about y (phi_y);
 * node i owns global DOFs 4i..4i+3.
 */
#ifndef ROTOR_DESC_H
#define ROTOR_DESC_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rotor_element {
    double length;      /* m */
    double od, id;      /* m, outer and inner diameter (id = 0 for solid) */
    double E;           /* Pa, Young's modulus */
    double G;           /* Pa, shear modulus */
    double rho;         /* kg/m^3 */
    double kappa;       /* shear coefficient (0: take the solid/hollow circle formula) */
} rotor_element;

typedef struct rotor_disk {
    char name[32];      /* "disk1", "core A", ... */
    size_t node;        /* 0-based */
    double m;           /* kg */
    double Id;          /* kg m^2, diametral (transverse) inertia */
    double Ip;          /* kg m^2, polar inertia */
} rotor_disk;

/* One PID, thesis eq. 3.6 / docs/conventions.md: i = -(kp x + kint int x + kd fb/(s+fb) s x). */
typedef struct rotor_pid {
    double kp;          /* A/m */
    double kint;        /* A/(m s) */
    double kd;          /* A s/m */
    double fb;          /* rad/s, derivative filter corner */
} rotor_pid;

enum { ROTOR_AXIS_R = 0, ROTOR_AXIS_S = 1 };

typedef struct rotor_amb {
    char name[32];      /* "A", "B" */
    size_t node;        /* bearing node, 0-based */
    size_t sensor_node; /* node whose displacement the controller reads (non-collocation) */
    double axis_angle;  /* rad, angle of the r axis from +x (pi/4 for docs/conventions.md's r/s) */
    double ki[2];       /* N/A, current gain per axis r, s (thesis eq. 2.10) */
    double ks[2];       /* N/m, negative stiffness per axis (positive number; force +ks x) */
    rotor_pid pid[2];   /* per axis r, s */
    double i0;          /* A, bias current */
    double s0;          /* m, nominal air gap */
    double kmag;        /* N m^2/A^2, force constant k of eq. 2.8 (0: from ki, i0, s0) */
    double i_max;       /* A, coil current limit (0: none) */
    double amp_bw;      /* rad/s, current-amplifier bandwidth (0: ideal amplifier) */
    double delay;       /* s, controller delay (e.g. one sample of 5 kHz = 2e-4; 0: none) */
    /* design data, informational: kmag = mu0 n^2 Ap cos(alpha)/4, thesis eq. 2.5
     * (0: not given) */
    double pole_angle;  /* rad, pole angle alpha */
    double turns;       /* n, turns of each coil */
    double pole_area;   /* m^2, effective pole area Ap */
} rotor_amb;

typedef struct rotor_sensor {
    char name[32];      /* station name, "A", "B" */
    size_t node;        /* 0-based */
} rotor_sensor;

typedef struct rotor_damping {
    double modal_ratio; /* modal damping ratio of the flexural (free-free) modes, e.g. 0.005 */
    double eta_v;       /* s, viscous internal damping coefficient of eq. 3.3 (0: off) */
    double eta_h;       /* hysteretic loss factor of eq. 3.3 (0: off) */
} rotor_damping;

typedef struct rotor_desc {
    size_t nelem;
    rotor_element *elem;    /* nelem; nodes = nelem + 1 */
    size_t ndisk;
    rotor_disk *disk;       /* ndisk */
    size_t namb;
    rotor_amb *amb;         /* namb */
    size_t nsensor;
    rotor_sensor *sensor;   /* nsensor */
    rotor_damping damping;
} rotor_desc;

/* An unbalance: mass m at radius e on node, at angle alpha (docs/conventions.md convention). */
typedef struct rotor_unbalance {
    size_t node;        /* 0-based */
    double m;           /* kg */
    double e;           /* m */
    double alpha;       /* rad, from the zero mark in the direction of rotation */
} rotor_unbalance;

/* Number of nodes (nelem + 1) and the axial position of node i, m from the drive end. */
size_t rotor_desc_nnodes(const rotor_desc *d);
double rotor_desc_node_z(const rotor_desc *d, size_t node);
/* Total mass of shaft and disks, kg. */
double rotor_desc_mass(const rotor_desc *d);

#ifdef __cplusplus
}
#endif
#endif
