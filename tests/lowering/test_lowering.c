/* test_lowering.c - libm calls scheduled first, V*(1/V) cancelled, parameter-only factors distributed: asserted on the DAG and the lowered statements. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/dag.h"
#include "core/dag_params.h"

static int failures;

#define CHECK(cond)                                                      \
    do {                                                                 \
        if (!(cond)) {                                                   \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
            failures++;                                                  \
        }                                                                \
    } while (0)

static aero_dag *g;

static int X(int i) { return aero_dag_leaf(g, AN_X, i); }
static int P(int i) { return aero_dag_leaf(g, AN_P, i); }
static int N(double v) { return aero_dag_number(g, v); }
static int Q(long a, long b) { return aero_dag_rational(g, a, b); }
static int add2(int a, int b) { return aero_dag_add2(g, a, b); }
static int mul2(int a, int b) { return aero_dag_mul2(g, a, b); }
static int pw(int a, int b) { return aero_dag_pow(g, a, b); }
static int call1(aero_fn f, int a) { return aero_dag_call(g, f, 1, &a); }

/* Values of the leaves for eval(). */
static const double xv[8] = {1.3, -0.7, 2.1, 0.45, -1.9, 0.8, 1.1, -0.3};
static const double pv[4] = {1.7, -2.3, 0.9, 3.1};

/* A node's value, straight from its definition (small test expressions only). */
static double eval(int n)
{
    const aero_node *nd = &g->nodes[n];
    const int *k = aero_kids(g, n);
    double r;
    switch (nd->kind) {
    case AN_NUM: return nd->v;
    case AN_P: return pv[nd->leaf];
    case AN_X: return xv[nd->leaf];
    case AN_ADD:
        r = 0;
        for (int i = 0; i < nd->nkids; i++) r += eval(k[i]);
        return r;
    case AN_MUL:
        r = 1;
        for (int i = 0; i < nd->nkids; i++) r *= eval(k[i]);
        return r;
    case AN_POW: return pow(eval(k[0]), eval(k[1]));
    case AN_CALL: return nd->fn == AF_SIN ? sin(eval(k[0])) : cos(eval(k[0]));
    default: return NAN;
    }
}

static double lowered_ops(const int *nodes, int n, aero_lowered *keep)
{
    aero_output outs[16];
    aero_lowered L;
    for (int i = 0; i < n; i++) outs[i] = (aero_output){"f", i, nodes[i], NULL};
    if (aero_lower(g, outs, n, &L) < 0) return -1;
    double ops = L.ops_after;
    if (keep)
        *keep = L;
    else
        aero_lowered_free(&L);
    return ops;
}

/* Index of the first statement of this kind for this node (OUT: output id), or -1. */
static int stmt_index(const aero_lowered *L, int kind, int node_or_id)
{
    for (int i = 0; i < L->nstmt; i++) {
        const aero_stmt *s = &L->stmt[i];
        if (s->kind != kind) continue;
        if (kind == AERO_STMT_OUT ? s->id == node_or_id : s->node == node_or_id) return i;
    }
    return -1;
}

/* A libm call used once becomes a temporary and is computed before the
 * arithmetic of earlier outputs; what its argument needs comes before it;
 * fabs (an inline instruction) is not moved; the zero output stays last. */
static void test_calls_first(void)
{
    int q = mul2(X(0), X(1));                    /* used by o0 and by the cos argument */
    int o0 = add2(add2(q, X(2)), mul2(X(2), X(3)));
    int s = call1(AF_SIN, X(4));                 /* used once */
    int c = call1(AF_COS, add2(q, X(3)));        /* used once */
    int o1 = add2(mul2(P(0), s), mul2(c, X(5)));
    int fa = call1(AF_FABS, X(6));
    int o2 = mul2(P(1), fa);
    int nodes[4] = {o0, o1, N(0.0), o2};
    aero_lowered L;
    CHECK(lowered_ops(nodes, 4, &L) >= 0);
    int is = stmt_index(&L, AERO_STMT_TEMP, s), ic = stmt_index(&L, AERO_STMT_TEMP, c);
    int iq = stmt_index(&L, AERO_STMT_TEMP, q), io0 = stmt_index(&L, AERO_STMT_OUT, 0);
    CHECK(is >= 0 && ic >= 0 && iq >= 0 && io0 >= 0);
    CHECK(is < io0 && ic < io0); /* both calls ahead of the first output */
    CHECK(iq < ic);              /* the argument's temporary ahead of its call */
    CHECK(L.temp_of[fa] < 0);    /* fabs stays inline */
    CHECK(L.stmt[L.nstmt - 1].kind == AERO_STMT_OUT && L.stmt[L.nstmt - 1].id == 2);
    aero_lowered_free(&L);
}

/* (rho*V)*(u*(1/V)) is rho*u: the chain rule's d(rho*V^2/2)/du. */
static void test_cancellation(void)
{
    int vv = add2(mul2(X(0), X(0)), mul2(X(1), X(1)));
    int v = pw(vv, Q(1, 2)), vinv = pw(vv, Q(-1, 2));
    int rv = mul2(P(0), v), uv = mul2(X(0), vinv);
    CHECK(mul2(rv, uv) == mul2(P(0), X(0)));
    CHECK(mul2(uv, rv) == mul2(P(0), X(0)));
    int r = mul2(rv, X(0)); /* nothing cancels: the shared product stays whole */
    const int *k = aero_kids(g, r);
    CHECK(g->nodes[r].kind == AN_MUL && g->nodes[r].nkids == 2 && (k[0] == rv || k[1] == rv));
    /* as lowered: one product, and no division by V */
    int out[1] = {mul2(rv, uv)};
    CHECK(lowered_ops(out, 1, NULL) == 1);
}

/* c*(a*X_j + b*Y_j) over three columns -> (c*a)*X_j + (c*b)*Y_j with c*a
 * and c*b shared; same values; fewer operations once lowered. */
static void test_distribution(void)
{
    int c = pw(P(2), N(-1)), e[3], d[3];
    for (int j = 0; j < 3; j++) {
        int xj = add2(X(j), X(4)), yj = add2(X(j), X(5));
        e[j] = d[j] = mul2(c, add2(mul2(P(0), xj), mul2(P(1), yj)));
    }
    CHECK(aero_dag_distribute_params(g, d, 3, 0) == 0);
    for (int j = 0; j < 3; j++) {
        CHECK(d[j] != e[j] && g->nodes[d[j]].kind == AN_ADD);
        double a = eval(e[j]), b = eval(d[j]);
        CHECK(fabs(a - b) <= 4e-16 * fabs(a));
    }
    /* the parameter-only factor of a term is one node, the same in every column */
    int t0 = aero_kids(g, d[0])[0], t1 = aero_kids(g, d[1])[0], shared = 0;
    for (int i = 0; i < g->nodes[t0].nkids; i++)
        for (int j = 0; j < g->nodes[t1].nkids; j++)
            if (aero_kids(g, t0)[i] == aero_kids(g, t1)[j] &&
                g->nodes[aero_kids(g, t0)[i]].kind == AN_MUL)
                shared = 1;
    CHECK(shared);
    CHECK(lowered_ops(d, 3, NULL) < lowered_ops(e, 3, NULL));

    /* A term without a parameter factor of its own: left alone. */
    int f[1] = {mul2(c, add2(mul2(P(0), add2(X(0), X(4))), add2(X(1), X(5))))}, f0 = f[0];
    CHECK(aero_dag_distribute_params(g, f, 1, 0) == 0 && f[0] == f0);
    /* A sum used twice in the block: not computed twice. */
    int s = add2(mul2(P(0), add2(X(0), X(4))), mul2(P(1), add2(X(0), X(5))));
    int h[2] = {mul2(c, s), mul2(X(3), s)}, h0 = h[0];
    CHECK(aero_dag_distribute_params(g, h, 2, 0) == 0 && h[0] == h0);
    /* What the block shares with the context nodes (f beside the Jacobian)
     * stays, so a function computing both still computes it once. */
    int e0 = mul2(c, add2(mul2(P(0), add2(X(1), X(4))), mul2(P(1), add2(X(1), X(5)))));
    int alone[1] = {add2(e0, X(6))}, withf[2] = {e0, add2(e0, X(6))}, a0 = alone[0];
    CHECK(aero_dag_distribute_params(g, alone, 1, 0) == 0 && alone[0] != a0);
    CHECK(aero_dag_distribute_params(g, withf, 2, 1) == 0 && withf[0] == e0 && withf[1] == a0);
}

int main(void)
{
    g = aero_dag_new();
    if (!g) return 1;
    test_calls_first();
    test_cancellation();
    test_distribution();
    aero_dag_free(g);
    if (failures) fprintf(stderr, "%d check(s) failed\n", failures);
    return failures ? 1 : 0;
}
