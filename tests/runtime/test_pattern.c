/* test_pattern.c - the Jacobian patterns of generated models (ABI 4): what jac writes, the explicit fast path, bad patterns. */
#include <float.h>
#include <stdlib.h>

#include "aerolin.h"
#include "f16.h"
#include "navion.h"
#include "rt_test.h"

/* Jacobian blocks of m: rows and columns. */
static int block_rows(const aerolin_model *m, int b) { return b < AEROLIN_BLOCK_YX ? m->nx : m->ny; }
static int block_cols(const aerolin_model *m, int b)
{
    return b == AEROLIN_BLOCK_FU || b == AEROLIN_BLOCK_YU ? m->nu : m->nx;
}

/* At every named point of m: jac and out_jac into NaN-filled matrices write exactly the
 * pattern's entries (finite), and leave every other entry alone; central differences of f and
 * y in the entries outside the pattern are 0 to rounding (they are structural zeros). */
static void check_writes(const aerolin_model *m)
{
    EXPECT(m->abi_version >= 4 && m->pattern != NULL, "%s has patterns", m->name);
    if (!m->pattern)
        return;
    aerolin_ws *ws = aerolin_ws_create(m);
    EXPECT(ws != NULL, "workspace of %s", m->name);
    if (!ws)
        return;
    int nx = m->nx, nu = m->nu, ny = m->ny;
    size_t cap = (size_t)(nx * nx + nx * nx + nx * nu + ny * nx + ny * nx + ny * nu);
    double *all = malloc(cap * sizeof *all), *blk[AEROLIN_NBLOCKS];
    double *xd = calloc((size_t)nx, sizeof *xd);
    blk[0] = all;
    for (int b = 1; b < AEROLIN_NBLOCKS; b++)
        blk[b] = blk[b - 1] + block_rows(m, b - 1) * block_cols(m, b - 1);
    for (int k = 0; k < m->npoints; k++) {
        EXPECT_STATUS(aerolin_ws_use_point(ws, m->points[k].name), AEROLIN_OK, ws);
        const double *x = aerolin_ws_x(ws), *u = aerolin_ws_u(ws), *p = aerolin_ws_p(ws);
        EXPECT_STATUS(aerolin_resolve_xd(ws, x, u, p, xd), AEROLIN_OK, ws);
        for (size_t i = 0; i < cap; i++) all[i] = NAN;
        EXPECT(m->jac(x, xd, u, p, blk[0], blk[1], blk[2]) == 0, "jac");
        if (ny) EXPECT(m->out_jac(x, xd, u, p, blk[3], blk[4], blk[5]) == 0, "out_jac");
        aerolin_numjac nj;
        EXPECT_STATUS(aerolin_numeric_jacobians(ws, x, xd, u, p, &nj), AEROLIN_OK, ws);
        const double *num[AEROLIN_NBLOCKS] = {nj.fx, nj.fxd, nj.fu, nj.yx, nj.yxd, nj.yu};
        const double *err[AEROLIN_NBLOCKS] = {nj.err_fx, nj.err_fxd, nj.err_fu,
                                              nj.err_yx, nj.err_yxd, nj.err_yu};
        int written = 1, untouched = 1, zero = 1;
        for (int b = 0; b < AEROLIN_NBLOCKS; b++) {
            if (b >= AEROLIN_BLOCK_YX && !ny) continue;
            const aerolin_pattern *pt = &m->pattern[b];
            int size = block_rows(m, b) * block_cols(m, b), j = 0;
            for (int i = 0; i < size; i++) {
                if (j < pt->nnz && pt->index[j] == i) {
                    written &= isfinite(blk[b][i]);
                    j++;
                } else {
                    untouched &= isnan(blk[b][i]) != 0;
                    /* |f| up to ~1e4 here: a true zero's difference is rounding, far below 1e-6 */
                    zero &= fabs(num[b][i]) <= 1e-6 + 10 * err[b][i];
                }
            }
        }
        EXPECT(written, "%s at %s: every pattern entry written and finite", m->name,
               m->points[k].name);
        EXPECT(untouched, "%s at %s: no entry outside the pattern written", m->name,
               m->points[k].name);
        EXPECT(zero, "%s at %s: central differences vanish outside the pattern", m->name,
               m->points[k].name);
    }
    free(all);
    free(xd);
    aerolin_ws_free(ws);
}

/* f16.aero has no der() on a right-hand side: fxd's pattern is empty, so the runtime takes
 * xd = f and A = fx, B = fu without a factorisation. The same descriptor with no pattern (the
 * dense, general path: Newton on xd, LU of I - fxd) must give the same linear model. */
static void check_explicit_path(void)
{
    const aerolin_model *m = &f16_model;
    EXPECT(m->pattern && m->pattern[AEROLIN_BLOCK_FXD].nnz == 0, "f16: fxd structurally zero");
    aerolin_model dense = *m;
    dense.pattern = NULL;
    aerolin_ws *fast = aerolin_ws_create(m), *slow = aerolin_ws_create(&dense);
    EXPECT(fast && slow, "workspaces");
    if (!fast || !slow) {
        aerolin_ws_free(fast);
        aerolin_ws_free(slow);
        return;
    }
    int nx = m->nx, nu = m->nu, ny = m->ny;
    for (int k = 0; k < m->npoints; k++) {
        aerolin_linear a, b;
        EXPECT_STATUS(aerolin_ws_use_point(fast, m->points[k].name), AEROLIN_OK, fast);
        EXPECT_STATUS(aerolin_ws_use_point(slow, m->points[k].name), AEROLIN_OK, slow);
        EXPECT_STATUS(aerolin_linearize(fast, &a), AEROLIN_OK, fast);
        EXPECT_STATUS(aerolin_linearize(slow, &b), AEROLIN_OK, slow);
        EXPECT(a.iterations == 1, "explicit: one evaluation, not %d", a.iterations);
        EXPECT(a.residual == 0.0, "explicit: xd is f exactly (residual %g)", a.residual);
        for (int i = 0; i < nx; i++) EXPECT_CLOSE(a.xd[i], b.xd[i], 1e-14, 1e-12);
        for (int i = 0; i < nx * nx; i++) EXPECT_CLOSE(a.A[i], b.A[i], 1e-13, 1e-12);
        for (int i = 0; i < nx * nu; i++) EXPECT_CLOSE(a.B[i], b.B[i], 1e-13, 1e-12);
        for (int i = 0; i < ny * nx; i++) EXPECT_CLOSE(a.C[i], b.C[i], 1e-13, 1e-12);
        for (int i = 0; i < ny * nu; i++) EXPECT_CLOSE(a.D[i], b.D[i], 1e-13, 1e-12);
    }
    aerolin_ws_free(fast);
    aerolin_ws_free(slow);
}

/* A descriptor whose pattern is not ascending, or leaves its block, is refused by name. */
static void check_bad_patterns(void)
{
    static const int descending[2] = {5, 3}, outside[1] = {8 * 4};
    aerolin_pattern bad[AEROLIN_NBLOCKS];
    const struct {
        int block;
        aerolin_pattern p;
        const char *why;
    } cases[] = {
        {AEROLIN_BLOCK_FX, {2, descending}, "pattern of fx is malformed"},
        {AEROLIN_BLOCK_FU, {1, outside}, "pattern of fu is malformed"},
        {AEROLIN_BLOCK_YX, {-1, NULL}, "pattern of yx is malformed"},
        {AEROLIN_BLOCK_FXD, {3, NULL}, "pattern of fxd is malformed"},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        for (int b = 0; b < AEROLIN_NBLOCKS; b++) bad[b] = navion_model.pattern[b];
        bad[cases[c].block] = cases[c].p;
        aerolin_model m = navion_model;
        m.pattern = bad;
        int status = 0;
        char msg[256] = "";
        aerolin_ws *ws = aerolin_ws_create_ex(&m, NULL, NULL, &status, msg, sizeof msg);
        EXPECT(ws == NULL && status == AEROLIN_ERR_ABI, "case %zu refused (status %d)", c, status);
        EXPECT_CONTAINS(msg, cases[c].why);
        aerolin_ws_free(ws);
    }
}

int main(void)
{
    check_writes(&navion_model);
    check_writes(&f16_model);
    check_explicit_path();
    check_bad_patterns();
    /* NAME_eval is generated only on request (gen --eval): the bundled models have none. */
    EXPECT(navion_model.eval == NULL && f16_model.eval == NULL, "no eval without --eval");
    return rt_test_finish();
}
