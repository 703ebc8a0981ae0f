/* shape.c - how a DAG node prints: its op count and factor order, for lowering and the printer.
 *
 * Lowering needs to know what the printer will write (which factors of a
 * product it prints as a denominator, which bases it writes twice, what a
 * node costs) before anything is printed; back/cprint.c prints by the same
 * rules. Keeping them here lets the core decide without calling the back end.
 * Operation counts: each + - * / and each call (sign and the conditionals
 * count as one); unary minus is not counted.
 */
#include <math.h>
#include "core/dag.h"

/* ---- layout rules shared by printing and counting ------------------------ */

int aero_nice_power(long num, long den)
{
    return (den == 1 && num >= 1 && num <= 8) ||
           (den == 2 && (num & 1) && num >= 1 && num <= 7);
}

/* Multiplications for x^k by squaring. */
static int chain_mults(long k)
{
    if (k <= 1) return 0;
    return chain_mults(k % 2 ? k - 1 : k / 2) + 1;
}

/* Ops of x^(num/den), num/den a nice power; with_sqrt: count the sqrt call
 * (not when the shared sqrt(x) node supplies it). */
static int nice_power_ops(long num, long den, int with_sqrt)
{
    if (den == 1) return chain_mults(num);
    long whole = (num - 1) / 2;
    return chain_mults(whole) + with_sqrt + (whole >= 1);
}

int aero_is_temp(const int *temp_of, int n)
{
    return temp_of && temp_of[n] >= 0;
}

int aero_exact_exponent(const aero_dag *g, int pw, long *num, long *den)
{
    int e = aero_kids(g, pw)[1];
    if (g->nodes[e].kind != AN_NUM || g->nodes[e].den <= 0) return 0;
    *num = g->nodes[e].num;
    *den = g->nodes[e].den;
    return 1;
}

int aero_uses_alt(const aero_dag *g, int node, const int *temp_of)
{
    const aero_node *n = &g->nodes[node];
    return n->kind == AN_POW && n->alt >= 0 && aero_is_temp(temp_of, n->alt);
}

int aero_is_denominator(const aero_dag *g, int kid, const int *temp_of)
{
    long num = 0, den = 1;
    if (g->nodes[kid].kind != AN_POW || aero_is_temp(temp_of, kid) ||
        aero_uses_alt(g, kid, temp_of))
        return 0;
    return aero_exact_exponent(g, kid, &num, &den) && num < 0 && aero_nice_power(-num, den);
}

int aero_repeats_base(const aero_dag *g, int node)
{
    const aero_node *n = &g->nodes[node];
    long num = 0, den = 1;
    if (n->kind == AN_CALL) return n->fn == AF_SIGN;
    if (n->kind != AN_POW || !aero_exact_exponent(g, node, &num, &den)) return 0;
    if (num < 0) num = -num;
    return aero_nice_power(num, den) && !(den == 2 && num == 1) && !(den == 1 && num == 1);
}

/* ---- operation counts ---------------------------------------------------- */

double aero_node_ops(const aero_dag *g, int node, const int *temp_of)
{
    const aero_node *n = &g->nodes[node];
    const int *k = aero_kids(g, node);
    long num = 0, den = 1;
    switch (n->kind) {
    case AN_ADD:
        return n->nkids - 1;
    case AN_MUL: {
        int first = 0, nnum = 0, nden = 0;
        double ops = 0;
        if (g->nodes[k[0]].kind == AN_NUM) {
            first = 1;
            if (fabs(g->nodes[k[0]].v) != 1.0) nnum++;
        }
        for (int i = first; i < n->nkids; i++) {
            if (aero_is_denominator(g, k[i], temp_of)) {
                aero_exact_exponent(g, k[i], &num, &den);
                ops += nice_power_ops(-num, den, g->nodes[k[i]].aux < 0);
                nden++;
            } else {
                nnum++;
            }
        }
        ops += nnum > 1 ? nnum - 1 : 0;
        if (nden) ops += nden; /* one division and nden-1 products */
        return ops;
    }
    case AN_POW:
        if (aero_uses_alt(g, node, temp_of)) return chain_mults(n->alt_pow);
        if (aero_exact_exponent(g, node, &num, &den)) {
            int with_sqrt = n->aux < 0;
            if (num > 0 && aero_nice_power(num, den)) return nice_power_ops(num, den, with_sqrt);
            if (num < 0 && aero_nice_power(-num, den))
                return nice_power_ops(-num, den, with_sqrt) + 1;
        }
        return 1;
    case AN_CALL:
    case AN_LOOKUP:
        return 1;
    default:
        return 0;
    }
}

/* ---- factor order -------------------------------------------------------- */

/* The numerator elements of product n in print order: its |coefficient|
 * when that is not 1 (element -1), then its kids that are not printed as
 * denominators (their node ids). Returns how many; out may be NULL. */
static int mul_elements(const aero_dag *g, int n, const int *temp_of, int *out)
{
    const aero_node *nd = &g->nodes[n];
    const int *k = aero_kids(g, n);
    int first = 0, count = 0;
    if (g->nodes[k[0]].kind == AN_NUM) {
        first = 1;
        if (fabs(g->nodes[k[0]].v) != 1.0) {
            if (out) out[count] = -1;
            count++;
        }
    }
    for (int i = first; i < nd->nkids; i++) {
        if (aero_is_denominator(g, k[i], temp_of)) continue;
        if (out) out[count] = k[i];
        count++;
    }
    return count;
}

int aero_mul_factors(const aero_dag *g, int n, const int *temp_of, int *out)
{
    if (g->nodes[n].kind != AN_MUL) return 0;
    return mul_elements(g, n, temp_of, out);
}
