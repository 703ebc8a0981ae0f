/* plan.c - the plan: which functions the generated file has and which DAG nodes each one writes. */
#include <stdlib.h>
#include <string.h>
#include "back/back_internal.h"

const char *const be_block_array[AERO_NBLK] = {"f", "fx", "fxd", "fu", "y", "yx", "yxd", "yu"};

/* Comments: der(u); X_u (aero_derivative_name); V; V_u, V_wdot, V_de. Only elements that
 * are not the constant 0 (or that the fault replaces) are named: no file prints the name of
 * a zero, and a Jacobian's zeros grow with the square of the model. The others stay NULL. */
static int make_comments(const aero_model *m, const aero_dag *g, const aero_fault *fault,
                         aero_plan *p)
{
    int nx = m->nx;
    for (int b = 0; b < AERO_NBLK; b++) {
        p->comment[b] = calloc((size_t)(p->blk_len[b] ? p->blk_len[b] : 1), sizeof(char *));
        if (!p->comment[b]) return -1;
        for (int k = 0; k < p->blk_len[b]; k++) {
            if (is_zero_node(g, p->blk_node[b][k]) &&
                !(fault && fault->block == b && fault->index == k))
                continue;
            char *c = NULL;
            int rows = b < AERO_BLK_Y ? nx : m->ny;
            int row = rows ? k % rows : 0, col = rows ? k / rows : 0;
            aero_buf t = {0};
            switch (b) {
            case AERO_BLK_F:
                aero_buf_printf(&t, "der(%s)", m->states[k].name);
                c = t.s;
                break;
            case AERO_BLK_FX:
                c = aero_derivative_name(m, row, AERO_ROLE_STATE, col);
                break;
            case AERO_BLK_FXD:
                c = aero_derivative_name(m, row, AERO_ROLE_XDOT, col);
                break;
            case AERO_BLK_FU:
                c = aero_derivative_name(m, row, AERO_ROLE_INPUT, col);
                break;
            case AERO_BLK_Y:
                aero_buf_puts(&t, m->defs[m->outputs[k]].var.name);
                c = t.s;
                break;
            default:
                aero_buf_printf(&t, "%s_%s%s", m->defs[m->outputs[row]].var.name,
                                b == AERO_BLK_YU ? m->inputs[col].name : m->states[col].name,
                                b == AERO_BLK_YXD ? "dot" : "");
                c = t.s;
                break;
            }
            if (!c || t.failed) {
                free(c);
                return -1;
            }
            p->comment[b][k] = c;
        }
    }
    return 0;
}

static int is_matrix_block(int b)
{
    return b != AERO_BLK_F && b != AERO_BLK_Y;
}

/* The sparsity of each Jacobian block: the elements that are not the constant 0, plus the
 * fault's (jac and eval write it). Vectors f and y are written whole and have none. */
static int make_patterns(const aero_dag *g, const aero_fault *fault, aero_plan *p)
{
    for (int b = 0; b < AERO_NBLK; b++) {
        if (!is_matrix_block(b)) continue;
        p->pattern[b] = malloc((size_t)(p->blk_len[b] ? p->blk_len[b] : 1) * sizeof(int));
        if (!p->pattern[b]) return -1;
        int n = 0;
        for (int k = 0; k < p->blk_len[b]; k++)
            if (!is_zero_node(g, p->blk_node[b][k]) ||
                (fault && fault->block == b && fault->index == k))
                p->pattern[b][n++] = k;
        p->npattern[b] = n;
    }
    return 0;
}

/* The outputs of one function: every element of its vectors and the pattern of its
 * matrices (the structural zeros are never written: the caller zeroes a matrix once); jac
 * and eval read the faulty element from the fault's node. */
static int plan_function(aero_plan *p, const aero_fault *fault, aero_plan_fn *fn)
{
    int nout = 0;
    for (int i = 0; i < fn->nblocks; i++) {
        int b = fn->blocks[i];
        nout += is_matrix_block(b) ? p->npattern[b] : p->blk_len[b];
    }
    aero_output *outs = malloc((size_t)(nout ? nout : 1) * sizeof *outs);
    if (!outs) return -1;
    int o = 0, perturbable = strcmp(fn->name, "f") != 0;
    for (int i = 0; i < fn->nblocks; i++) {
        int b = fn->blocks[i], matrix = is_matrix_block(b);
        int n = matrix ? p->npattern[b] : p->blk_len[b];
        for (int j = 0; j < n; j++, o++) {
            int k = matrix ? p->pattern[b][j] : j;
            outs[o].array = be_block_array[b];
            outs[o].index = k;
            outs[o].node = perturbable && fault && fault->block == b && fault->index == k
                               ? fault->node
                               : p->blk_node[b][k];
            outs[o].comment = p->comment[b][k];
        }
    }
    fn->outs = outs;
    fn->nout = nout;
    return 0;
}

int aero_plan_make(const aero_model *m, const aero_dag *g, const aero_dag_model *dm,
                   const aero_fault *fault, aero_plan *p)
{
    static const int f_blocks[] = {AERO_BLK_F},
                     jac_blocks[] = {AERO_BLK_FX, AERO_BLK_FXD, AERO_BLK_FU},
                     out_blocks[] = {AERO_BLK_Y},
                     ojac_blocks[] = {AERO_BLK_YX, AERO_BLK_YXD, AERO_BLK_YU},
                     eval_blocks[] = {AERO_BLK_F, AERO_BLK_FX, AERO_BLK_FXD, AERO_BLK_FU,
                                      AERO_BLK_Y, AERO_BLK_YX, AERO_BLK_YXD, AERO_BLK_YU};
    static const struct {
        const char *name;
        const int *blocks;
        int n;
    } fns[AERO_NGEN] = {{"f", f_blocks, 1},
                        {"jac", jac_blocks, 3},
                        {"out", out_blocks, 1},
                        {"out_jac", ojac_blocks, 3},
                        {"eval", eval_blocks, 8}};
    memset(p, 0, sizeof *p);
    int nx = m->nx, nu = m->nu, ny = m->ny;
    int lens[AERO_NBLK] = {nx, nx * nx, nx * nx, nx * nu, ny, ny * nx, ny * nx, ny * nu};
    const int *nodes[AERO_NBLK] = {dm->f, dm->fx, dm->fxd, dm->fu, dm->y, dm->yx, dm->yxd, dm->yu};
    for (int b = 0; b < AERO_NBLK; b++) {
        p->blk_len[b] = lens[b];
        p->blk_node[b] = nodes[b];
    }
    if (make_comments(m, g, fault, p) < 0 || make_patterns(g, fault, p) < 0) return -1;
    p->tab_fn = calloc((size_t)m->ntable + 1, sizeof *p->tab_fn);
    if (!p->tab_fn) return -1;
    p->ntab = m->ntable;
    for (int k = 0; k < m->ntable; k++) {
        aero_buf fnm = {0};
        aero_buf_printf(&fnm, "%s_lookup__%s", m->name, m->tables[k].name);
        if (fnm.failed) {
            aero_buf_free(&fnm);
            return -1;
        }
        p->tab_fn[k] = fnm.s;
    }
    for (int i = 0; i < AERO_NGEN; i++) {
        p->fn[i].name = fns[i].name;
        p->fn[i].blocks = fns[i].blocks;
        p->fn[i].nblocks = fns[i].n;
        if (plan_function(p, fault, &p->fn[i]) < 0) return -1;
    }
    return 0;
}

/* A dimension of table k whose derivative can jump at a breakpoint. */
static int dim_can_jump(const aero_model *m, int k, int d)
{
    const aero_table *tb = &m->tables[k];
    return tb->extrap[d] == AERO_EXTRAP_CLAMP ||
           (tb->interp == AERO_INTERP_LINEAR && m->bpsets[tb->bp[d]].n > 2);
}

int aero_plan_breakpoints(aero_plan *p, const aero_model *m, const aero_dag *g,
                          const aero_lowered *ev)
{
    int nout = 0;
    p->hits.name = "breakpoint_hits";
    for (int i = 0; i < ev->nstmt; i++) {
        const aero_stmt *s = &ev->stmt[i];
        if (s->kind != AERO_STMT_TEMP || g->nodes[s->node].kind != AN_LOOKUP) continue;
        const aero_node *nd = &g->nodes[s->node];
        for (int d = 0; d < nd->nkids; d++) nout += dim_can_jump(m, nd->leaf, d);
    }
    if (!nout) return 0;
    aero_output *outs = malloc((size_t)nout * sizeof *outs);
    aero_plan_check *check = malloc((size_t)nout * sizeof *check);
    if (!outs || !check) {
        free(outs);
        free(check);
        return -1;
    }
    int o = 0;
    for (int i = 0; i < ev->nstmt; i++) {
        const aero_stmt *s = &ev->stmt[i];
        if (s->kind != AERO_STMT_TEMP || g->nodes[s->node].kind != AN_LOOKUP) continue;
        const aero_node *nd = &g->nodes[s->node];
        const int *k = aero_kids(g, s->node);
        for (int d = 0; d < nd->nkids; d++) {
            if (!dim_can_jump(m, nd->leaf, d)) continue;
            outs[o].array = "a";
            outs[o].index = o;
            outs[o].node = k[d];
            outs[o].comment = NULL;
            check[o].table = nd->leaf;
            check[o].arg = d;
            o++;
        }
    }
    p->hits.outs = outs;
    p->hits.nout = nout;
    p->check = check;
    return 0;
}

void aero_plan_free(aero_plan *p)
{
    if (!p) return;
    for (int b = 0; b < AERO_NBLK; b++) {
        if (p->comment[b])
            for (int k = 0; k < p->blk_len[b]; k++) free(p->comment[b][k]);
        free(p->comment[b]);
        free(p->pattern[b]);
    }
    for (int i = 0; i < AERO_NGEN; i++) free(p->fn[i].outs);
    for (int k = 0; p->tab_fn && k < p->ntab; k++) free(p->tab_fn[k]);
    free(p->tab_fn);
    free(p->hits.outs);
    free(p->check);
    memset(p, 0, sizeof *p);
}
