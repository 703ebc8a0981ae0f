/* test_toy.c - the generated C of toy.aero against its hand-derived f, Jacobians, outputs and tables.
 *
 * Every expected value below is coded from the model's equations by hand
 * (derivatives by the usual rules), not taken from the generator.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "be_check.h"
#include "toy.h"

#ifdef TOY_PERTURBED
#define EXPECT_PERTURBED 1 /* generated with --perturb b_c=0.01 */
#else
#define EXPECT_PERTURBED 0
#endif

typedef struct hand {
    double f[3], fx[9], fxd[9], fu[6], y[2], yx[6], yxd[6], yu[4];
} hand;

static double sgn(double v) { return (v > 0) - (v < 0); }

/* toy.aero, with p = (k, m, d), x = (a, b, c), u = (tq, f). */
static void by_hand(const double *x, const double *xd, const double *u, const double *p,
                    hand *h)
{
    double a = x[0], b = x[1], c = x[2], tq = u[0], F = u[1];
    double k = p[0], m = p[1], d = p[2];
    double r2 = b * b + c * c + 1, r = sqrt(r2);
    double q2 = (b + 2) * (b + 2) + c * c;      /* atan2(c, b + 2) */
    double ang = atan2(c, b + 2), dang_db = -c / q2, dang_dc = (b + 2) / q2;
    double mx = fmax(b, c), mn = fmin(a, 0.5);
    double t3 = tan(0.3 * a), lg = log(1 + b * b), ex = exp(-c * c);
    memset(h, 0, sizeof *h);

    h->f[0] = b + 0.01 * sgn(c);
    h->f[1] = -k * sin(a) - d * b * fabs(b) + tq / (m * r2) + 0.1 * xd[2];
    h->f[2] = (F - c * c * c) / m + ex * cos(a) + lg * t3 + mx * mn + (b > 0 ? pow(b, 1.5) : 0) + ang;

#define FX(i, j) h->fx[(i) + 3 * (j)]
#define FU(i, j) h->fu[(i) + 3 * (j)]
    FX(0, 1) = 1;
    FX(1, 0) = -k * cos(a);
    FX(1, 1) = -2 * d * fabs(b) - 2 * tq * b / (m * r2 * r2);
    FX(1, 2) = -2 * tq * c / (m * r2 * r2);
    FX(2, 0) = -ex * sin(a) + lg * 0.3 / (cos(0.3 * a) * cos(0.3 * a)) + mx * (a < 0.5 ? 1 : 0);
    FX(2, 1) = 2 * b / (1 + b * b) * t3 + (b > c ? mn : 0) + (b > 0 ? 1.5 * sqrt(b) : 0) + dang_db;
    FX(2, 2) = -3 * c * c / m - 2 * c * ex * cos(a) + (c > b ? mn : 0) + dang_dc;
    h->fxd[1 + 3 * 2] = 0.1;
    FU(1, 0) = 1 / (m * r2);
    FU(2, 1) = 1 / m;

    double s = c / r, ds_db = -c * b / (r2 * r), ds_dc = (b * b + 1) / (r2 * r);
    double w = 1 / sqrt(1 - s * s) - 0.5 / sqrt(1 - 0.25 * s * s);
    h->y[0] = r;
    h->y[1] = b * b / 2 + k * (1 - cos(a)) + asin(s) + acos(0.5 * s) + atan(a);
#define YX(i, j) h->yx[(i) + 2 * (j)]
    YX(0, 1) = b / r;
    YX(0, 2) = c / r;
    YX(1, 0) = k * sin(a) + 1 / (1 + a * a);
    YX(1, 1) = b + w * ds_db;
    YX(1, 2) = w * ds_dc;
}

static void check_block(const char *what, const double *got, const double *want, int n,
                        double extra_at, int at)
{
    for (int i = 0; i < n; i++) {
        double expect = want[i] + (i == at ? extra_at : 0.0);
        if (fabs(got[i] - expect) <= 1e-13 * fabs(expect) + 1e-14) {
            be_passed++;
        } else {
            be_failed++;
            fprintf(stderr, "%s[%d] = %.17g, want %.17g\n", what, i, got[i], expect);
        }
    }
}

/* A Jacobian block: the entries of the descriptor's pattern hold the hand values; every other
 * entry must still hold the NaN it was filled with (structural zeros are never written) and
 * must be 0 by hand. */
static void check_matrix(const char *what, int block, const double *got, const double *want,
                         int n, double extra_at, int at)
{
    const aerolin_pattern *pt = &toy_model.pattern[block];
    int k = 0;
    for (int i = 0; i < n; i++) {
        int in_pattern = k < pt->nnz && pt->index[k] == i;
        k += in_pattern;
        if (in_pattern) {
            check_block(what, got + i, want + i, 1, extra_at, at == i ? 0 : -1);
        } else if (isnan(got[i]) && want[i] == 0.0) {
            be_passed++;
        } else {
            be_failed++;
            fprintf(stderr, "%s[%d] is outside the pattern but %s (by hand %.17g)\n", what, i,
                    isnan(got[i]) ? "zero" : "was written", want[i]);
        }
    }
}

static void nans(double *a, int n)
{
    for (int i = 0; i < n; i++) a[i] = NAN;
}
#define NANS(a) nans((a), (int)(sizeof(a) / sizeof(a[0])))

static void check_point(const double *x, const double *xd, const double *u, const double *p)
{
    hand h;
    by_hand(x, xd, u, p, &h);
    double f[3], fx[9], fxd[9], fu[6], y[2], yx[6], yxd[6], yu[4];
    /* Garbage first: every element of a vector and of a pattern must be written, and nothing
     * else. */
    NANS(f), NANS(fx), NANS(fxd), NANS(fu), NANS(y), NANS(yx), NANS(yxd), NANS(yu);

    /* The perturbed entry b_c = fx(1, 2) is off by 0.01*(|v| + 1) in jac
     * and eval, never in f. */
    double bump = EXPECT_PERTURBED ? 0.01 * (fabs(h.fx[1 + 3 * 2]) + 1) : 0.0;
    CHECK(toy_f(x, xd, u, p, f) == 0);
    check_block("f", f, h.f, 3, 0, -1);
    CHECK(toy_jac(x, xd, u, p, fx, fxd, fu) == 0);
    check_matrix("fx", AEROLIN_BLOCK_FX, fx, h.fx, 9, bump, 1 + 3 * 2);
    check_matrix("fxd", AEROLIN_BLOCK_FXD, fxd, h.fxd, 9, 0, -1);
    check_matrix("fu", AEROLIN_BLOCK_FU, fu, h.fu, 6, 0, -1);
    CHECK(toy_out(x, xd, u, p, y) == 0);
    check_block("y", y, h.y, 2, 0, -1);
    CHECK(toy_out_jac(x, xd, u, p, yx, yxd, yu) == 0);
    check_matrix("yx", AEROLIN_BLOCK_YX, yx, h.yx, 6, 0, -1);
    check_matrix("yxd", AEROLIN_BLOCK_YXD, yxd, h.yxd, 6, 0, -1);
    check_matrix("yu", AEROLIN_BLOCK_YU, yu, h.yu, 4, 0, -1);

    double ef[3], efx[9], efxd[9], efu[6], ey[2], eyx[6], eyxd[6], eyu[4];
    NANS(ef), NANS(efx), NANS(efxd), NANS(efu), NANS(ey), NANS(eyx), NANS(eyxd), NANS(eyu);
    CHECK(toy_eval(x, xd, u, p, ef, efx, efxd, efu, ey, eyx, eyxd, eyu) == 0);
    check_block("eval f", ef, h.f, 3, 0, -1);
    check_matrix("eval fx", AEROLIN_BLOCK_FX, efx, h.fx, 9, bump, 1 + 3 * 2);
    check_matrix("eval fxd", AEROLIN_BLOCK_FXD, efxd, h.fxd, 9, 0, -1);
    check_matrix("eval fu", AEROLIN_BLOCK_FU, efu, h.fu, 6, 0, -1);
    check_block("eval y", ey, h.y, 2, 0, -1);
    check_matrix("eval yx", AEROLIN_BLOCK_YX, eyx, h.yx, 6, 0, -1);
    check_matrix("eval yxd", AEROLIN_BLOCK_YXD, eyxd, h.yxd, 6, 0, -1);
    check_matrix("eval yu", AEROLIN_BLOCK_YU, eyu, h.yu, 4, 0, -1);
}

/* The patterns are the structure of the hand Jacobians: an entry is in its block's pattern
 * exactly when it is non-zero by hand at some of the test points. */
static void check_patterns(const double (*xs)[3], int npts, const double *xd, const double *u,
                           const double *p)
{
    char nonzero[AEROLIN_NBLOCKS][9] = {{0}};
    static const int size[AEROLIN_NBLOCKS] = {9, 9, 6, 6, 6, 4};
    for (int k = 0; k < npts; k++) {
        hand h;
        by_hand(xs[k], xd, u, p, &h);
        const double *blk[AEROLIN_NBLOCKS] = {h.fx, h.fxd, h.fu, h.yx, h.yxd, h.yu};
        for (int b = 0; b < AEROLIN_NBLOCKS; b++)
            for (int i = 0; i < size[b]; i++) nonzero[b][i] |= blk[b][i] != 0.0;
    }
    for (int b = 0; b < AEROLIN_NBLOCKS; b++) {
        const aerolin_pattern *pt = &toy_model.pattern[b];
        int n = 0, same = 1;
        for (int i = 0; i < size[b]; i++)
            if (nonzero[b][i]) same &= n < pt->nnz && pt->index[n++] == i;
        CHECK(same && n == pt->nnz);
        if (!same || n != pt->nnz) fprintf(stderr, "pattern of block %d differs\n", b);
    }
}

static void check_tables(void)
{
    const aerolin_model *M = &toy_model;
    CHECK(M->abi_version == AEROLIN_ABI_VERSION);
    CHECK_STR(M->name, "toy");
    CHECK_STR(M->description, "aerolin back-end test model");
    CHECK_STR(M->model_file, "tests/backend/toy.aero");
    CHECK(strlen(M->model_sha256) == 64 && strspn(M->model_sha256, "0123456789abcdef") == 64);
    CHECK(!strncmp(M->generator, "aerolin ", 8));
    CHECK(M->nx == 3 && M->nu == 2 && M->ny == 2 && M->np == 3);
    CHECK(TOY_NX == 3 && TOY_NU == 2 && TOY_NY == 2 && TOY_NP == 3);
    CHECK(TOY_X_a == 0 && TOY_X_b == 1 && TOY_X_c == 2 && TOY_U_tq == 0 && TOY_U_f == 1);
    CHECK(TOY_Y_r == 0 && TOY_Y_e == 1 && TOY_P_k == 0 && TOY_P_m == 1 && TOY_P_d == 2);
    CHECK(TOY_FX_INDEX(1, 2) == 7 && TOY_FU_INDEX(2, 1) == 5 && TOY_YX_INDEX(1, 2) == 5);
    CHECK_STR(M->state_names[2], "c");
    CHECK_STR(M->state_units[1], "rad/s");
    CHECK_STR(M->input_units[0], "N*m");
    CHECK_STR(M->output_names[1], "e");
    CHECK_STR(M->output_units[0], "m");
    CHECK_STR(M->param_names[2], "d");
    CHECK_STR(M->param_units[0], "1/s^2");
    CHECK(M->param_defaults[0] == 2 && M->param_defaults[1] == 3 && M->param_defaults[2] == 0.25);
    CHECK(M->f == toy_f && M->jac == toy_jac && M->out == toy_out && M->out_jac == toy_out_jac &&
          M->eval == toy_eval);

    /* Named derivatives: every structurally non-zero entry of fx, fxd, fu:
     * fx: a_b, b_a, b_b, b_c, c_a, c_b, c_c; fxd: b_cdot; fu: b_tq, c_f. */
    CHECK(M->nderiv == 10 && TOY_NDERIV == 10);
    static const struct {
        const char *name, *unit;
        int block, row, col;
    } want[10] = {
        {"a_b", "1", AEROLIN_BLOCK_FX, 0, 1},             /* (rad/s)/(rad/s) */
        {"b_a", "1/s^2", AEROLIN_BLOCK_FX, 1, 0},         /* (rad/s^2)/rad */
        {"b_b", "1/s", AEROLIN_BLOCK_FX, 1, 1},
        {"b_c", "rad/(m*s^2)", AEROLIN_BLOCK_FX, 1, 2},
        {"c_a", "m/(rad*s)", AEROLIN_BLOCK_FX, 2, 0},
        {"c_b", "m/rad", AEROLIN_BLOCK_FX, 2, 1},         /* (m/s)/(rad/s) */
        {"c_c", "1/s", AEROLIN_BLOCK_FX, 2, 2},
        {"b_cdot", "rad/(m*s)", AEROLIN_BLOCK_FXD, 1, 2}, /* (rad/s^2)/(m/s) */
        {"b_tq", "rad/(N*m*s^2)", AEROLIN_BLOCK_FU, 1, 0},
        {"c_f", "m/(N*s)", AEROLIN_BLOCK_FU, 2, 1},
    };
    for (int i = 0; i < 10 && i < M->nderiv; i++) {
        CHECK_STR(M->derivatives[i].name, want[i].name);
        CHECK_STR(M->derivatives[i].unit, want[i].unit);
        CHECK(M->derivatives[i].block == want[i].block && M->derivatives[i].row == want[i].row &&
              M->derivatives[i].col == want[i].col);
    }

    CHECK(M->npoints == 2 && TOY_NPOINTS == 2);
    CHECK_STR(M->points[0].name, "rest");
    CHECK(M->points[0].nvalues == 5);
    CHECK(M->points[0].values[1].kind == 0 && M->points[0].values[1].index == TOY_X_b &&
          M->points[0].values[1].value == 0.2);
    CHECK(M->points[0].values[3].kind == 1 && M->points[0].values[3].index == TOY_U_tq &&
          M->points[0].values[3].value == 1);
    CHECK_STR(M->points[1].name, "heavy");
    CHECK(M->points[1].nvalues == 2);
    CHECK(M->points[1].values[1].kind == 2 && M->points[1].values[1].index == TOY_P_m &&
          M->points[1].values[1].value == 5);
}

int main(void)
{
    const double p[3] = {2, 3, 0.25};
    const double p2[3] = {0.7, 5.5, -1.25};
    /* Points away from the kinks (b = c, a = 0.5, b = 0, c = 0). */
    const double xs[4][3] = {{0.1, 0.2, 0.3}, {0.7, 1.1, -0.4}, {-0.3, 0.5, 0.9}, {1.2, 2.5, 1.0}};
    const double xd[3] = {0.3, -0.2, 0.45};
    const double u[2] = {1.5, -0.5};
    for (int i = 0; i < 4; i++) {
        check_point(xs[i], xd, u, p);
        check_point(xs[i], xd, u, p2);
    }
    check_patterns(xs, 4, xd, u, p);
    check_tables();
    return be_summary();
}
