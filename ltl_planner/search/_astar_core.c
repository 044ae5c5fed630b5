/* Compiled A* of the LTL-constrained footstep planner (paper Sec. V, Algorithm 1).
 *
 * The same search as ltl_planner/search/astar.py + successors.py + lattice.py + the "levelset"
 * heuristic lookup and turn_bound.py, written so that every floating-point operation happens in the
 * same order as in the Python engine (build with -ffp-contract=off): both engines expand the same
 * nodes in the same order and return the same plan (tests/ltl_planner/test_search_compiled.py).
 * Why compiled: the Python engine spends 20-35 us per expansion (docs/planner.md); this one ~1 us.
 *
 * What stays in Python, reached through callbacks (rare: cached on first use or only near terrain
 * edges): keyframe rules and primitives (a "template" per start speed, start height and action
 * set), step costs per distinct rise, exact foot checks and environment actions in the buckets
 * where the precomputed grids do not know the answer, and should_stop. The search runs with the
 * GIL released and takes it back only for those callbacks, so other Python threads keep running.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* ------------------------------------------------------------------------------------------ */
/* Buffers                                                                                      */

typedef struct {
    Py_buffer view;
    int held;
} Buf;

static int get_buf(PyObject *obj, Buf *b, const char *fmt, const char *name) {
    if (PyObject_GetBuffer(obj, &b->view, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT) < 0) {
        PyErr_Format(PyExc_TypeError, "%s: expected a C-contiguous array", name);
        return -1;
    }
    b->held = 1;
    const char *f = b->view.format ? b->view.format : "B";
    if (f[0] == '<' || f[0] == '=' || f[0] == '@') f++;
    if (strcmp(f, fmt) != 0 && !(fmt[0] == 'q' && strcmp(f, "l") == 0 && sizeof(long) == 8)) {
        PyErr_Format(PyExc_TypeError, "%s: expected item format '%s', got '%s'", name, fmt, f);
        return -1;
    }
    return 0;
}

static void release_buf(Buf *b) {
    if (b->held) {
        PyBuffer_Release(&b->view);
        b->held = 0;
    }
}

#define DPTR(b) ((const double *)(b).view.buf)
#define QPTR(b) ((const int64_t *)(b).view.buf)
#define NITEMS(b) ((Py_ssize_t)((b).view.len / (b).view.itemsize))

/* ------------------------------------------------------------------------------------------ */
/* Templates: the usable primitives of one (v0, z0, action set), from the Python callback         */

typedef struct {
    double v0, z0;
    int64_t action;
    int ngroups;
    double reach;
    const double *samples;      /* local x of every sample, groups concatenated */
    const int64_t *starts;      /* ngroups + 1 */
    const double *group;        /* ngroups x 3: step length, v1, z1 */
    const int64_t *var_start;   /* ngroups + 1 into the variant arrays */
    const double *var_dpsi;     /* heading change of each variant [rad] */
    const int64_t *var_id;      /* global variant id (Python keeps the keyframe and primitive) */
    Buf bufs[6];
} Template;

typedef struct {
    int64_t variant;
    double rise;
    double cost;
    int used;
} CostEntry;

/* ------------------------------------------------------------------------------------------ */
/* Search state                                                                                 */

/* 72 bytes: the paper-faithful baseline (no duplicate detection) stores tens of millions. The
 * step's rise and cost are not stored: rise = z - parent z is the same double the expansion
 * computed, and the cost is read back from the cost cache when the plan is returned. */
typedef struct {
    double x, y, z, heading, v0, z0, g;
    int32_t q, parent, variant;
    int32_t entry; /* lattice entry, -1 without duplicate detection */
} Node;

#define MAX_STORED INT32_MAX

typedef struct {
    double f, neg_g;
    int64_t counter;
    int64_t node;
} HeapItem;

typedef struct {
    int32_t q, ih;
    int64_t ix, iy;
    double v0, z0;
} Key;

typedef struct {
    Key key;
    double best_g;
    int closed;
} Entry;

typedef struct {
    /* automaton */
    int nq, nletters;
    const int64_t *table;
    const uint8_t *sink_flags, *accepting_flags;
    /* heuristic field (nq, hx, hy) */
    const double *field;
    int64_t hx, hy;
    double hox, hoy, hcell;
    /* turn bound */
    int turn_enabled;
    double cost_per_rad;
    const int64_t *tb_mode;        /* per q: 0 value bound, 1 chain */
    const int64_t *tb_vbox_start;  /* nq + 1 */
    const double *tb_vbox;         /* 4 per box */
    const int64_t *tb_pair_start;  /* nq + 1 */
    const int64_t *tb_pair_has_later;
    const int64_t *tb_b1_start;    /* npairs + 1 */
    const double *tb_b1;           /* 4 per b1 */
    const int64_t *tb_arc_start;   /* nb1 + 1 */
    const double *tb_arc;          /* 3 per arc: mid, half, is_none */
    /* geometry */
    double inner[4];
    int nobs;
    const double *obs;             /* 4 per obstacle */
    int nreg;
    const double *reg;             /* 5 per region: bit, x0, y0, x1, y1 */
    const int64_t *reg_poly_start; /* nreg + 1 into poly vertices (empty: exact axis box) */
    const double *poly;            /* 2 per vertex */
    double max_rise;
    /* terrain (Terrain.height_scalar, Environment.foot_placement_ok, Terrain.actions_at) */
    int npieces;
    const double *pieces;          /* 13 per piece, highest precedence first: x0 y0 x1 y1 height is_ramp
                                      start_x start_y ux uy start_height end_height length */
    double ground_height;
    int64_t ground_action;         /* action bit index; indices follow the names' sort order */
    int nlevels;
    const double *levels;          /* 6 per level, file order: x0 y0 x1 y1 height action */
    int nslopes;
    const double *slopes;          /* 6 per stairs then ramp: x0 y0 x1 y1 approach action */
    double bounds[4], clearance, edge_margin, max_foot_slope;
    const double *raw_obstacles;   /* 4 per obstacle, not inflated */
    /* robot footholds (ltl_planner/environment/footholds.py step_ok); fh_enabled 0: the paper's check */
    int fh_enabled;
    double fh_half, fh_drop, fh_base, fh_per, fh_lat, fh_clear, fh_bucket, fh_tol, fh_slope;
    double fh_leg_ahead, fh_leg_behind, fh_leg_clear, fh_step_to, fh_drop_per;
    int fh_npieces;
    const double *fh_pieces;       /* 6 per piece, highest precedence first: x0 y0 x1 y1 height ramp(-1) */
    const double *fh_ramps;        /* 7 per ramp: start_x start_y ux uy start_height end_height length */
    const double *fh_cells;        /* 6 per cell: x0 y0 x1 y1 height ramp(-1) */
    const int64_t *fh_bucket_start; /* nx * ny + 1 into fh_bucket_cells */
    const int64_t *fh_bucket_cells;
    const int64_t *fh_bucket_uniform;
    int64_t fh_nx, fh_ny;
    /* lattice */
    int lattice;
    double inv_p, inv_h;
    int64_t bins;
    /* callbacks */
    PyObject *cb_template, *cb_cost, *cb_stop;
    PyThreadState *thread_state;
    /* caches */
    Template *templates;
    int ntemplates, cap_templates;
    CostEntry *costs;
    int64_t cost_cap, cost_count;
    /* pools */
    Node *nodes;
    int64_t nnodes, cap_nodes;
    HeapItem *heap;
    int64_t nheap, cap_heap;
    Entry *entries;
    int64_t nentries, cap_entries;
    int64_t *slots;
    int64_t slot_cap;
    /* scratch */
    double *xs, *ys;
    int64_t *masks;
    uint8_t *bad;
    int64_t scratch_cap;
    uint8_t *bad_group;
    int bad_group_cap;
} Search;

enum { ERR_NONE = 0, ERR_PYTHON = 1, ERR_MEMORY = 2 };

/* ------------------------------------------------------------------------------------------ */
/* GIL                                                                                          */

static void gil_take(Search *s) { PyEval_RestoreThread(s->thread_state); }
static void gil_drop(Search *s) { s->thread_state = PyEval_SaveThread(); }

/* ------------------------------------------------------------------------------------------ */
/* Growth                                                                                       */

static int grow(void **array, int64_t *cap, int64_t need, size_t item) {
    if (need <= *cap) return 0;
    int64_t n = *cap ? *cap : 1024;
    while (n < need) n *= 2;
    void *p = realloc(*array, (size_t)n * item);
    if (!p) return -1;
    *array = p;
    *cap = n;
    return 0;
}

/* ------------------------------------------------------------------------------------------ */
/* Lattice hash (lattice.py values_key_function)                                                */

static uint64_t mix(uint64_t h, uint64_t v) {
    h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    return h;
}

static uint64_t bits_of(double d) {
    uint64_t u;
    if (d == 0.0) d = 0.0; /* -0.0 == 0.0 as a Python dict key */
    memcpy(&u, &d, sizeof u);
    return u;
}

static uint64_t key_hash(const Key *k) {
    uint64_t h = (uint64_t)k->q * 0x100000001b3ULL;
    h = mix(h, (uint64_t)k->ix);
    h = mix(h, (uint64_t)k->iy);
    h = mix(h, (uint64_t)k->ih);
    h = mix(h, bits_of(k->v0));
    h = mix(h, bits_of(k->z0));
    /* splitmix64 finaliser: the lattice indices are small integers; spread them over all bits. */
    h ^= h >> 30;
    h *= 0xbf58476d1ce4e5b9ULL;
    h ^= h >> 27;
    h *= 0x94d049bb133111ebULL;
    return h ^ (h >> 31);
}

static int key_equal(const Key *a, const Key *b) {
    return a->q == b->q && a->ix == b->ix && a->iy == b->iy && a->ih == b->ih && a->v0 == b->v0 &&
           a->z0 == b->z0;
}

static void make_key(const Search *s, Key *k, int q, double x, double y, double heading, double v0, double z0) {
    k->q = q;
    k->ix = (int64_t)nearbyint(x * s->inv_p); /* Python round(): half to even */
    k->iy = (int64_t)nearbyint(y * s->inv_p);
    int64_t ih = (int64_t)nearbyint(remainder(heading, 2.0 * M_PI) * s->inv_h);
    ih %= s->bins;
    if (ih < 0) ih += s->bins;
    k->ih = (int32_t)ih;
    k->v0 = v0;
    k->z0 = z0;
}

static int rehash(Search *s) {
    int64_t cap = s->slot_cap ? s->slot_cap * 2 : 1 << 16;
    int64_t *slots = malloc((size_t)cap * sizeof(int64_t));
    if (!slots) return -1;
    for (int64_t i = 0; i < cap; i++) slots[i] = -1;
    for (int64_t e = 0; e < s->nentries; e++) {
        uint64_t h = key_hash(&s->entries[e].key) & (uint64_t)(cap - 1);
        while (slots[h] >= 0) h = (h + 1) & (uint64_t)(cap - 1);
        slots[h] = e;
    }
    free(s->slots);
    s->slots = slots;
    s->slot_cap = cap;
    return 0;
}

/* The entry of key k, created (best_g = +inf) when absent; -1 on out of memory. */
static int64_t entry_of(Search *s, const Key *k) {
    if ((s->nentries + 1) * 2 > s->slot_cap && rehash(s) < 0) return -1;
    uint64_t mask = (uint64_t)(s->slot_cap - 1);
    uint64_t h = key_hash(k) & mask;
    while (s->slots[h] >= 0) {
        int64_t e = s->slots[h];
        if (key_equal(&s->entries[e].key, k)) return e;
        h = (h + 1) & mask;
    }
    if (s->nentries >= MAX_STORED ||
        grow((void **)&s->entries, &s->cap_entries, s->nentries + 1, sizeof(Entry)) < 0)
        return -1;
    int64_t e = s->nentries++;
    s->entries[e].key = *k;
    s->entries[e].best_g = INFINITY;
    s->entries[e].closed = 0;
    s->slots[h] = e;
    return e;
}

/* ------------------------------------------------------------------------------------------ */
/* Heap ordered like Python's tuples (f, -g, counter)                                           */

static int item_less(const HeapItem *a, const HeapItem *b) {
    if (a->f != b->f) return a->f < b->f;
    if (a->neg_g != b->neg_g) return a->neg_g < b->neg_g;
    return a->counter < b->counter;
}

static int heap_push(Search *s, HeapItem item) {
    if (grow((void **)&s->heap, &s->cap_heap, s->nheap + 1, sizeof(HeapItem)) < 0) return -1;
    int64_t i = s->nheap++;
    while (i > 0) {
        int64_t p = (i - 1) / 2;
        if (!item_less(&item, &s->heap[p])) break;
        s->heap[i] = s->heap[p];
        i = p;
    }
    s->heap[i] = item;
    return 0;
}

static HeapItem heap_pop(Search *s) {
    HeapItem top = s->heap[0];
    HeapItem last = s->heap[--s->nheap];
    int64_t i = 0, n = s->nheap;
    for (;;) {
        int64_t l = 2 * i + 1;
        if (l >= n) break;
        int64_t c = l;
        if (l + 1 < n && item_less(&s->heap[l + 1], &s->heap[l])) c = l + 1;
        if (!item_less(&s->heap[c], &last)) break;
        s->heap[i] = s->heap[c];
        i = c;
    }
    if (n > 0) s->heap[i] = last;
    return top;
}

/* ------------------------------------------------------------------------------------------ */
/* Heuristic: GridHeuristic.lookup + TurnBound.chain_value / value                              */

static double py_max0(double v) { return v > 0.0 ? v : 0.0; } /* max(0.0, v) */

static int ray_hits_box(double x, double y, double c, double s, double x0, double y0, double x1, double y1) {
    double t_lo = 0.0, t_hi = INFINITY;
    double origin[2] = {x, y}, direction[2] = {c, s}, lo[2] = {x0, y0}, hi[2] = {x1, y1};
    for (int a = 0; a < 2; a++) {
        if (fabs(direction[a]) < 1e-15) {
            if (origin[a] < lo[a] || origin[a] > hi[a]) return 0;
            continue;
        }
        double ta = (lo[a] - origin[a]) / direction[a], tb = (hi[a] - origin[a]) / direction[a];
        if (ta > tb) {
            double t = ta;
            ta = tb;
            tb = t;
        }
        t_lo = ta > t_lo ? ta : t_lo; /* max(t_lo, ta) */
        t_hi = tb < t_hi ? tb : t_hi; /* min(t_hi, tb) */
        if (t_lo > t_hi) return 0;
    }
    return 1;
}

/* _arc: 0 when (x, y) is inside the box, else 1 with the centre direction and half width. */
static int arc_of(double x, double y, const double *box, double *mid, double *half) {
    double x0 = box[0], y0 = box[1], x1 = box[2], y1 = box[3];
    double ax, ay, bx, by;
    if (x < x0) {
        if (y < y0) { ax = x1; ay = y0; bx = x0; by = y1; }
        else if (y > y1) { ax = x0; ay = y0; bx = x1; by = y1; }
        else { ax = x0; ay = y0; bx = x0; by = y1; }
    } else if (x > x1) {
        if (y < y0) { ax = x1; ay = y1; bx = x0; by = y0; }
        else if (y > y1) { ax = x0; ay = y1; bx = x1; by = y0; }
        else { ax = x1; ay = y1; bx = x1; by = y0; }
    } else if (y < y0) { ax = x1; ay = y0; bx = x0; by = y0; }
    else if (y > y1) { ax = x0; ay = y1; bx = x1; by = y1; }
    else return 0;
    double angle_a = atan2(ay - y, ax - x);
    double span = remainder(atan2(by - y, bx - x) - angle_a, 2.0 * M_PI);
    *mid = angle_a + span / 2.0;
    *half = fabs(span) / 2.0;
    return 1;
}

static double turn_value(const Search *s, int q, double x, double y, double heading) {
    int64_t b0 = s->tb_vbox_start[q], b1 = s->tb_vbox_start[q + 1];
    if (b0 == b1) return 0.0;
    double c = cos(heading), sn = sin(heading);
    double best = M_PI;
    for (int64_t b = b0; b < b1; b++) {
        const double *box = s->tb_vbox + 4 * b;
        double x0 = box[0], y0 = box[1], x1 = box[2], y1 = box[3];
        if (x0 <= x && x <= x1 && y0 <= y && y <= y1) return 0.0;
        if (ray_hits_box(x, y, c, sn, x0, y0, x1, y1)) return 0.0;
        double corners[4][2] = {{x0, y0}, {x1, y0}, {x0, y1}, {x1, y1}};
        for (int k = 0; k < 4; k++) {
            double dx = corners[k][0] - x, dy = corners[k][1] - y;
            double angle = fabs(atan2(c * dy - sn * dx, c * dx + sn * dy));
            if (angle < best) best = angle;
        }
    }
    return s->cost_per_rad * best;
}

static double turn_chain(const Search *s, int q, double x, double y, double heading) {
    if (!s->tb_mode[q]) return turn_value(s, q, x, y, heading);
    double best = INFINITY;
    for (int64_t p = s->tb_pair_start[q]; p < s->tb_pair_start[q + 1]; p++) {
        for (int64_t e = s->tb_b1_start[p]; e < s->tb_b1_start[p + 1]; e++) {
            double mid1, half1;
            if (!arc_of(x, y, s->tb_b1 + 4 * e, &mid1, &half1)) return 0.0;
            double turn = py_max0(fabs(remainder(heading - mid1, 2.0 * M_PI)) - half1);
            if (turn >= best) continue;
            double gap = 0.0;
            if (s->tb_pair_has_later[p]) {
                gap = M_PI;
                for (int64_t a = s->tb_arc_start[e]; a < s->tb_arc_start[e + 1]; a++) {
                    const double *arc = s->tb_arc + 3 * a;
                    double g2;
                    if (arc[2] != 0.0) {
                        g2 = 0.0;
                    } else {
                        double apart = fabs(remainder(mid1 - arc[0], 2 * M_PI));
                        g2 = py_max0(apart - half1 - arc[1]);
                    }
                    if (g2 < gap) gap = g2; /* min(gap, g2) */
                    if (gap == 0.0) break;
                }
            }
            if (turn + gap < best) best = turn + gap;
        }
    }
    return s->cost_per_rad * best;
}

static double heuristic(const Search *s, int q, double x, double y, double heading) {
    int64_t i = (int64_t)((x - s->hox) / s->hcell);
    int64_t j = (int64_t)((y - s->hoy) / s->hcell);
    i = i < 0 ? 0 : (i > s->hx - 1 ? s->hx - 1 : i);
    j = j < 0 ? 0 : (j > s->hy - 1 ? s->hy - 1 : j);
    double value = s->field[((int64_t)q * s->hx + i) * s->hy + j];
    if (s->turn_enabled && value != INFINITY) value += turn_chain(s, q, x, y, heading);
    return value;
}

/* ------------------------------------------------------------------------------------------ */
/* Callbacks (GIL taken inside)                                                                  */

static double height_scalar(const Search *s, double x, double y) {
    for (int k = 0; k < s->npieces; k++) {
        const double *p = s->pieces + 13 * k;
        if (p[0] <= x && x <= p[2] && p[1] <= y && y <= p[3]) {
            if (p[5] == 0.0) return p[4];
            double along = (x - p[6]) * p[8] + (y - p[7]) * p[9];
            return p[10] + (p[11] - p[10]) * along / p[12];
        }
    }
    return s->ground_height;
}

static int point_in_collision(const Search *s, double x, double y) {
    double c = s->clearance;
    const double *b = s->bounds;
    if (!(b[0] + c <= x && x <= b[2] - c && b[1] + c <= y && y <= b[3] - c)) return 1;
    for (int k = 0; k < s->nobs; k++) {
        const double *o = s->raw_obstacles + 4 * k;
        if (o[0] - c <= x && x <= o[2] + c && o[1] - c <= y && y <= o[3] + c) return 1;
    }
    return 0;
}

/* 1 and *height when a foot may stand at (x, y) (Environment.foot_placement_ok), else 0. */
static int foot_height(const Search *s, double x, double y, double *height) {
    if (point_in_collision(s, x, y)) return 0;
    double m = s->edge_margin;
    double around[5] = {height_scalar(s, x, y), height_scalar(s, x + m, y), height_scalar(s, x - m, y),
                        height_scalar(s, x, y + m), height_scalar(s, x, y - m)};
    double hi = around[0], lo = around[0];
    for (int k = 1; k < 5; k++) {
        if (around[k] > hi) hi = around[k];
        if (around[k] < lo) lo = around[k];
    }
    if (!(hi - lo <= s->max_foot_slope * 2.0 * m)) return 0;
    *height = around[0];
    return 1;
}

/* Bit mask of the environment actions at (x, y) (Terrain.actions_at, eq. 6). */
static int64_t actions_at(const Search *s, double x, double y) {
    int64_t level_action = -1;
    for (int k = 0; k < s->nslopes && level_action < 0; k++) {
        const double *p = s->slopes + 6 * k;
        if (p[0] <= x && x <= p[2] && p[1] <= y && y <= p[3]) {
            /* On stairs or a ramp: the level nearest in height, ties to the smaller name. */
            double z = height_scalar(s, x, y);
            double best = fabs(s->ground_height - z);
            int64_t best_action = s->ground_action;
            for (int l = 0; l < s->nlevels; l++) {
                const double *lv = s->levels + 6 * l;
                double d = fabs(lv[4] - z);
                int64_t a = (int64_t)lv[5];
                if (d < best || (d == best && a < best_action)) {
                    best = d;
                    best_action = a;
                }
            }
            level_action = best_action;
        }
    }
    if (level_action < 0) {
        level_action = s->ground_action;
        for (int l = 0; l < s->nlevels; l++) {
            const double *lv = s->levels + 6 * l;
            if (lv[0] <= x && x <= lv[2] && lv[1] <= y && y <= lv[3]) level_action = (int64_t)lv[5];
        }
    }
    int64_t mask = (int64_t)1 << level_action;
    for (int k = 0; k < s->nslopes; k++) {
        const double *p = s->slopes + 6 * k;
        double dx = p[0] - x, dy = p[1] - y;
        if (x - p[2] > dx) dx = x - p[2];
        if (dx < 0.0) dx = 0.0;
        if (y - p[3] > dy) dy = y - p[3];
        if (dy < 0.0) dy = 0.0;
        if (dx * dx + dy * dy <= pow(p[4], 2.0)) mask |= (int64_t)1 << (int64_t)p[5];
    }
    return mask;
}

/* ------------------------------------------------------------------------------------------ */
/* Robot footholds: footholds.py _foothold_violation / step_ok, the same operations in the same order */

typedef struct {
    double x, y, z, heading;
} Contact;

static double point_box_distance(double x, double y, double x0, double y0, double x1, double y1) {
    double dx = x0 - x;
    if (x - x1 > dx) dx = x - x1;
    if (dx < 0.0) dx = 0.0;
    double dy = y0 - y;
    if (y - y1 > dy) dy = y - y1;
    if (dy < 0.0) dy = 0.0;
    return sqrt(dx * dx + dy * dy);
}

static double fh_ramp_height(const Search *s, int64_t index, double x, double y) {
    const double *r = s->fh_ramps + 7 * index;
    double along = (x - r[0]) * r[2] + (y - r[1]) * r[3];
    return r[4] + (r[5] - r[4]) * along / r[6];
}

static double fh_surface(const Search *s, double x, double y, int64_t *ramp) {
    for (int k = 0; k < s->fh_npieces; k++) {
        const double *p = s->fh_pieces + 6 * k;
        if (p[0] <= x && x <= p[2] && p[1] <= y && y <= p[3]) {
            *ramp = (int64_t)p[5];
            return *ramp < 0 ? p[4] : fh_ramp_height(s, *ramp, x, y);
        }
    }
    *ramp = -1;
    return s->ground_height;
}

/* 1 when a foot may stand at (x, y) on level z (contact line point lx, ly). */
static int foothold_ok(const Search *s, double x, double y, double z, double lx, double ly) {
    const double *b = s->bounds;
    double edge = x - b[0];
    double others[3] = {b[2] - x, y - b[1], b[3] - y};
    for (int k = 0; k < 3; k++)
        if (others[k] < edge) edge = others[k];
    double need = s->fh_drop;
    if (edge < need) return 0;
    double clear = s->fh_clear;
    for (int k = 0; k < s->nobs; k++) {
        const double *o = s->raw_obstacles + 4 * k;
        if (x < o[0] - clear || x > o[2] + clear || y < o[1] - clear || y > o[3] + clear) continue;
        if (point_box_distance(x, y, o[0], o[1], o[2], o[3]) < clear) return 0;
    }
    int64_t ramp;
    double height = fh_surface(s, x, y, &ramp);
    double allowance = s->fh_tol;
    if (ramp >= 0) {
        double dx = x - lx, dy = y - ly;
        allowance = s->fh_tol + s->fh_slope * sqrt(dx * dx + dy * dy);
    }
    if (fabs(height - z) > allowance) return 0;
    int64_t i = (int64_t)((x - b[0]) / s->fh_bucket);
    int64_t j = (int64_t)((y - b[1]) / s->fh_bucket);
    i = i < 0 ? 0 : (i > s->fh_nx - 1 ? s->fh_nx - 1 : i);
    j = j < 0 ? 0 : (j > s->fh_ny - 1 ? s->fh_ny - 1 : j);
    int64_t bucket = i * s->fh_ny + j;
    if (s->fh_bucket_uniform[bucket]) return 1;
    for (int64_t e = s->fh_bucket_start[bucket]; e < s->fh_bucket_start[bucket + 1]; e++) {
        const double *c = s->fh_cells + 6 * s->fh_bucket_cells[e];
        int64_t cramp = (int64_t)c[5];
        if (ramp >= 0 && cramp == ramp) continue;
        double d = point_box_distance(x, y, c[0], c[1], c[2], c[3]);
        double ch = c[4];
        if (cramp >= 0) {
            double nx = x < c[0] ? c[0] : (x > c[2] ? c[2] : x);
            double ny = y < c[1] ? c[1] : (y > c[3] ? c[3] : y);
            ch = fh_ramp_height(s, cramp, nx, ny);
        }
        double dh = ch - height;
        if (dh < -s->fh_tol) {
            double required = s->fh_drop_per * -dh;
            if (required < need) required = need;
            if (d < required) return 0;
        } else if (dh > s->fh_tol) {
            double required = s->fh_base + s->fh_per * dh;
            if (required < need) required = need;
            if (d < required) return 0;
        }
    }
    return 1;
}

static int segment_hits_box(double ax, double ay, double bx, double by, double x0, double y0, double x1, double y1) {
    double t_lo = 0.0, t_hi = 1.0;
    double origin[2] = {ax, ay}, direction[2] = {bx - ax, by - ay}, lo[2] = {x0, y0}, hi[2] = {x1, y1};
    for (int a = 0; a < 2; a++) {
        if (direction[a] == 0.0) {
            if (origin[a] < lo[a] || origin[a] > hi[a]) return 0;
            continue;
        }
        double ta = (lo[a] - origin[a]) / direction[a], tb = (hi[a] - origin[a]) / direction[a];
        if (ta > tb) {
            double t = ta;
            ta = tb;
            tb = t;
        }
        if (ta > t_lo) t_lo = ta;
        if (tb < t_hi) t_hi = tb;
        if (t_lo > t_hi) return 0;
    }
    return 1;
}

static double point_segment_distance(double px, double py, double ax, double ay, double bx, double by) {
    double dx = bx - ax, dy = by - ay;
    double length2 = dx * dx + dy * dy;
    double t = 0.0;
    if (length2 > 0.0) {
        t = ((px - ax) * dx + (py - ay) * dy) / length2;
        t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    }
    double ex = ax + t * dx - px, ey = ay + t * dy - py;
    return sqrt(ex * ex + ey * ey);
}

static double segment_box_distance(double ax, double ay, double bx, double by, double x0, double y0, double x1,
                                   double y1) {
    if (segment_hits_box(ax, ay, bx, by, x0, y0, x1, y1)) return 0.0;
    double d = point_box_distance(ax, ay, x0, y0, x1, y1);
    double e = point_box_distance(bx, by, x0, y0, x1, y1);
    if (e < d) d = e;
    double corners[4][2] = {{x0, y0}, {x1, y0}, {x0, y1}, {x1, y1}};
    for (int k = 0; k < 4; k++) {
        e = point_segment_distance(corners[k][0], corners[k][1], ax, ay, bx, by);
        if (e < d) d = e;
    }
    return d;
}

static Contact mid_contact(Contact a, Contact b) {
    Contact m = {a.x + 0.5 * (b.x - a.x), a.y + 0.5 * (b.y - a.y), a.z + 0.5 * (b.z - a.z),
                 a.heading + 0.5 * (b.heading - a.heading)};
    return m;
}

/* footholds.steps_to: a level change walked step-to. */
static int steps_to(const Search *s, Contact a, Contact b) {
    return fabs(a.z - b.z) > s->fh_tol && fabs(a.z - b.z) + s->fh_tol >= s->fh_step_to;
}

/* footholds.previous_contact: the robot contact before `here` given the planner contact before it
 * (step_contacts: a step-to level change ends with its end contact twice). */
static Contact previous_contact(const Search *s, Contact before, Contact here) {
    if (fabs(before.z - here.z) > s->fh_tol) return steps_to(s, before, here) ? here : before;
    return mid_contact(before, here);
}

/* footholds._leg_sweep: b0 a0 a1 b1 of a leg swinging from foot (fx0, fy0) to (fx1, fy1). */
static void leg_sweep(double fx0, double fy0, double sn0, double cs0, double fx1, double fy1, double sn1, double cs1,
                      double ahead, double behind, double q[8]) {
    q[0] = fx0 - behind * cs0;
    q[1] = fy0 - behind * sn0;
    q[2] = fx0 + ahead * cs0;
    q[3] = fy0 + ahead * sn0;
    q[4] = fx1 + ahead * cs1;
    q[5] = fy1 + ahead * sn1;
    q[6] = fx1 - behind * cs1;
    q[7] = fy1 - behind * sn1;
}

/* planar_distance.point_in_quad */
static int point_in_quad(double px, double py, const double q[8]) {
    int inside = 0;
    double jx = q[6], jy = q[7];
    for (int k = 0; k < 8; k += 2) {
        double ix = q[k], iy = q[k + 1];
        if (((iy > py) != (jy > py)) && px < (jx - ix) * (py - iy) / (jy - iy) + ix) inside = !inside;
        jx = ix;
        jy = iy;
    }
    return inside;
}

/* planar_distance.quad_box_distance */
static double quad_box_distance(const double q[8], double x0, double y0, double x1, double y1) {
    if (point_in_quad(x0, y0, q)) return 0.0;
    double d = segment_box_distance(q[6], q[7], q[0], q[1], x0, y0, x1, y1);
    for (int k = 0; k < 6; k += 2) {
        double e = segment_box_distance(q[k], q[k + 1], q[k + 2], q[k + 3], x0, y0, x1, y1);
        if (e < d) d = e;
    }
    return d;
}

/* footholds.step_ok; has_previous 0 at the plan's start. */
static int step_ok(const Search *s, int has_previous, Contact previous, Contact a, Contact b) {
    double half = s->fh_half;
    Contact contacts[3];
    int n, nstanding;
    if (fabs(a.z - b.z) > s->fh_tol) {
        n = 0;
        if (fabs(a.z - b.z) + s->fh_tol >= s->fh_step_to) {
            /* step-to: b twice, after a once more unless the feet stand together at a */
            int together = !has_previous || (previous.x == a.x && previous.y == a.y && previous.z == a.z &&
                                             previous.heading == a.heading);
            if (!together) contacts[n++] = a;
            contacts[n++] = b;
        }
        contacts[n++] = b;
        nstanding = 1;
    } else {
        contacts[0] = mid_contact(a, b);
        contacts[1] = b;
        n = 2;
        nstanding = 2;
    }
    Contact line[5];
    line[0] = has_previous ? previous : a;
    line[1] = a;
    for (int i = 0; i < n; i++) line[2 + i] = contacts[i];
    double feet[5][6]; /* left x, left y, right x, right y, sin, cos */
    for (int i = 0; i < n + 2; i++) {
        double sn = sin(line[i].heading), cs = cos(line[i].heading);
        feet[i][0] = line[i].x - half * sn;
        feet[i][1] = line[i].y + half * cs;
        feet[i][2] = line[i].x - (-half) * sn;
        feet[i][3] = line[i].y + (-half) * cs;
        feet[i][4] = sn;
        feet[i][5] = cs;
    }
    int first = n + 2 - nstanding;
    for (int i = 0; i < nstanding; i++) {
        const double *f = feet[first + i];
        const Contact *c = &line[first + i];
        if (!foothold_ok(s, f[0], f[1], c->z, c->x, c->y)) return 0;
        if (!foothold_ok(s, f[2], f[3], c->z, c->x, c->y)) return 0;
    }
    for (int i = 0; i < n; i++) {
        const double *st = feet[1 + i], *ld = feet[2 + i];
        double sn = ld[4], cs = ld[5];
        if (cs * (ld[1] - st[3]) - sn * (ld[0] - st[2]) < s->fh_lat) return 0;
        if (-(cs * (ld[3] - st[1]) - sn * (ld[2] - st[0])) < s->fh_lat) return 0;
    }
    if (s->nobs > 0) {
        for (int i = 2; i < n + 2; i++) {
            const double *p = feet[i - 2], *q = feet[i];
            for (int k = 0; k < s->nobs; k++) {
                const double *o = s->raw_obstacles + 4 * k;
                double clear = s->fh_clear;
                double lo_x = o[0] - clear, hi_x = o[2] + clear, lo_y = o[1] - clear, hi_y = o[3] + clear;
                for (int side = 0; side < 2; side++) {
                    double ax = p[2 * side], ay = p[2 * side + 1], bx = q[2 * side], by = q[2 * side + 1];
                    if ((ax < lo_x && bx < lo_x) || (ax > hi_x && bx > hi_x) || (ay < lo_y && by < lo_y) ||
                        (ay > hi_y && by > hi_y))
                        continue;
                    if (segment_box_distance(ax, ay, bx, by, o[0], o[1], o[2], o[3]) < clear) return 0;
                }
            }
        }
        double ahead = s->fh_leg_ahead, behind = s->fh_leg_behind, leg = s->fh_leg_clear;
        for (int i = 2; i < n + 2; i++) {
            const double *p = feet[i - 2], *q = feet[i];
            for (int k = 0; k < 4; k += 2) {
                double quad[8];
                leg_sweep(p[k], p[k + 1], p[4], p[5], q[k], q[k + 1], q[4], q[5], ahead, behind, quad);
                double lo_x = quad[0], hi_x = quad[0], lo_y = quad[1], hi_y = quad[1];
                for (int m = 2; m < 8; m += 2) {
                    if (quad[m] < lo_x) lo_x = quad[m];
                    if (quad[m] > hi_x) hi_x = quad[m];
                    if (quad[m + 1] < lo_y) lo_y = quad[m + 1];
                    if (quad[m + 1] > hi_y) hi_y = quad[m + 1];
                }
                for (int j = 0; j < s->nobs; j++) {
                    const double *o = s->raw_obstacles + 4 * j;
                    if (hi_x < o[0] - leg || lo_x > o[2] + leg || hi_y < o[1] - leg || lo_y > o[3] + leg) continue;
                    if (quad_box_distance(quad, o[0], o[1], o[2], o[3]) < leg) return 0;
                }
            }
        }
    }
    return 1;
}

static int load_template(Search *s, double v0, double z0, int64_t action, double x, double y, Template **out) {
    for (int t = 0; t < s->ntemplates; t++) {
        Template *tp = &s->templates[t];
        if (tp->v0 == v0 && tp->z0 == z0 && tp->action == action) {
            *out = tp;
            return ERR_NONE;
        }
    }
    if (s->ntemplates == s->cap_templates) {
        int cap = s->cap_templates ? 2 * s->cap_templates : 16;
        Template *p = realloc(s->templates, (size_t)cap * sizeof(Template));
        if (!p) return ERR_MEMORY;
        s->templates = p;
        s->cap_templates = cap;
    }
    Template *tp = &s->templates[s->ntemplates];
    memset(tp, 0, sizeof *tp);
    gil_take(s);
    int rc = ERR_NONE;
    PyObject *r = PyObject_CallFunction(s->cb_template, "ddLdd", v0, z0, (long long)action, x, y);
    if (!r) rc = ERR_PYTHON;
    else if (!PyTuple_Check(r) || PyTuple_GET_SIZE(r) != 7) {
        PyErr_SetString(PyExc_TypeError, "template callback must return a 7-tuple");
        rc = ERR_PYTHON;
    } else {
        static const char *fmts[6] = {"d", "q", "d", "q", "d", "q"};
        static const char *names[6] = {"samples", "starts", "groups", "variant_starts", "variant_dpsi",
                                       "variant_ids"};
        for (int k = 0; k < 6 && rc == ERR_NONE; k++)
            if (get_buf(PyTuple_GET_ITEM(r, k), &tp->bufs[k], fmts[k], names[k]) < 0) rc = ERR_PYTHON;
        if (rc == ERR_NONE) {
            tp->reach = PyFloat_AsDouble(PyTuple_GET_ITEM(r, 6));
            if (tp->reach == -1.0 && PyErr_Occurred()) rc = ERR_PYTHON;
        }
    }
    if (rc != ERR_NONE) {
        for (int k = 0; k < 6; k++) release_buf(&tp->bufs[k]);
    }
    Py_XDECREF(r);
    gil_drop(s);
    if (rc != ERR_NONE) return rc;
    tp->v0 = v0;
    tp->z0 = z0;
    tp->action = action;
    tp->samples = DPTR(tp->bufs[0]);
    tp->starts = QPTR(tp->bufs[1]);
    tp->ngroups = (int)(NITEMS(tp->bufs[1]) - 1);
    tp->group = DPTR(tp->bufs[2]);
    tp->var_start = QPTR(tp->bufs[3]);
    tp->var_dpsi = DPTR(tp->bufs[4]);
    tp->var_id = QPTR(tp->bufs[5]);
    s->ntemplates++;
    *out = tp;
    return ERR_NONE;
}

static uint64_t cost_hash(int64_t variant, double rise) {
    return mix((uint64_t)variant * 0x9e3779b97f4a7c15ULL, bits_of(rise));
}

/* 1 and *cost when (variant, rise) is cached, else 0. */
static int lookup_cost(const Search *s, int64_t variant, double rise, double *cost) {
    if (!s->cost_cap) return 0;
    uint64_t mask = (uint64_t)(s->cost_cap - 1);
    uint64_t h = cost_hash(variant, rise) & mask;
    while (s->costs[h].used) {
        if (s->costs[h].variant == variant && bits_of(s->costs[h].rise) == bits_of(rise)) {
            *cost = s->costs[h].cost;
            return 1;
        }
        h = (h + 1) & mask;
    }
    return 0;
}

static int step_cost(Search *s, int64_t variant, double rise, double *cost) {
    if ((s->cost_count + 1) * 2 > s->cost_cap) {
        int64_t cap = s->cost_cap ? s->cost_cap * 2 : 256;
        CostEntry *table = calloc((size_t)cap, sizeof(CostEntry));
        if (!table) return ERR_MEMORY;
        for (int64_t i = 0; i < s->cost_cap; i++) {
            if (!s->costs[i].used) continue;
            uint64_t h = cost_hash(s->costs[i].variant, s->costs[i].rise) & (uint64_t)(cap - 1);
            while (table[h].used) h = (h + 1) & (uint64_t)(cap - 1);
            table[h] = s->costs[i];
        }
        free(s->costs);
        s->costs = table;
        s->cost_cap = cap;
    }
    uint64_t mask = (uint64_t)(s->cost_cap - 1);
    uint64_t h = cost_hash(variant, rise) & mask;
    while (s->costs[h].used) {
        if (s->costs[h].variant == variant && bits_of(s->costs[h].rise) == bits_of(rise)) {
            *cost = s->costs[h].cost;
            return ERR_NONE;
        }
        h = (h + 1) & mask;
    }
    gil_take(s);
    int rc = ERR_NONE;
    PyObject *r = PyObject_CallFunction(s->cb_cost, "Ld", (long long)variant, rise);
    if (!r) rc = ERR_PYTHON;
    else {
        *cost = PyFloat_AsDouble(r);
        if (*cost == -1.0 && PyErr_Occurred()) rc = ERR_PYTHON;
        Py_DECREF(r);
    }
    gil_drop(s);
    if (rc != ERR_NONE) return rc;
    s->costs[h].used = 1;
    s->costs[h].variant = variant;
    s->costs[h].rise = rise;
    s->costs[h].cost = *cost;
    s->cost_count++;
    return ERR_NONE;
}

/* ------------------------------------------------------------------------------------------ */
/* Successors: SuccessorGenerator.expand_admitted + the A* push loop                             */

static int polygon_contains(const Search *s, int r, double x, double y) {
    int64_t v0 = s->reg_poly_start[r], v1 = s->reg_poly_start[r + 1];
    int64_t n = v1 - v0;
    int inside = 0;
    for (int64_t i = 0; i < n; i++) {
        const double *a = s->poly + 2 * (v0 + i);
        const double *b = s->poly + 2 * (v0 + (i + 1) % n);
        double xa = a[0], ya = a[1], xb = b[0], yb = b[1];
        int crosses = (ya > y) != (yb > y);
        double x_cross = xa + (y - ya) * (xb - xa) / (yb - ya);
        inside ^= crosses & (x < x_cross);
    }
    return inside;
}

static int ensure_scratch(Search *s, int64_t n, int ngroups) {
    if (n > s->scratch_cap) {
        free(s->xs);
        free(s->ys);
        free(s->masks);
        free(s->bad);
        s->xs = malloc((size_t)n * sizeof(double));
        s->ys = malloc((size_t)n * sizeof(double));
        s->masks = malloc((size_t)n * sizeof(int64_t));
        s->bad = malloc((size_t)n);
        if (!s->xs || !s->ys || !s->masks || !s->bad) {
            s->scratch_cap = 0;
            return -1;
        }
        s->scratch_cap = n;
    }
    if (ngroups > s->bad_group_cap) {
        free(s->bad_group);
        s->bad_group = malloc((size_t)ngroups);
        if (!s->bad_group) {
            s->bad_group_cap = 0;
            return -1;
        }
        s->bad_group_cap = ngroups;
    }
    return 0;
}

static int expand(Search *s, int64_t parent_index, int64_t *generated, int64_t *counter) {
    Node node = s->nodes[parent_index];
    int64_t action = actions_at(s, node.x, node.y);
    Template *tp;
    int rc = load_template(s, node.v0, node.z0, action, node.x, node.y, &tp);
    if (rc) return rc;
    if (tp->ngroups == 0) return ERR_NONE;
    double c = cos(node.heading), sn = sin(node.heading);
    double ex = tp->reach * c, ey = tp->reach * sn;
    double x_lo, x_hi, y_lo, y_hi;
    if (ex < 0) { x_lo = node.x + ex; x_hi = node.x; } else { x_lo = node.x; x_hi = node.x + ex; }
    if (ey < 0) { y_lo = node.y + ey; y_hi = node.y; } else { y_lo = node.y; y_hi = node.y + ey; }
    double X0 = s->inner[0], Y0 = s->inner[1], X1 = s->inner[2], Y1 = s->inner[3];
    int near_edge = x_lo < X0 || x_hi > X1 || y_lo < Y0 || y_hi > Y1;
    int obs_hit[64], nobs_hit = 0, reg_hit[64], nreg_hit = 0;
    int obs_overflow = 0, reg_overflow = 0;
    for (int b = 0; b < s->nobs; b++) {
        const double *o = s->obs + 4 * b;
        if (o[0] <= x_hi && x_lo <= o[2] && o[1] <= y_hi && y_lo <= o[3]) {
            if (nobs_hit < 64) obs_hit[nobs_hit++] = b;
            else obs_overflow = 1;
        }
    }
    for (int r = 0; r < s->nreg; r++) {
        const double *g = s->reg + 5 * r;
        if (g[1] <= x_hi && x_lo <= g[3] && g[2] <= y_hi && y_lo <= g[4]) {
            if (nreg_hit < 64) reg_hit[nreg_hit++] = r;
            else reg_overflow = 1;
        }
    }
    int has_bad = 0, has_masks = 0;
    int64_t n = tp->starts[tp->ngroups];
    if (ensure_scratch(s, n, tp->ngroups) < 0) return ERR_MEMORY;
    if (near_edge || nobs_hit || nreg_hit || obs_overflow || reg_overflow) {
        const double *samples = tp->samples;
        for (int64_t i = 0; i < n; i++) {
            s->xs[i] = node.x + c * samples[i];
            s->ys[i] = node.y + sn * samples[i];
        }
        if (near_edge || nobs_hit || obs_overflow) {
            has_bad = 1;
            for (int64_t i = 0; i < n; i++) {
                double x = s->xs[i], y = s->ys[i];
                uint8_t bad = near_edge ? (x < X0 || x > X1 || y < Y0 || y > Y1) : 0;
                for (int k = 0; k < (obs_overflow ? s->nobs : nobs_hit) && !bad; k++) {
                    const double *o = s->obs + 4 * (obs_overflow ? k : obs_hit[k]);
                    bad = x >= o[0] && x <= o[2] && y >= o[1] && y <= o[3];
                }
                s->bad[i] = bad;
            }
            for (int g = 0; g < tp->ngroups; g++) {
                uint8_t any = 0;
                for (int64_t i = tp->starts[g]; i < tp->starts[g + 1] && !any; i++) any = s->bad[i];
                s->bad_group[g] = any;
            }
        }
        if (nreg_hit || reg_overflow) {
            has_masks = 1;
            memset(s->masks, 0, (size_t)n * sizeof(int64_t));
            int count = reg_overflow ? s->nreg : nreg_hit;
            for (int k = 0; k < count; k++) {
                int r = reg_overflow ? k : reg_hit[k];
                const double *g = s->reg + 5 * r;
                int64_t bit = (int64_t)g[0];
                int polygon = s->reg_poly_start[r + 1] > s->reg_poly_start[r];
                for (int64_t i = 0; i < n; i++) {
                    double x = s->xs[i], y = s->ys[i];
                    int inside = polygon ? polygon_contains(s, r, x, y)
                                         : (x >= g[1] && x <= g[3] && y >= g[2] && y <= g[4]);
                    if (inside) s->masks[i] |= bit;
                }
            }
        }
    }
    Contact here = {node.x, node.y, node.z, node.heading}, previous = here;
    int has_previous = 0;
    if (s->fh_enabled && node.parent >= 0) {
        const Node *up = &s->nodes[node.parent];
        Contact before = {up->x, up->y, up->z, up->heading};
        previous = previous_contact(s, before, here);
        has_previous = 1;
    }
    for (int gi = 0; gi < tp->ngroups; gi++) {
        if (has_bad && s->bad_group[gi]) continue;
        const double *grp = tp->group + 3 * gi;
        double length = grp[0], v1 = grp[1], z1 = grp[2];
        double nx = node.x + length * c, ny = node.y + length * sn;
        double nz;
        if (s->fh_enabled) nz = height_scalar(s, nx, ny); /* the line point is no foot (footholds.py) */
        else if (!foot_height(s, nx, ny, &nz)) continue;
        double rise = nz - node.z;
        if (fabs(rise) > s->max_rise) continue;
        int q = node.q;
        int dead = 0;
        for (int64_t i = tp->starts[gi]; i < tp->starts[gi + 1]; i++) {
            int64_t m = has_masks ? s->masks[i] : 0;
            q = (int)s->table[(int64_t)q * s->nletters + m];
            if (s->sink_flags[q]) {
                dead = 1;
                break;
            }
        }
        if (dead) continue;
        for (int64_t v = tp->var_start[gi]; v < tp->var_start[gi + 1]; v++) {
            double heading = node.heading + tp->var_dpsi[v];
            if (s->fh_enabled) {
                Contact b = {nx, ny, nz, heading};
                if (!step_ok(s, has_previous, previous, here, b)) continue;
            }
            double cost;
            rc = step_cost(s, tp->var_id[v], rise, &cost);
            if (rc) return rc;
            double g = node.g + cost;
            int64_t entry = -1;
            if (s->lattice) {
                Key k;
                make_key(s, &k, q, nx, ny, heading, v1, z1);
                entry = entry_of(s, &k);
                if (entry < 0) return ERR_MEMORY;
                Entry *e = &s->entries[entry];
                if (e->closed || e->best_g <= g) continue;
                e->best_g = g;
            }
            double h = heuristic(s, q, nx, ny, heading);
            if (h == INFINITY) continue;
            if (s->nnodes >= MAX_STORED ||
                grow((void **)&s->nodes, &s->cap_nodes, s->nnodes + 1, sizeof(Node)) < 0)
                return ERR_MEMORY;
            int64_t child = s->nnodes++;
            Node *cn = &s->nodes[child];
            cn->x = nx;
            cn->y = ny;
            cn->z = nz;
            cn->heading = heading;
            cn->v0 = v1;
            cn->z0 = z1;
            cn->g = g;
            cn->q = q;
            cn->parent = (int32_t)parent_index;
            cn->variant = (int32_t)tp->var_id[v];
            cn->entry = (int32_t)entry;
            (*generated)++;
            HeapItem item = {g + h, -g, (*counter)++, child};
            if (heap_push(s, item) < 0) return ERR_MEMORY;
        }
    }
    return ERR_NONE;
}

/* ------------------------------------------------------------------------------------------ */
/* Entry point                                                                                  */

static double now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void free_search(Search *s) {
    for (int t = 0; t < s->ntemplates; t++)
        for (int k = 0; k < 6; k++) release_buf(&s->templates[t].bufs[k]);
    free(s->templates);
    free(s->costs);
    free(s->nodes);
    free(s->heap);
    free(s->entries);
    free(s->slots);
    free(s->xs);
    free(s->ys);
    free(s->masks);
    free(s->bad);
    free(s->bad_group);
}

static double dict_double(PyObject *d, const char *key, int *err) {
    PyObject *v = PyDict_GetItemString(d, key);
    if (!v) {
        PyErr_Format(PyExc_KeyError, "search problem lacks '%s'", key);
        *err = 1;
        return 0.0;
    }
    double r = PyFloat_AsDouble(v);
    if (r == -1.0 && PyErr_Occurred()) *err = 1;
    return r;
}

static PyObject *dict_item(PyObject *d, const char *key, int *err) {
    PyObject *v = PyDict_GetItemString(d, key);
    if (!v) {
        PyErr_Format(PyExc_KeyError, "search problem lacks '%s'", key);
        *err = 1;
    }
    return v;
}

/* The terrain part of the problem dict (see _terrain_arrays in compiled.py). */
static void read_terrain(Search *s, PyObject *problem, const Buf *pieces, const Buf *levels, const Buf *slopes,
                         const Buf *raw_obstacles, int *err) {
    s->npieces = (int)(NITEMS(*pieces) / 13);
    s->pieces = DPTR(*pieces);
    s->nlevels = (int)(NITEMS(*levels) / 6);
    s->levels = DPTR(*levels);
    s->nslopes = (int)(NITEMS(*slopes) / 6);
    s->slopes = DPTR(*slopes);
    s->raw_obstacles = DPTR(*raw_obstacles);
    s->ground_height = dict_double(problem, "ground_height", err);
    s->ground_action = (int64_t)dict_double(problem, "ground_action", err);
    static const char *bounds[4] = {"bounds_x0", "bounds_y0", "bounds_x1", "bounds_y1"};
    for (int k = 0; k < 4; k++) s->bounds[k] = dict_double(problem, bounds[k], err);
    s->clearance = dict_double(problem, "clearance", err);
    s->edge_margin = dict_double(problem, "foot_edge_margin", err);
    s->max_foot_slope = dict_double(problem, "max_foot_slope", err);
}

/* The foothold part of the problem dict (see _foothold_arrays in compiled.py). */
static void read_footholds(Search *s, PyObject *problem, const Buf *fb, int *err) {
    s->fh_enabled = (int)dict_double(problem, "foothold_enabled", err);
    static const char *names[14] = {"foothold_half_width", "foothold_drop_edge", "foothold_base", "foothold_per_drop",
                                    "foothold_lateral_min", "foothold_clearance", "foothold_bucket",
                                    "foothold_tolerance", "foothold_max_slope", "foothold_leg_ahead",
                                    "foothold_leg_behind", "foothold_leg_clearance", "foothold_step_to_rise",
                                    "foothold_drop_margin_per_drop"};
    double *dst[14] = {&s->fh_half,       &s->fh_drop,      &s->fh_base,       &s->fh_per,       &s->fh_lat,
                       &s->fh_clear,      &s->fh_bucket,    &s->fh_tol,        &s->fh_slope,     &s->fh_leg_ahead,
                       &s->fh_leg_behind, &s->fh_leg_clear, &s->fh_step_to,    &s->fh_drop_per};
    for (int k = 0; k < 14; k++) *dst[k] = dict_double(problem, names[k], err);
    s->fh_nx = (int64_t)dict_double(problem, "foothold_nx", err);
    s->fh_ny = (int64_t)dict_double(problem, "foothold_ny", err);
    s->fh_npieces = (int)(NITEMS(fb[0]) / 6);
    s->fh_pieces = DPTR(fb[0]);
    s->fh_ramps = DPTR(fb[1]);
    s->fh_cells = DPTR(fb[2]);
    s->fh_bucket_start = QPTR(fb[3]);
    s->fh_bucket_cells = QPTR(fb[4]);
    s->fh_bucket_uniform = QPTR(fb[5]);
    if (!*err && s->fh_enabled && NITEMS(fb[3]) != s->fh_nx * s->fh_ny + 1) {
        PyErr_SetString(PyExc_ValueError, "foothold_bucket_starts must have foothold_nx * foothold_ny + 1 items");
        *err = 1;
    }
}

enum {
    B_TABLE, B_SINK, B_ACCEPT, B_FIELD, B_TBMODE, B_TBVS, B_TBV, B_TBPS, B_TBPL, B_TBB1S, B_TBB1, B_TBAS, B_TBA,
    B_OBS, B_REG, B_REGPS, B_POLY, B_PIECES, B_LEVELS, B_SLOPES, B_RAWOBS, B_FHPIECES, B_FHRAMPS, B_FHCELLS,
    B_FHBS, B_FHBC, B_FHBU, B_COUNT
};

static const char *buf_keys[B_COUNT] = {"table", "sink", "accepting", "field", "turn_mode", "turn_value_box_starts",
                                        "turn_value_boxes", "turn_pair_starts", "turn_pair_has_later",
                                        "turn_b1_starts", "turn_b1", "turn_arc_starts", "turn_arcs", "obstacles",
                                        "regions", "region_polygon_starts", "polygon_vertices", "terrain_pieces",
                                        "levels", "slopes", "raw_obstacles", "foothold_pieces", "foothold_ramps",
                                        "foothold_cells", "foothold_bucket_starts", "foothold_bucket_cells",
                                        "foothold_bucket_uniform"};
static const char *buf_fmts[B_COUNT] = {"q", "B", "B", "d", "q", "q", "d", "q", "q", "q", "d", "q", "d",
                                        "d", "d", "q", "d", "d", "d", "d", "d", "d", "d", "d", "q", "q", "q"};

static PyObject *py_search(PyObject *Py_UNUSED(self), PyObject *args) {
    PyObject *problem, *start, *callbacks;
    double timeout_s;
    long long max_expansions, check_every;
    if (!PyArg_ParseTuple(args, "O!O!O!dLL", &PyDict_Type, &problem, &PyTuple_Type, &start, &PyTuple_Type,
                          &callbacks, &timeout_s, &max_expansions, &check_every))
        return NULL;
    if (PyTuple_GET_SIZE(callbacks) != 3) {
        PyErr_SetString(PyExc_TypeError, "callbacks: (template, cost, should_stop or None)");
        return NULL;
    }
    if (check_every < 1) check_every = 1;
    Search s;
    memset(&s, 0, sizeof s);
    Buf bufs[B_COUNT];
    memset(bufs, 0, sizeof bufs);
    int err = 0;
    for (int k = 0; k < B_COUNT && !err; k++) {
        PyObject *v = dict_item(problem, buf_keys[k], &err);
        if (!err && get_buf(v, &bufs[k], buf_fmts[k], buf_keys[k]) < 0) err = 1;
    }
    PyObject *dims = err ? NULL : dict_item(problem, "dims", &err);
    long long nq = 0, nletters = 0, hx = 0, hy = 0, bins = 1;
    int lattice = 0, turn_enabled = 0;
    if (!err && !PyArg_ParseTuple(dims, "LLLLLpp", &nq, &nletters, &hx, &hy, &bins, &lattice, &turn_enabled))
        err = 1;
    if (!err) {
        s.nq = (int)nq;
        s.nletters = (int)nletters;
        s.table = QPTR(bufs[B_TABLE]);
        s.sink_flags = (const uint8_t *)bufs[B_SINK].view.buf;
        s.accepting_flags = (const uint8_t *)bufs[B_ACCEPT].view.buf;
        s.field = DPTR(bufs[B_FIELD]);
        s.hx = hx;
        s.hy = hy;
        s.hox = dict_double(problem, "heuristic_origin_x", &err);
        s.hoy = dict_double(problem, "heuristic_origin_y", &err);
        s.hcell = dict_double(problem, "heuristic_cell", &err);
        s.turn_enabled = turn_enabled;
        s.cost_per_rad = dict_double(problem, "turn_cost_per_rad", &err);
        s.tb_mode = QPTR(bufs[B_TBMODE]);
        s.tb_vbox_start = QPTR(bufs[B_TBVS]);
        s.tb_vbox = DPTR(bufs[B_TBV]);
        s.tb_pair_start = QPTR(bufs[B_TBPS]);
        s.tb_pair_has_later = QPTR(bufs[B_TBPL]);
        s.tb_b1_start = QPTR(bufs[B_TBB1S]);
        s.tb_b1 = DPTR(bufs[B_TBB1]);
        s.tb_arc_start = QPTR(bufs[B_TBAS]);
        s.tb_arc = DPTR(bufs[B_TBA]);
        s.inner[0] = dict_double(problem, "inner_x0", &err);
        s.inner[1] = dict_double(problem, "inner_y0", &err);
        s.inner[2] = dict_double(problem, "inner_x1", &err);
        s.inner[3] = dict_double(problem, "inner_y1", &err);
        s.nobs = (int)(NITEMS(bufs[B_OBS]) / 4);
        s.obs = DPTR(bufs[B_OBS]);
        s.nreg = (int)(NITEMS(bufs[B_REG]) / 5);
        s.reg = DPTR(bufs[B_REG]);
        s.reg_poly_start = QPTR(bufs[B_REGPS]);
        s.poly = DPTR(bufs[B_POLY]);
        s.max_rise = dict_double(problem, "max_rise", &err);
        read_terrain(&s, problem, &bufs[B_PIECES], &bufs[B_LEVELS], &bufs[B_SLOPES], &bufs[B_RAWOBS], &err);
        read_footholds(&s, problem, &bufs[B_FHPIECES], &err);
        s.lattice = lattice;
        s.inv_p = dict_double(problem, "inv_position", &err);
        s.inv_h = dict_double(problem, "inv_heading", &err);
        s.bins = bins < 1 ? 1 : bins;
        s.cb_template = PyTuple_GET_ITEM(callbacks, 0);
        s.cb_cost = PyTuple_GET_ITEM(callbacks, 1);
        s.cb_stop = PyTuple_GET_ITEM(callbacks, 2) == Py_None ? NULL : PyTuple_GET_ITEM(callbacks, 2);
    }
    Node start_node;
    memset(&start_node, 0, sizeof start_node);
    int start_q = 0;
    if (!err && !PyArg_ParseTuple(start, "idddddd", &start_q, &start_node.x, &start_node.y, &start_node.z,
                                  &start_node.heading, &start_node.v0, &start_node.z0))
        err = 1;
    if (err) {
        for (int k = 0; k < B_COUNT; k++) release_buf(&bufs[k]);
        free_search(&s);
        return NULL;
    }
    start_node.q = start_q;
    start_node.g = 0.0;
    start_node.parent = -1;
    start_node.variant = -1;
    start_node.entry = -1;

    const char *status = "infeasible";
    int64_t expanded = 0, generated = 1, counter = 0, goal = -1;
    int rc = ERR_NONE;
    double started = now_s();
    gil_drop(&s);
    double h0 = heuristic(&s, start_q, start_node.x, start_node.y, start_node.heading);
    if (h0 == INFINITY) {
        generated = 1;
        status = "start_infeasible";
        goto done;
    }
    if (grow((void **)&s.nodes, &s.cap_nodes, 1, sizeof(Node)) < 0) {
        rc = ERR_MEMORY;
        goto done;
    }
    s.nodes[0] = start_node;
    s.nnodes = 1;
    if (s.lattice) {
        Key k;
        make_key(&s, &k, start_q, start_node.x, start_node.y, start_node.heading, start_node.v0, start_node.z0);
        int64_t e = entry_of(&s, &k);
        if (e < 0) {
            rc = ERR_MEMORY;
            goto done;
        }
        s.entries[e].best_g = start_node.g;
        s.nodes[0].entry = (int32_t)e;
    }
    {
        HeapItem item = {h0, -start_node.g, counter++, 0};
        if (heap_push(&s, item) < 0) {
            rc = ERR_MEMORY;
            goto done;
        }
    }
    while (s.nheap > 0) {
        HeapItem item = heap_pop(&s);
        int64_t ni = item.node;
        int64_t entry = s.nodes[ni].entry;
        if (entry >= 0) {
            if (s.entries[entry].closed) continue;
            s.entries[entry].closed = 1;
        }
        if (s.accepting_flags[s.nodes[ni].q]) {
            status = "succeeded";
            goal = ni;
            goto done;
        }
        expanded++;
        if (expanded % check_every == 0) {
            if (s.cb_stop) {
                gil_take(&s);
                PyObject *r = PyObject_CallNoArgs(s.cb_stop);
                int stop = r ? PyObject_IsTrue(r) : -1;
                Py_XDECREF(r);
                gil_drop(&s);
                if (stop < 0) {
                    rc = ERR_PYTHON;
                    goto done;
                }
                if (stop) {
                    status = "cancelled";
                    goto done;
                }
            }
            if (timeout_s >= 0.0 && now_s() - started > timeout_s) {
                status = "timeout";
                goto done;
            }
        }
        if (max_expansions >= 0 && expanded > max_expansions) {
            status = "budget";
            expanded -= 1;
            goto done;
        }
        rc = expand(&s, ni, &generated, &counter);
        if (rc) goto done;
    }
done:
    gil_take(&s);
    PyObject *result = NULL;
    if (rc == ERR_MEMORY) {
        PyErr_Format(PyExc_MemoryError,
                     "planner search ran out of memory after %lld expansions (%lld nodes stored); lower "
                     "max_expansions or the timeout", (long long)expanded, (long long)s.nnodes);
    } else if (rc == ERR_NONE) {
        PyObject *chain = PyList_New(0);
        int64_t ni = goal;
        while (chain && ni >= 0) {
            Node *n = &s.nodes[ni];
            double rise = 0.0, cost = 0.0;
            if (n->parent >= 0) {
                rise = n->z - s.nodes[n->parent].z;
                if (lookup_cost(&s, n->variant, rise, &cost) != 1) {
                    PyErr_SetString(PyExc_RuntimeError, "compiled planner: a step cost of the plan is not cached");
                    Py_CLEAR(chain);
                    break;
                }
            }
            PyObject *row = Py_BuildValue("(idddddddddL)", n->q, n->x, n->y, n->z, n->heading, n->v0, n->z0, n->g,
                                          rise, cost, (long long)n->variant);
            if (!row || PyList_Append(chain, row) < 0) {
                Py_XDECREF(row);
                Py_CLEAR(chain);
                break;
            }
            Py_DECREF(row);
            ni = n->parent;
        }
        if (chain && PyList_Reverse(chain) == 0)
            result = Py_BuildValue("(sLLLO)", status, (long long)expanded, (long long)generated,
                                   (long long)s.nnodes, chain);
        Py_XDECREF(chain);
    }
    for (int k = 0; k < B_COUNT; k++) release_buf(&bufs[k]);
    free_search(&s);
    return result;
}

/* probe_terrain(problem, xs, ys) -> [(foot_ok, height, action_mask)]: the C ports of the terrain
 * checks at given points, for tests against the Environment (the search uses the same functions). */
static PyObject *py_probe_terrain(PyObject *Py_UNUSED(self), PyObject *args) {
    PyObject *problem, *xs, *ys;
    if (!PyArg_ParseTuple(args, "O!OO", &PyDict_Type, &problem, &xs, &ys)) return NULL;
    static const char *keys[5] = {"terrain_pieces", "levels", "slopes", "raw_obstacles", NULL};
    Buf bufs[4];
    memset(bufs, 0, sizeof bufs);
    Buf bx, by;
    memset(&bx, 0, sizeof bx);
    memset(&by, 0, sizeof by);
    Search s;
    memset(&s, 0, sizeof s);
    int err = 0;
    for (int k = 0; k < 4 && !err; k++) {
        PyObject *v = dict_item(problem, keys[k], &err);
        if (!err && get_buf(v, &bufs[k], "d", keys[k]) < 0) err = 1;
    }
    if (!err && (get_buf(xs, &bx, "d", "xs") < 0 || get_buf(ys, &by, "d", "ys") < 0)) err = 1;
    if (!err && NITEMS(bx) != NITEMS(by)) {
        PyErr_SetString(PyExc_ValueError, "xs and ys must have the same length");
        err = 1;
    }
    PyObject *out = NULL;
    if (!err) {
        s.nobs = (int)(NITEMS(bufs[3]) / 4);
        read_terrain(&s, problem, &bufs[0], &bufs[1], &bufs[2], &bufs[3], &err);
    }
    if (!err) {
        out = PyList_New(NITEMS(bx));
        for (Py_ssize_t i = 0; out && i < NITEMS(bx); i++) {
            double x = DPTR(bx)[i], y = DPTR(by)[i], h = NAN;
            int ok = foot_height(&s, x, y, &h);
            PyObject *row = Py_BuildValue("(idL)", ok, ok ? h : height_scalar(&s, x, y),
                                          (long long)actions_at(&s, x, y));
            if (!row) {
                Py_CLEAR(out);
                break;
            }
            PyList_SET_ITEM(out, i, row);
        }
    }
    for (int k = 0; k < 4; k++) release_buf(&bufs[k]);
    release_buf(&bx);
    release_buf(&by);
    return out;
}

/* probe_steps(problem, rows) -> [bool]: step_ok of each row (has_previous, previous x y z heading, a x y z
 * heading, b x y z heading: 13 doubles), for tests against footholds.step_ok. */
static PyObject *py_probe_steps(PyObject *Py_UNUSED(self), PyObject *args) {
    PyObject *problem, *rows;
    if (!PyArg_ParseTuple(args, "O!O", &PyDict_Type, &problem, &rows)) return NULL;
    static const char *keys[10] = {"terrain_pieces", "levels", "slopes", "raw_obstacles", "foothold_pieces",
                                   "foothold_ramps", "foothold_cells", "foothold_bucket_starts",
                                   "foothold_bucket_cells", "foothold_bucket_uniform"};
    static const char *fmts[10] = {"d", "d", "d", "d", "d", "d", "d", "q", "q", "q"};
    Buf bufs[10], br;
    memset(bufs, 0, sizeof bufs);
    memset(&br, 0, sizeof br);
    Search s;
    memset(&s, 0, sizeof s);
    int err = 0;
    for (int k = 0; k < 10 && !err; k++) {
        PyObject *v = dict_item(problem, keys[k], &err);
        if (!err && get_buf(v, &bufs[k], fmts[k], keys[k]) < 0) err = 1;
    }
    if (!err && get_buf(rows, &br, "d", "rows") < 0) err = 1;
    PyObject *out = NULL;
    if (!err) {
        s.nobs = (int)(NITEMS(bufs[3]) / 4);
        read_terrain(&s, problem, &bufs[0], &bufs[1], &bufs[2], &bufs[3], &err);
        read_footholds(&s, problem, &bufs[4], &err);
    }
    if (!err) {
        Py_ssize_t n = NITEMS(br) / 13;
        out = PyList_New(n);
        for (Py_ssize_t i = 0; out && i < n; i++) {
            const double *r = DPTR(br) + 13 * i;
            Contact p = {r[1], r[2], r[3], r[4]}, a = {r[5], r[6], r[7], r[8]}, b = {r[9], r[10], r[11], r[12]};
            PyList_SET_ITEM(out, i, PyBool_FromLong(step_ok(&s, r[0] != 0.0, p, a, b)));
        }
    }
    for (int k = 0; k < 10; k++) release_buf(&bufs[k]);
    release_buf(&br);
    return out;
}

static PyMethodDef methods[] = {
    {"probe_steps", py_probe_steps, METH_VARARGS,
     "probe_steps(problem, rows) -> [bool]: the C step_ok of footholds rows (tests of the foothold port)."},
    {"search", py_search, METH_VARARGS,
     "search(problem: dict, start: tuple, callbacks: tuple, timeout_s, max_expansions, check_every)\n"
     "-> (status, expanded, generated, stored_nodes, chain). Use ltl_planner.search.compiled, not this."},
    {"probe_terrain", py_probe_terrain, METH_VARARGS,
     "probe_terrain(problem, xs, ys) -> [(foot_ok, height, action_mask)] (tests of the terrain ports)."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_astar_core",
                                    "Compiled A* core of ltl_planner (see ltl_planner/search/compiled.py).", -1,
                                    methods};

PyMODINIT_FUNC PyInit__astar_core(void) { return PyModule_Create(&module); }
