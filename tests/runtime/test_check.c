/* test_check.c - the symbolic/numeric Jacobian check: passes on the toy, fails naming the twin's entry. */
#include "aerolin.h"
#include "rt_test.h"
#include "toy_model.h"

#define AT(M, i, j, rows) ((M)[(i) + (j) * (rows)])

/* ---- test-local model variants built on the toy ---------------------------- */

static double mw_factor = 1.0; /* error injected into M_w = fx[q][w] */

static int scaled_jac(const double *x, const double *xd, const double *u, const double *p,
                      double *fx, double *fxd, double *fu)
{
    toy_model.jac(x, xd, u, p, fx, fxd, fu);
    AT(fx, 2, 1, 3) *= mw_factor;
    return 0;
}

/* der(u) gets + 10 max(0, de); the symbolic derivative at de = 0 is taken from
 * the "else" side (0), as a generated if() would. */
static int kink_f(const double *x, const double *xd, const double *u, const double *p, double *f)
{
    toy_model.f(x, xd, u, p, f);
    f[0] += 10.0 * (u[0] > 0 ? u[0] : 0.0);
    return 0;
}

static int kink_jac(const double *x, const double *xd, const double *u, const double *p,
                    double *fx, double *fxd, double *fu)
{
    toy_model.jac(x, xd, u, p, fx, fxd, fu);
    AT(fu, 0, 0, 3) += u[0] > 0 ? 10.0 : 0.0;
    return 0;
}

static const aerolin_point_value kink_values[] = {
    {0, 0, 176.0}, {0, 1, 2.0}, {1, 0, 0.0}, {1, 1, 300.0}};
static const aerolin_point kink_points[] = {{"kink", 4, kink_values}};

static void test_point_check(void)
{
    aerolin_ws *ws = aerolin_ws_create(&toy_model);
    EXPECT_STATUS(aerolin_ws_use_point(ws, "cruise"), AEROLIN_OK, ws);
    double xd[3] = {0, 0, 0};
    EXPECT_STATUS(aerolin_resolve_xd(ws, aerolin_ws_x(ws), aerolin_ws_u(ws), aerolin_ws_p(ws), xd),
                  AEROLIN_OK, ws);
    aerolin_check_report rep;
    EXPECT_STATUS(aerolin_check_point(ws, aerolin_ws_x(ws), xd, aerolin_ws_u(ws),
                                      aerolin_ws_p(ws), NULL, &rep),
                  AEROLIN_OK, ws);
    /* (3 states + 1 output) rows x (3 + 3 + 2) columns */
    EXPECT(rep.nentries == 32 && rep.nfail == 0, "32 entries, none failing (%d, %d)",
           rep.nentries, rep.nfail);
    for (int k = 1; k < rep.nentries; k++)
        EXPECT(rep.entries[k - 1].ratio >= rep.entries[k].ratio, "sorted worst first at %d", k);
    EXPECT(rep.entries[0].ratio < 0.1, "correct model far inside tolerance: %g",
           rep.entries[0].ratio);
    aerolin_ws_free(ws);

    ws = aerolin_ws_create(&toy_model_wrong);
    EXPECT_STATUS(aerolin_ws_use_point(ws, "cruise"), AEROLIN_OK, ws);
    EXPECT_STATUS(aerolin_check_point(ws, aerolin_ws_x(ws), xd, aerolin_ws_u(ws),
                                      aerolin_ws_p(ws), NULL, &rep),
                  AEROLIN_CHECK_FAILED, ws);
    EXPECT(rep.nfail == 1, "exactly one wrong entry (%d)", rep.nfail);
    char label[128];
    aerolin_check_label(&toy_model_wrong, &rep.entries[0], label, sizeof label);
    EXPECT(strcmp(label, "fx[q][w] (M_w)") == 0, "worst entry label '%s'", label);
    EXPECT_CONTAINS(aerolin_ws_message(ws), "fx[q][w] (M_w)");
    EXPECT_CLOSE(rep.entries[0].rel_err, 1e-3 / (1 + 1e-3), 1e-4, 0);
    aerolin_ws_free(ws);
}

/* The documented sensitivity: 1e-7 relative passes (below rtol 1e-6), 1e-5 fails. */
static void test_tolerance_rule(void)
{
    aerolin_model m = toy_model;
    m.name = "toy_scaled";
    m.jac = scaled_jac;
    m.eval = NULL;
    aerolin_ws *ws = aerolin_ws_create(&m);
    aerolin_check_options opts;
    aerolin_check_options_init(&opts);
    EXPECT(opts.rtol == 1e-6 && opts.samples == 10 && opts.seed == 1, "documented defaults");
    opts.samples = 3;
    aerolin_check_summary sum;
    mw_factor = 1 + 1e-7;
    EXPECT_STATUS(aerolin_check_model(ws, &opts, NULL, &sum), AEROLIN_OK, ws);
    mw_factor = 1 + 1e-5;
    EXPECT_STATUS(aerolin_check_model(ws, &opts, NULL, &sum), AEROLIN_CHECK_FAILED, ws);
    EXPECT(sum.entries_failed == 8, "M_w fails at all 2 x (1 + 3) points (%ld)",
           sum.entries_failed);
    mw_factor = 1 + 1e-3;
    EXPECT_STATUS(aerolin_check_model(ws, &opts, NULL, &sum), AEROLIN_CHECK_FAILED, ws);
    /* a looser rtol accepts the 1e-5 error */
    mw_factor = 1 + 1e-5;
    opts.rtol = 1e-4;
    EXPECT_STATUS(aerolin_check_model(ws, &opts, NULL, &sum), AEROLIN_OK, ws);
    mw_factor = 1.0;
    aerolin_ws_free(ws);
}

static void test_kink(void)
{
    aerolin_model m = toy_model;
    m.name = "toy_kink";
    m.f = kink_f;
    m.jac = kink_jac;
    m.eval = NULL;
    m.points = kink_points;
    m.npoints = 1;
    aerolin_ws *ws = aerolin_ws_create(&m);
    EXPECT_STATUS(aerolin_ws_use_point(ws, "kink"), AEROLIN_OK, ws);
    double xd[3] = {0, 0, 0};
    aerolin_check_report rep;
    EXPECT_STATUS(aerolin_check_point(ws, aerolin_ws_x(ws), xd, aerolin_ws_u(ws),
                                      aerolin_ws_p(ws), NULL, &rep),
                  AEROLIN_OK, ws);
    const aerolin_check_entry *e = NULL;
    for (int k = 0; k < rep.nentries; k++)
        if (rep.entries[k].block == AEROLIN_J_FU && rep.entries[k].row == 0 &&
            rep.entries[k].col == 0)
            e = &rep.entries[k];
    EXPECT(e && e->sym == 0 && fabs(e->num - 5.0) < 1e-6 && e->abs_err <= e->tol,
           "at the kink the one-sided symbolic 0 is accepted against the central 5");
    aerolin_check_summary sum;
    EXPECT_STATUS(aerolin_check_model(ws, NULL, NULL, &sum), AEROLIN_OK, ws);
    aerolin_ws_free(ws);
}

static void test_model_check(void)
{
    aerolin_ws *ws = aerolin_ws_create(&toy_model);
    aerolin_check_options opts;
    aerolin_check_options_init(&opts);
    aerolin_check_summary sum;
    EXPECT_STATUS(aerolin_check_model(ws, &opts, NULL, &sum), AEROLIN_OK, ws);
    EXPECT(sum.points_checked == 2 * (1 + opts.samples) && sum.points_skipped == 0,
           "2 named points and their samples (%d, %d)", sum.points_checked, sum.points_skipped);
    EXPECT(sum.entries_checked == 32L * sum.points_checked && sum.entries_failed == 0,
           "entries %ld", sum.entries_checked);
    EXPECT(sum.nworst == opts.max_report, "worst list filled (%d)", sum.nworst);
    for (int k = 1; k < sum.nworst; k++) {
        EXPECT(sum.worst[k - 1].ratio >= sum.worst[k].ratio, "worst list sorted");
        for (int l = 0; l < k; l++)
            EXPECT(sum.worst[l].block != sum.worst[k].block || sum.worst[l].row != sum.worst[k].row ||
                       sum.worst[l].col != sum.worst[k].col,
                   "worst entries are distinct");
    }
    /* same seed, same points: identical results; another seed differs */
    aerolin_check_entry first = sum.worst[0];
    EXPECT_STATUS(aerolin_check_model(ws, &opts, NULL, &sum), AEROLIN_OK, ws);
    EXPECT(sum.worst[0].sym == first.sym && sum.worst[0].num == first.num, "deterministic");
    opts.seed = 7;
    EXPECT_STATUS(aerolin_check_model(ws, &opts, NULL, &sum), AEROLIN_OK, ws);
    EXPECT(sum.worst[0].sym != first.sym || sum.worst[0].sample != first.sample,
           "another seed gives other points");
    aerolin_ws_free(ws);

    ws = aerolin_ws_create(&toy_model_wrong);
    aerolin_check_options_init(&opts);
    EXPECT_STATUS(aerolin_check_model(ws, &opts, NULL, &sum), AEROLIN_CHECK_FAILED, ws);
    EXPECT(sum.entries_failed == sum.points_checked, "one failure per point (%ld of %d)",
           sum.entries_failed, sum.points_checked);
    char label[128];
    aerolin_check_label(&toy_model_wrong, &sum.worst[0], label, sizeof label);
    EXPECT(strcmp(label, "fx[q][w] (M_w)") == 0, "worst label %s", label);
    EXPECT(sum.worst[1].abs_err <= sum.worst[1].tol, "nothing else fails");
    aerolin_ws_free(ws);

    /* samples where f is NaN are skipped, not failed: a huge box sends u past 1000 */
    ws = aerolin_ws_create(&toy_model_nan_fast);
    aerolin_check_options_init(&opts);
    opts.box_rel = 10;
    opts.samples = 20;
    EXPECT_STATUS(aerolin_check_model(ws, &opts, NULL, &sum), AEROLIN_OK, ws);
    EXPECT(sum.points_skipped > 0 && sum.points_checked > 2, "skipped %d, checked %d",
           sum.points_skipped, sum.points_checked);
    aerolin_ws_free(ws);
}

static void test_labels(void)
{
    char buf[64];
    aerolin_check_entry e = {.block = AEROLIN_J_FXD, .row = 2, .col = 1, .deriv = 4};
    EXPECT(strcmp(aerolin_check_label(&toy_model, &e, buf, sizeof buf),
                  "fxd[q][der(w)] (M_wdot)") == 0, "%s", buf);
    e = (aerolin_check_entry){.block = AEROLIN_J_YU, .row = 0, .col = 0, .deriv = -1};
    EXPECT(strcmp(aerolin_check_label(&toy_model, &e, buf, sizeof buf), "yu[aoa][de]") == 0,
           "%s", buf);
    e = (aerolin_check_entry){.block = AEROLIN_J_FU, .row = 0, .col = 1, .deriv = 6};
    EXPECT(strcmp(aerolin_check_label(&toy_model, &e, buf, 8), "fu[u][t") == 0,
           "truncated, terminated: %s", buf);
}

static void test_main_options(void)
{
    char prog[] = "toy_check", samples[] = "--samples", two[] = "2", seed[] = "--seed=3",
         bogus[] = "--bogus", rtol[] = "--rtol", neg[] = "-1";
    char *ok_args[] = {prog, samples, two, seed, NULL};
    EXPECT(aerolin_check_main(&toy_model, 4, ok_args) == 0, "toy passes");
    EXPECT(aerolin_check_main(&toy_model_wrong, 4, ok_args) == 1, "twin fails");
    char *bad1[] = {prog, bogus, NULL};
    EXPECT(aerolin_check_main(&toy_model, 2, bad1) == 2, "unknown option");
    char *bad2[] = {prog, rtol, neg, NULL};
    EXPECT(aerolin_check_main(&toy_model, 3, bad2) == 2, "negative rtol");
    char *bad3[] = {prog, samples, NULL};
    EXPECT(aerolin_check_main(&toy_model, 2, bad3) == 2, "missing value");
    aerolin_model broken = toy_model;
    broken.abi_version = 0;
    char *plain[] = {prog, NULL};
    EXPECT(aerolin_check_main(&broken, 1, plain) == 2, "bad descriptor");
}

int main(void)
{
    test_point_check();
    test_tolerance_rule();
    test_kink();
    test_model_check();
    test_labels();
    test_main_options();
    return rt_test_finish();
}
